#include "core/arbitration/arbitration_command_source.h"

#include <utility>

#include "core/sim/scene.h"

namespace scs {

using Phase = ArbitrationController::Phase;

ArbitrationCommandSource::ArbitrationCommandSource(std::shared_ptr<InputPipeline> pipeline,
                                                   arb::ArbitrationSettings settings,
                                                   arb::ArbitrationMethod method,
                                                   std::shared_ptr<const arb::ReachAgent> agent,
                                                   ArbitrationControllerOptions options)
    : pipeline_(std::move(pipeline)),
      settings_(std::move(settings)),
      options_(std::move(options)),
      agent_(std::move(agent)),
      method_(method) {
  status_.method = method;
  status_.seed = settings_.seed;
  status_.annealing_variant = settings_.annealing.variant;
  status_.discretized_rule = settings_.discretized.rule;
}

void ArbitrationCommandSource::set_method(arb::ArbitrationMethod method) {
  const std::lock_guard<std::mutex> lock(mutex_);
  method_ = method;
  status_.method = method;
}

arb::ArbitrationMethod ArbitrationCommandSource::method() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return method_;
}

ArbitrationStatus ArbitrationCommandSource::status() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

bool ArbitrationCommandSource::take_next_trial_request() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(next_trial_requested_, false);
}

void ArbitrationCommandSource::idle(double t_s) {
  if (pipeline_) pipeline_->poll_idle(t_s);
}

void ArbitrationCommandSource::start_trial(const ControlLoop& loop, arb::ArbitrationMethod method) {
  // Which trial the fresh scene is for: the next after a grasped goal, a new run after the
  // last, else (a reset mid-trial, or the first tick) the same one again.
  if (controller_) {
    if (controller_->phase() == Phase::kTrialDone) {
      ++trial_;
    } else if (controller_->phase() == Phase::kFinished) {
      trial_ = 0;
      finished_.clear();
      previous_series_.clear();
      previous_series_trial_ = -1;
    }
  }
  controller_.reset();
  error_.clear();
  ticks_ = 0;
  published_steps_ = 0;
  trial_recorded_ = false;
  ArbitrationControllerOptions options = options_;
  options.method = method;
  options.first_trial = trial_;
  Expected<std::unique_ptr<ArbitrationController>> made =
      ArbitrationController::create(loop, settings_, options, agent_);
  if (made) {
    controller_ = std::move(made.value());
  } else {
    error_ = made.error().str();
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  next_trial_requested_ = false;  // a reset answered it
  ArbitrationStatus fresh;        // what the previous trial showed goes
  fresh.method = method_;
  fresh.seed = settings_.seed;
  fresh.annealing_variant = settings_.annealing.variant;
  fresh.discretized_rule = settings_.discretized.rule;
  fresh.error = error_;
  fresh.finished = finished_;
  fresh.revision = status_.revision + 1;
  status_ = std::move(fresh);
}

Command ArbitrationCommandSource::next_command(std::int64_t tick, double t_s,
                                               const ControlLoop& loop) {
  const arb::ArbitrationMethod method = this->method();  // the sync point of set_method()
  // First tick, or the runner was reset: a new loop, a fresh scene for a trial.
  if (loop_watch_.is_new(loop)) {
    start_trial(loop, method);
  }
  InputCommand input;
  if (pipeline_) input = pipeline_->step(tick, t_s);  // devices stay live in any case
  if (!controller_) return Command{};                 // the robot holds still
  if (controller_->method() != method) controller_->set_method(method);

  const Phase phase_before = controller_->phase();
  const Command cmd = controller_->next_command(input, loop);
  const std::size_t n_steps = controller_->steps().size();
  if (controller_->trial().done() && !trial_recorded_) {
    const ArbitrationTrial& t = controller_->trial();
    finished_.push_back({t.goal, t.method, t.completion_time_s(), t.steps, t.robot_authority(),
                         t.intervention_share(), true});
    trial_recorded_ = true;
  }
  if (controller_->phase() == Phase::kTrialDone && input.is_pressed(Action::kGripperOpen)) {
    const std::lock_guard<std::mutex> lock(mutex_);
    next_trial_requested_ = true;  // the window resets the runner: the next trial's scene
  }
  const bool changed = controller_->phase() != phase_before || n_steps != published_steps_;
  if (ticks_++ % kRefreshEveryTicks == 0 || changed) publish(loop);
  return cmd;
}

ReachGoalView reach_goal_view(const ArbitrationController& controller, const ControlLoop& loop) {
  ReachGoalView view;
  view.goal = controller.current_goal();
  if (const SceneObject* o = loop.sim().scene().find(view.goal)) view.rgba = o->rgba;
  return view;
}

void ArbitrationCommandSource::publish(const ControlLoop& loop) {
  const ArbitrationController& c = *controller_;
  const std::vector<ArbitrationStepRecord>& steps = c.steps();
  published_steps_ = steps.size();

  ArbitrationStatus s;
  s.running = true;
  s.phase = c.phase();
  const ReachGoalView goal = reach_goal_view(c, loop);
  s.goal = goal.goal;
  s.goal_rgba = goal.rgba;
  s.trial_done = c.trial().done();
  s.goal_reached = !s.trial_done && c.trial().reached_s >= 0.0;
  s.trial = c.current_trial();
  s.goal_order = c.goal_order();
  s.seed = settings_.seed;  // the goal order's (each trial's annealer derives its own)
  s.agent = c.agent().name();
  s.annealing_variant = settings_.annealing.variant;
  s.discretized_rule = settings_.discretized.rule;
  s.trial_robot_authority = c.trial().robot_authority();
  s.trial_intervention_share = c.trial().intervention_share();
  if (!steps.empty()) {
    const ArbitrationStepRecord& r = steps.back();
    ArbitrationStepView v;
    v.trial = r.trial;
    v.step = r.step;
    v.t_s = r.t_s;
    v.tau_s = r.tau_s;
    v.a_H = r.a_H;
    v.a_R = r.a_R;
    v.beta = r.result.beta;
    v.alpha = r.result.alpha;
    v.e_x = r.result.e_x;
    v.correct = r.result.correct;
    v.method = r.method;
    s.last_step = v;
    s.series_trial = c.current_trial();
    s.series.reserve(steps.size());
    for (std::size_t i = 0; i < steps.size(); ++i) {
      s.series.push_back(
          {steps[i].step, steps[i].result.beta, steps[i].result.e_x, steps[i].method});
    }
    if (s.trial_done) {
      previous_series_trial_ = s.series_trial;
      previous_series_ = s.series;
    }
  } else {
    // A fresh trial before its first step: the last finished trial's steps stay shown.
    s.series_trial = previous_series_trial_;
    s.series = previous_series_;
  }
  s.finished = finished_;
  s.ticks = ticks_;

  const std::lock_guard<std::mutex> lock(mutex_);
  s.method = method_;  // a switch requested since this tick's start shows at once
  s.revision = status_.revision + 1;
  status_ = std::move(s);
}

}  // namespace scs
