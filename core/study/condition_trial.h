#pragma once
// One trial of a protocol's condition, run headless with a scripted user as the synthetic
// participant, every tick shown to a TrialSink (the session engine's sampler). Every
// scripted user takes its parameters from one participant model
// (core/study/participant_model.h, docs/synthetic-participants.md):
// - classic modes / adaptive DoF, shelf task: the Shelf task's scripted user
//   (core/study/dof_study.h), drawn from the model's Shelf ranges, one run of the task
//   (all its objects) per trial;
// - arbitration, reach and grasp: the reach task's scripted user with the model's
//   reaction times, error rate and axis (core/study/arbitration_study.h), every goal cube
//   once per trial;
// - a template with the automaton: the participant presses the autonomy button at the
//   start of each template, after the model's autonomy_press_delay_s (the robot stands
//   still until then), and lets the automaton carry the task through;
// - a template driven by hand: core/study/template_hand_user.h;
// - direct, reach and grasp: core/study/direct_scripted_user.h steers the TCP to every
//   goal cube once per trial, in the order an arbitration trial takes them, each on a
//   fresh scene (the direct scheme on the shelf task has no scripted user yet).
// Each trial runs on its own headless Session (TrialResources::trial_session), which
// builds the scheme's loop and controllers; its replay builds them the same way.
// The task's time limit holds for the whole trial. Deterministic given the condition, the
// user and the trial's seed.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/session/session.h"
#include "core/sim/scene.h"
#include "core/study/participant_model.h"
#include "core/study/protocol.h"

namespace scs::arb {
class ReachAgent;
}

namespace scs::study {

// The two presets by name (participant models, core/study/participant_model.h).
enum class SyntheticUser { kBeginner, kExpert };
[[nodiscard]] const char* user_name(SyntheticUser u);
[[nodiscard]] std::optional<SyntheticUser> synthetic_user_from_name(const std::string& name);
// builtin_participant() of the preset.
[[nodiscard]] ParticipantModel participant_of(SyntheticUser u);

// Sees every control tick of a trial; `channel` holds the values of the condition's method
// variables (trial_channels()) after the tick.
class TrialSink {
 public:
  virtual ~TrialSink() = default;
  virtual void tick(const SampleRecord& sample, const ControlLoop& loop,
                    const std::vector<double>& channel) = 0;
  virtual void event(double t_s, const std::string& kind, const std::string& detail) = 0;
  // Asked after every tick: true ends the trial there (the experimenter aborted it).
  [[nodiscard]] virtual bool stop_requested() { return false; }
  // Added to the times of the ticks and events: a trial that runs several control loops
  // in turn (one per goal) keeps one clock.
  double t_offset_s = 0.0;
};

// Logs the events every scheme shares, headless and live: grasps, releases, the physics
// guard's restores.
void log_sim_events(const SampleRecord& sample, TrialSink& sink);

// The method variables a condition's samples carry, with units in their names.
[[nodiscard]] std::vector<std::string> trial_channels(const Condition& c);

struct TrialOutcome {
  bool success = false;
  std::string failure;    // empty on success
  double duration_s = 0;  // simulated completion time
  std::string metrics_json = "{}";
  std::string final_state_json = "{}";
  // What the participant did, tick by tick (core/study/trial_recording.h): a replay's input.
  std::string input_recording;
};

// The templates a template condition runs in turn (a new SctController each, on one loop).
[[nodiscard]] std::vector<std::string> template_sequence(const std::string& name);

// The control loop a trial of `c` runs on: the defaults, with the IK seeded from the trial
// (`seed`) in a template condition. A headless trial, its replay and the GUI's live trial
// (the runner reset for it) all build their loop from this.
[[nodiscard]] ControlLoopOptions trial_loop_options(const Condition& c, std::uint64_t seed);

// What trials share: robots and scenes loaded once (shared, never copied, by every
// trial's session), the arbitration agent.
class TrialResources {
 public:
  [[nodiscard]] Expected<std::shared_ptr<const Robot>> robot(const std::string& id);
  [[nodiscard]] Expected<std::shared_ptr<const Scene>> scene(const std::string& name);
  [[nodiscard]] Expected<std::shared_ptr<const arb::ReachAgent>> reach_agent();

  // A headless session with the condition's robot and scene whose trial of the
  // condition's scheme has started with the trial's seed (Session::start_trial()): the
  // one set-up a trial and its replay share. The seed is the IK's and the automaton's
  // (template k of the sequence: seed + k) and the arbitration goal order's.
  [[nodiscard]] Expected<std::unique_ptr<Session>> trial_session(const Condition& c,
                                                                 std::uint64_t seed);

 private:
  std::map<std::string, std::shared_ptr<const Robot>> robots_;
  std::map<std::string, std::shared_ptr<const Scene>> scenes_;
  std::shared_ptr<const arb::ReachAgent> agent_;
};

[[nodiscard]] Expected<TrialOutcome> run_condition_trial(const Condition& c,
                                                         const ParticipantModel& user,
                                                         std::uint64_t trial_seed,
                                                         TrialResources& resources,
                                                         TrialSink& sink);
// The same with a built-in preset (participant_of).
[[nodiscard]] Expected<TrialOutcome> run_condition_trial(const Condition& c, SyntheticUser user,
                                                         std::uint64_t trial_seed,
                                                         TrialResources& resources,
                                                         TrialSink& sink);

// The template task's judge beyond its goal state: what the hand did not hold (`held`, per
// scene object) stays where the scene put it, upright ("no significant collision", as the
// automaton's experiments judge the mug: 1 cm, 0.1 rad). The failure ("mug pushed", "mug
// tipped"), empty when nothing was disturbed.
[[nodiscard]] std::string disturbed_object(const Simulation& sim, const std::vector<bool>& held);

// The robot and the scene's objects at the end of a trial, every number round-tripping
// exactly (a replay compares it bit for bit). capture() copies, json() writes.
struct FinalState {
  double t_s = 0.0;
  std::vector<double> q_rad;
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  std::string grasped_object;
  std::vector<std::string> names;
  std::vector<Eigen::Isometry3d> X_WO;
  void capture(const ControlLoop& loop);
  [[nodiscard]] std::string json() const;
};
[[nodiscard]] std::string final_state_json(const ControlLoop& loop);

}  // namespace scs::study
