#pragma once
// The reach-and-grasp task with adaptive arbitration (core/arbitration/arbitration_controller.h,
// adaptive-arbitration-expertise §V) as the GUI runner's command source. Like
// DofCommandSource, a controller is built lazily on the sim thread for the loop it ticks.
// A controller runs one trial and each trial starts from a fresh scene, so a runner reset
// moves on: after a grasped goal (kTrialDone) to the next trial of the order, mid-trial to
// the same trial again (its steps dropped), after the last trial to a new run from the
// first. The finished trials are kept across resets. The source does not reset the runner
// itself: when the user opens the gripper on a finished trial it raises
// take_next_trial_request() for the window, which owns the runner.
//
// Qt-free; set_method(), status() and take_next_trial_request() may be called from any
// thread. The method switch is applied on the sim thread at the next tick, so it takes
// effect at the next step (§V-B: the baselines are switchable at run time).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/arbitration/adaptive_arbitration.h"
#include "core/arbitration/arbitration_controller.h"
#include "core/arbitration/arbitration_settings.h"
#include "core/arbitration/reach_agent.h"
#include "core/control/command_source.h"
#include "core/input/input_pipeline.h"

namespace scs {

// One step of a trial, for the plot of beta and e_x over steps (Fig. 4).
struct ArbitrationSeriesPoint {
  int step = 0;  // 1-based within the trial
  double beta = 1.0;
  double e_x = 1.0;
  arb::ArbitrationMethod method = arb::ArbitrationMethod::kAdaptive;  // of this step
};

// The last step in full: what the user pressed, what the agent wanted, what was blended.
struct ArbitrationStepView {
  int trial = 0;  // index into goal_order
  int step = 0;   // 1-based within the trial
  double t_s = 0.0;
  double tau_s = 0.0;  // response time (Alg. 1)
  DiscreteAction a_H = DiscreteAction::kPlusX;
  DiscreteAction a_R = DiscreteAction::kPlusX;
  double beta = 1.0;
  double alpha = 1.0;
  double e_x = 1.0;
  bool correct = false;
  arb::ArbitrationMethod method = arb::ArbitrationMethod::kAdaptive;
};

// A trial's metrics (§V-B): completion time, steps, intervention two ways (Fig. 7).
struct ArbitrationTrialView {
  std::string goal;
  arb::ArbitrationMethod method = arb::ArbitrationMethod::kAdaptive;  // of its last step
  double completion_time_s = -1.0;                                    // -1 while running
  int steps = 0;
  double robot_authority = 0.0;     // mean of 1 - beta over the steps
  double intervention_share = 0.0;  // steps with beta != 1 / steps
  bool done = false;
};

struct ArbitrationStatus {
  // The method of the next step (a requested switch not yet applied included).
  arb::ArbitrationMethod method = arb::ArbitrationMethod::kAdaptive;
  bool running = false;  // a controller drives (false before the first tick, or on error)
  ArbitrationController::Phase phase = ArbitrationController::Phase::kWaiting;
  std::string goal;  // the current trial's goal (still the grasped one while it is done)
  Eigen::Vector4d goal_rgba{0.7, 0.7, 0.7, 1.0};  // its colour in the scene
  bool goal_reached = false;  // the hand got within the goal tolerance: close the gripper
  bool trial_done = false;    // the goal is grasped (kTrialDone, or kFinished for the last)
  int trial = 0;              // index into goal_order
  std::vector<std::string> goal_order;  // shuffled from seed (recorded)
  std::uint64_t seed = 0;
  std::string agent;  // a_R's name ("greedy", "dqn")
  arb::AnnealingVariant annealing_variant = arb::AnnealingVariant::kSymmetric;   // settings'
  arb::DiscretizedRule discretized_rule = arb::DiscretizedRule::kOptimalAction;  // settings'
  std::optional<ArbitrationStepView> last_step;
  // The current trial's Fig. 7 figures so far (0 before its first step).
  double trial_robot_authority = 0.0;
  double trial_intervention_share = 0.0;
  // The steps of the trial shown in the plot: the current one, or (until the next trial's
  // first step) the one finished last.
  int series_trial = -1;
  std::vector<ArbitrationSeriesPoint> series;
  std::vector<ArbitrationTrialView> finished;  // done trials of this run, in order
  std::string error;                           // why no controller could be made
  std::int64_t ticks = 0;                      // ticks of the current trial
  std::uint64_t revision = 0;                  // +1 per refresh
};

// The goal `controller` pursues now and its colour in the scene: what the Arbitration
// dock and the participant's smart glasses show, for the GUI's scheme and a live trial.
struct ReachGoalView {
  std::string goal;
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};
};
[[nodiscard]] ReachGoalView reach_goal_view(const ArbitrationController& controller,
                                            const ControlLoop& loop);

class ArbitrationCommandSource final : public CommandSource {
 public:
  // The status is refreshed every this many ticks (50 Hz at 1 kHz), and at once when a
  // step starts or ends or a trial ends.
  static constexpr int kRefreshEveryTicks = 20;

  // `agent` null = the greedy policy (core/arbitration/reach_agent.h). `options.method` and
  // `options.first_trial` are the source's to set.
  ArbitrationCommandSource(std::shared_ptr<InputPipeline> pipeline,
                           arb::ArbitrationSettings settings, arb::ArbitrationMethod method,
                           std::shared_ptr<const arb::ReachAgent> agent = nullptr,
                           ArbitrationControllerOptions options = {});

  [[nodiscard]] Command next_command(std::int64_t tick, double t_s,
                                     const ControlLoop& loop) override;
  void idle(double t_s) override;

  // Any thread: the method of the next step.
  void set_method(arb::ArbitrationMethod method);
  [[nodiscard]] arb::ArbitrationMethod method() const;
  [[nodiscard]] ArbitrationStatus status() const;
  // Any thread: true once after the user asked for the next trial (opened the gripper with
  // the finished trial's goal in the hand); the caller then resets the runner.
  [[nodiscard]] bool take_next_trial_request();
  [[nodiscard]] const arb::ArbitrationSettings& settings() const { return settings_; }

 private:
  void start_trial(const ControlLoop& loop, arb::ArbitrationMethod method);
  void publish(const ControlLoop& loop);

  std::shared_ptr<InputPipeline> pipeline_;
  const arb::ArbitrationSettings settings_;
  const ArbitrationControllerOptions options_;
  std::shared_ptr<const arb::ReachAgent> agent_;
  // Sim thread only.
  std::unique_ptr<ArbitrationController> controller_;
  LoopWatch loop_watch_;  // a new loop or a reset: the next trial's controller
  std::string error_;
  std::int64_t ticks_ = 0;
  int trial_ = 0;  // the trial the controller runs
  std::size_t published_steps_ = 0;
  bool trial_recorded_ = false;                 // the controller's done trial is in finished_
  std::vector<ArbitrationTrialView> finished_;  // across resets
  int previous_series_trial_ = -1;              // the last finished trial's steps, plotted
  std::vector<ArbitrationSeriesPoint> previous_series_;  // until the next trial's first step

  mutable std::mutex mutex_;
  arb::ArbitrationMethod method_;      // guarded by mutex_: the requested method
  ArbitrationStatus status_;           // guarded by mutex_
  bool next_trial_requested_ = false;  // guarded by mutex_
};

}  // namespace scs
