#pragma once
// The Shelf task of adaptive-dof-heuristic-behaviors §5, run headless by a scripted user
// (core/study/dof_scripted_user.h) in classic (cardinal modes) or adaptive DoF control,
// for the study's figures, separated by object as the paper's are: the time from the
// robot's first motion to the start of opening the fingers at the basket (Fig. 5), mode
// switches (Fig. 6) and UI selection gestures (Fig. 7).
//
// The task as the paper ran it: two objects stand on the shelf; the user retrieves them to
// the basket one after the other, in the order given; after each retrieval the robot is put
// back at its start pose (the experimenter's reset, "to make the trials comparable"), and
// the mode logic starts a new trial. The system runs on: the camera keeps what it has seen.
//
// Per object the user looks where it is now and plans: above it (lined up), down to it
// (lining up again when it drifts off; stopping where the hand comes to sit on it, and
// easing off until it rests there lightly), close, lift, above a free spot in the basket (the one
// farthest from what is already in it), down until the object is just above the basket's floor,
// open. How high it holds the hand over the object and the basket is the user's own (its seed).
// Deterministic for a seed.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/adaptive_dof/adaptive_dof_controller.h"
#include "core/adaptive_dof/dof_modes.h"
#include "core/common/diagnostic.h"
#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/session/session.h"
#include "core/sim/scene.h"
#include "core/study/participant_model.h"

namespace scs::study {

struct DofStudyOptions {
  adof::DofScheme scheme = adof::DofScheme::kAdaptive;
  std::vector<std::string> objects = {"shelf_can", "shelf_box"};  // retrieved in this order
  std::string basket = "basket";
  std::uint64_t user_seed = 1;  // which participant, and their reactions (dof_scripted_user.h)
  // The ranges the seed draws the participant from (draw_dof_user): the expert preset's.
  ShelfParticipant participant = builtin_participant(false).shelf;
  double timeout_s = 240.0;  // simulated, for the whole task
  double reached_m = 0.012;  // a position subgoal is reached within this
  // Called after every control tick (a study log samples the run through it); it only
  // looks, so the run is the same with or without it.
  std::function<void(const SampleRecord&, const ControlLoop&, const AdaptiveDofController&)>
      on_tick;
  // Called before every tick with what the user commands (null while nobody does: the
  // settling at the end), and before the first tick after the experimenter put the arm
  // back at home: a study log records the trial's input through them.
  std::function<void(const adof::DofCommand*)> on_user_command;
  std::function<void()> on_arm_reset;
  // Asked after every tick: true ends the run there (an experimenter's abort).
  std::function<bool()> stop;
};

// One object's retrieval (one trial).
struct DofObjectResult {
  std::string object;
  bool retrieved = false;  // the user got through its plan (released it in the basket)
  bool placed = false;     // it is in the basket at the end of the task
  // The paper's completion time (Fig. 5): the robot's first motion to the start of opening
  // the fingers at the basket. 0 if it never got there.
  double time_s = 0.0;
  adof::DofModeCounters counters;    // this trial's (Figs. 6-7)
  double max_contact_force_N = 0.0;  // the surroundings on the hand and the held object
  Eigen::Vector3d p_W_final = Eigen::Vector3d::Zero();  // where it ended
};

struct DofStudyResult {
  bool success = false;
  std::string failure;                   // empty on success
  double time_s = 0.0;                   // simulated, the whole session (resets included)
  adof::DofModeCounters counters;        // the trials' counters summed
  int placed = 0;                        // objects that ended in the basket
  std::vector<DofObjectResult> objects;  // in the order retrieved
  std::vector<std::string> log;          // one line per subgoal reached
};

[[nodiscard]] Expected<DofStudyResult> run_dof_study(const Robot& robot, const Scene& scene,
                                                     const DofStudyOptions& options);
// On a headless session whose classic or adaptive DoF trial has started
// (Session::start_trial(); options.scheme is the trial's).
[[nodiscard]] Expected<DofStudyResult> run_dof_study(Session& session,
                                                     const DofStudyOptions& options);

// a + b: counts and times added (per cardinal mode, too).
[[nodiscard]] adof::DofModeCounters sum_counters(const adof::DofModeCounters& a,
                                                 const adof::DofModeCounters& b);

}  // namespace scs::study
