#include "core/study/live_trial.h"

namespace scs::study {

LiveTrial::LiveTrial(TrialSink& sink, std::unique_ptr<LiveTask> task, LiveTrialHooks hooks)
    : sink_(sink), task_(std::move(task)), hooks_(std::move(hooks)) {
  stage_ = task_->template_stage();
}

Command LiveTrial::next_command(std::int64_t tick, double t_s, const ControlLoop& loop) {
  if (ended_.load()) {
    task_->idle(t_s);  // devices stay live
    return Command{};  // the trial is over: the robot holds still
  }
  const bool fresh = &loop != loop_ || loop.sim().time_s() < last_t_s_;
  if (loop_ == nullptr || awaiting_scene_) {
    // A loop that has run already is the one before the trial's reset (or the goal's).
    if (loop_ == nullptr && ((hooks_.ready && !hooks_.ready()) || loop.sim().time_s() != 0.0)) {
      task_->idle(t_s);
      return Command{};
    }
    if (awaiting_scene_ && (!fresh || loop.sim().time_s() != 0.0)) {
      last_t_s_ = loop.sim().time_s();
      task_->idle(t_s);
      return Command{};
    }
    if (Expected<void> ok = task_->start(loop); !ok) {
      finish(loop, false, ok.error().message);
      return Command{};
    }
    loop_ = &loop;
    awaiting_scene_ = false;
    const std::lock_guard lock(mutex_);
    status_.started = true;
  } else if (fresh) {
    finish(loop, false, "the simulation was reset during the trial");
    return Command{};
  }
  last_t_s_ = loop.sim().time_s();
  t_before_s_ = last_t_s_;
  command_ = task_->command(tick, t_s, loop);
  return command_;
}

void LiveTrial::idle(double t_s) { task_->idle(t_s); }

void LiveTrial::ticked(const SampleRecord& sample, ControlLoop& loop) {
  if (ended_.load() || loop_ != &loop || awaiting_scene_) return;
  task_->ticked(sample, loop, sink_, command_, t_before_s_);
  last_t_s_ = loop.sim().time_s();
  std::optional<LiveTrialHud> hud;
  if (ticks_++ % kHudEveryTicks == 0) hud = task_->hud(loop, ticks_);
  {
    const std::lock_guard lock(mutex_);
    if (hud) status_.hud = std::move(*hud);
    status_.t_s = sink_.t_offset_s + sample.t_s;
    status_.state = task_->state();
    stage_ = task_->template_stage();
  }
  if (const std::optional<TrialVerdict>& v = task_->judge()->verdict()) {
    return finish(loop, v->success, v->failure);
  }
  if (task_->wants_fresh_scene()) {
    if (!hooks_.fresh_scene) return finish(loop, false, "no fresh scene for the next goal");
    awaiting_scene_ = true;
    hooks_.fresh_scene();
  }
}

void LiveTrial::finish(const ControlLoop& loop, bool success, std::string failure) {
  TrialOutcome out;
  out.success = success && failure.empty();
  out.failure = out.success ? "" : (failure.empty() ? "goal not reached" : failure);
  out.duration_s = task_->duration_s(loop);
  if (const TaskJudge* judge = task_->judge()) out.metrics_json = judge->metrics_json();
  out.final_state_json = final_state_json(loop);
  out.input_recording = task_->recording();
  {
    const std::lock_guard lock(mutex_);
    outcome_ = std::move(out);
    status_.ended = true;
  }
  ended_.store(true);
  ended_cv_.notify_all();
}

Expected<TrialOutcome> LiveTrial::wait() {
  std::unique_lock lock(mutex_);
  ended_cv_.wait(lock, [this] { return outcome_.has_value() || !cancelled_.empty(); });
  if (!cancelled_.empty() && !outcome_) {
    return Diagnostic{"", 0, 0, cancelled_, ""};
  }
  return *outcome_;
}

void LiveTrial::cancel(const std::string& why) {
  {
    const std::lock_guard lock(mutex_);
    cancelled_ = why.empty() ? std::string("the trial was cancelled") : why;
  }
  ended_.store(true);
  ended_cv_.notify_all();
}

LiveTrialStatus LiveTrial::status() const {
  const std::lock_guard lock(mutex_);
  return status_;
}

std::shared_ptr<TemplateCommandSource> LiveTrial::stage() const {
  const std::lock_guard lock(mutex_);
  return stage_;
}

Expected<std::shared_ptr<LiveTrial>> make_live_trial(const Condition& c, std::uint64_t seed,
                                                     TrialSink& sink,
                                                     const std::shared_ptr<InputPipeline>& pipeline,
                                                     LiveTrialHooks hooks,
                                                     const std::string& protocol_source,
                                                     std::shared_ptr<const arb::ReachAgent> agent) {
  Expected<std::unique_ptr<LiveTask>> task =
      make_live_task(c, seed, LiveInput{pipeline, nullptr}, std::move(agent), protocol_source);
  if (!task) return task.error();
  return std::make_shared<LiveTrial>(sink, std::move(task.value()), std::move(hooks));
}

}  // namespace scs::study
