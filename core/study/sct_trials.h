#pragma once
// The automaton's experiments of sct-integrated-autonomy §V-B (Table II): a task run again
// and again with the automaton switched on at the start, from random hand starts and
// object positions in bounded boxes, judged by the paper's success criteria. Headless,
// deterministic per (seed, trial): trial i draws from its own seeded RNG.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"

namespace scs {

enum class TrialTask {
  kPour,          // grasp the bottle, then pour over the mug (mug placed at random)
  kGraspRelease,  // pick-and-place with the bottle placed at random (Table II's row)
  kDrawer,        // open the drawer
  kPickAndPlace,  // pick-and-place with the bottle where the scene puts it
};
[[nodiscard]] const char* to_string(TrialTask task);
[[nodiscard]] std::optional<TrialTask> trial_task_from_name(std::string_view name);

struct TrialOptions {
  TrialTask task = TrialTask::kPour;
  int trials = 15;
  std::uint64_t seed = 1;
  // Where the hand starts, in W (metres). Empty: the robot's home TCP +- (8, 8, 4) cm.
  std::optional<Eigen::AlignedBox3d> start_box_W;
  double timeout_s = 60.0;  // per trial, simulated
  // The automaton's loss gets the robot's manipulability term (beyond the paper).
  bool manipulability = false;
  // The automaton remembers directions the engine kept refusing (beyond the paper).
  bool escape_blocked = false;
  // The drawer's success criterion: contact force on the hand and held object.
  double max_contact_force_N = 40.0;
};

struct TrialResult {
  int index = 0;
  Eigen::Vector3d p_WT_start = Eigen::Vector3d::Zero();   // hand start
  Eigen::Vector3d p_WO_target = Eigen::Vector3d::Zero();  // the randomised object (or fixed)
  bool success = false;
  double time_s = 0.0;      // simulated time to the goal (or to the failure)
  std::string failure;      // empty on success
  std::string final_state;  // template/state at the end
  double max_contact_force_N = 0.0;
};

struct TrialsReport {
  TrialTask task = TrialTask::kPour;
  std::vector<TrialResult> rows;
  [[nodiscard]] int successes() const;
};

// Runs the trials on `robot` in `scene` (which must have the task's objects). `progress`
// (optional) is called after each trial with (done, total).
[[nodiscard]] Expected<TrialsReport> run_trials(const Robot& robot, const Scene& scene,
                                                const TrialOptions& options,
                                                const std::function<void(int, int)>& progress = {});

}  // namespace scs
