#pragma once
// The automaton's experiments of sct-integrated-autonomy §V-B (Table II): a task run again
// and again with the automaton switched on at the start, from random hand starts and
// object positions in bounded boxes, judged by the paper's success criteria. Headless,
// deterministic per (seed, trial): trial i draws from its own seeded RNG.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"

namespace scs {
class ControlLoop;
struct SampleRecord;
}  // namespace scs

namespace scs::study {

enum class TrialTask {
  kPour,          // grasp the bottle, then pour over the mug (mug placed at random)
  kGraspRelease,  // pick-and-place with the bottle placed at random (Table II's row)
  kDrawer,        // open the drawer
  kPickAndPlace,  // pick-and-place with the bottle where the scene puts it
  kFarDrawer,     // open a drawer out of the arm's reach from the start (kitchen scene)
};
[[nodiscard]] const char* to_string(TrialTask task);
[[nodiscard]] std::optional<TrialTask> trial_task_from_name(std::string_view name);
// The scene a task runs in unless one is given: "kitchen" for far-drawer, else "table".
[[nodiscard]] const char* default_scene(TrialTask task);
// The task whose trial runs `template_name` with the automaton (a batch sweep's sct_trial
// task): pour -> pour, pick-and-place -> grasp-release (the bottle placed at random, Table
// II's row), drawer-open -> drawer (far-drawer in the kitchen scene); else none.
[[nodiscard]] std::optional<TrialTask> trial_task_for_template(std::string_view template_name,
                                                               std::string_view scene);
// Simulated seconds a trial gets unless told: 60, and 120 for far-drawer, whose hand first
// travels about 1.1 m at the automaton's ~5 cm/s (docs/sct-yaml.md: gamma 0.5).
[[nodiscard]] double default_timeout_s(TrialTask task);

struct SctTrialOptions {
  TrialTask task = TrialTask::kPour;
  int trials = 15;
  int first_trial = 0;  // run trials first_trial .. first_trial + trials - 1
  std::uint64_t seed = 1;
  // Where the hand starts, in W (metres). Empty: the robot's home TCP +- (8, 8, 4) cm.
  std::optional<Eigen::AlignedBox3d> start_box_W;
  double timeout_s = 60.0;  // per trial, simulated
  // The automaton's loss gets the robot's manipulability term (beyond the paper).
  bool manipulability = false;
  // The automaton remembers directions the engine kept refusing (beyond the paper).
  bool escape_blocked = false;
  // Whole-body control on robots with a mobile base or torso (false: `--arm-only`).
  bool whole_body = true;
  // Every task's safety criterion ("robot forces not exceeding a safety threshold", the
  // studio's 40 N rule): the peak contact force on the hand and the held object, and on
  // any other robot body (Simulation::body_contact_force_N: a torso or base in the table).
  double max_contact_force_N = 40.0;
};

// What the judge sees of a trial: the world at its end, and the few facts of its course
// that the end cannot show (the states it went through, how high the object was lifted).
struct SctTrialOutcome {
  TrialTask task = TrialTask::kPour;
  bool goal_reached = false;  // every template of the task reached its goal
  std::vector<std::string> states_visited;
  std::string grasped_object;                                    // at the end; "" if none
  Eigen::Isometry3d X_WO_start = Eigen::Isometry3d::Identity();  // judged object, start
  Eigen::Isometry3d X_WO_final = Eigen::Isometry3d::Identity();  // judged object, end
  double max_lift_m = 0.0;  // highest rise of the judged object above its start
  double max_contact_force_N = 0.0;
};

// The paper's success criteria (§V-B) on the final state, plus the force rule. Returns the
// failure reason, empty on success.
[[nodiscard]] std::string judge_trial(const SctTrialOutcome& outcome,
                                      const SctTrialOptions& options);

struct SctTrialResult {
  int index = 0;
  Eigen::Vector3d p_WT_start = Eigen::Vector3d::Zero();   // hand start
  Eigen::Vector3d p_WO_target = Eigen::Vector3d::Zero();  // the judged object at the start
  Eigen::Vector3d p_WO_final = Eigen::Vector3d::Zero();   // the judged object at the end
  double object_tilt_final_rad = 0.0;                     // its axis from the vertical
  bool success = false;
  double time_s = 0.0;      // simulated time to the goal (or to the failure)
  std::string failure;      // empty on success
  std::string final_state;  // template/state at the end
  // Peaks over 10 ms windows: the surroundings on hand and held object (or on another
  // robot body, whichever is larger), and the grip.
  double max_contact_force_N = 0.0;
  double max_grip_force_N = 0.0;
  int start_draws = 0;  // hand starts drawn until one was clear of the objects
};

// A row's numbers as `trials --json` prints them and a batch `sct_trial` run stores them
// (its metrics): everything but success, time and failure, which each states its own way.
[[nodiscard]] nlohmann::json trial_row_json(const SctTrialResult& row);

struct SctTrialsReport {
  TrialTask task = TrialTask::kPour;
  std::vector<SctTrialResult> rows;
  [[nodiscard]] int successes() const;
};

// Called after every control tick of a trial (tests, tracing).
using TrialTickObserver =
    std::function<void(int trial, const ControlLoop& loop, const SampleRecord& sample)>;

// Runs the trials on `robot` in `scene` (which must have the task's objects). `progress`
// (optional) is called after each trial with (done, total).
[[nodiscard]] Expected<SctTrialsReport> run_trials(
    const Robot& robot, const Scene& scene, const SctTrialOptions& options,
    const std::function<void(int, int)>& progress = {}, const TrialTickObserver& observer = {});

}  // namespace scs::study
