#pragma once
// The Shelf task of adaptive-dof-heuristic-behaviors §5, run headless by a scripted user in
// classic (cardinal modes) or adaptive DoF control, for the study's counters (Figs. 6-7).
//
// The scripted user sees what a participant sees on the glasses: the controlled DoF, the
// suggestion when it is shown, the mode list. It knows where it wants the hand to go next
// (above the object, down to it, close, lift, above the basket, open) and:
//   classic:  drives the current mode if it moves the hand well towards that goal, else
//             presses "next mode" (one press per press_interval_s) towards the mode that
//             does best;
//   adaptive: drives the controlled DoF if it is good, accepts the suggestion if that is
//             good, else falls back to the best cardinal mode the same way.
// "Good": the motion the DoF can give (least squares for the wanted velocity, inputs
// clipped to [-1, 1]) points within ~45 deg of the wanted one.
// Deterministic: no randomness, fixed-step simulation.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/adaptive_dof/dof_modes.h"
#include "core/common/diagnostic.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"

namespace scs {

struct DofStudyOptions {
  adof::DofScheme scheme = adof::DofScheme::kAdaptive;
  std::vector<std::string> objects = {"shelf_can"};  // put into the basket, in this order
  std::string basket = "basket";
  double timeout_s = 120.0;       // simulated, for the whole task
  double press_interval_s = 0.3;  // the user's fastest button presses
  double good_cos = 0.7;          // a DoF is driven if its motion is this close to the goal
  double reached_m = 0.012;       // a position subgoal is reached within this
};

struct DofStudyResult {
  bool success = false;
  std::string failure;  // empty on success
  double time_s = 0.0;  // simulated
  adof::DofModeCounters counters;
  int placed = 0;                // objects that ended in the basket
  std::vector<std::string> log;  // one line per subgoal reached
};

[[nodiscard]] Expected<DofStudyResult> run_dof_study(const Robot& robot, const Scene& scene,
                                                     const DofStudyOptions& options);

}  // namespace scs
