#include "core/control/template_command_source.h"

#include <utility>

#include "core/sct/manifold_cues.h"

namespace scs {

TemplateCommandSource::TemplateCommandSource(sct::Template t,
                                             std::shared_ptr<InputPipeline> pipeline)
    : template_def_(std::move(t)), pipeline_(std::move(pipeline)) {
  status_.template_name = template_def_.name;
  for (const sct::State& s : template_def_.states) status_.states.push_back(s.name);
  status_.goal = template_def_.state_index(template_def_.goal);
  status_.current = template_def_.state_index(template_def_.initial);
}

Command TemplateCommandSource::next_command(std::int64_t tick, double t_s,
                                            const ControlLoop& loop) {
  const double sim_t_s = loop.sim().time_s();
  const bool restarted = sim_t_s < last_sim_t_s_;
  last_sim_t_s_ = sim_t_s;
  if (loop_ != &loop || restarted) {
    // First tick, or the runner was reset: a new loop, a new engine.
    loop_ = &loop;
    controller_.reset();
    error_.clear();
    Expected<std::unique_ptr<SctController>> created =
        SctController::create(template_def_, loop, pipeline_);
    if (created) {
      controller_ = std::move(created.value());
    } else {
      error_ = created.error().str();
    }
  }
  if (!controller_) {
    if (pipeline_) (void)pipeline_->step(tick, t_s);  // devices stay live
    const std::lock_guard<std::mutex> lock(mutex_);
    status_.error = error_;
    status_.current = -1;
    status_.goal_reached = false;
    status_.user_silenced = false;
    status_.transitions.clear();
    status_.cues.clear();
    ++status_.ticks;
    return Command{};  // the robot holds still
  }
  Command cmd = controller_->next_command(tick, t_s, loop);
  const sct::StepResult& r = controller_->last();
  // A few shapes from a few frame look-ups: under a microsecond, so every tick (outside
  // the lock: status() readers never wait for it).
  std::vector<OverlayShape> cues =
      sct::manifold_cues(controller_->engine(), r.state, r.X_WT_target);
  const std::lock_guard<std::mutex> lock(mutex_);
  status_.error.clear();
  status_.current = r.state;
  status_.goal_reached = r.goal_reached;
  status_.user_silenced = r.user_silenced;
  status_.transitions = r.transitions;
  status_.cues = std::move(cues);
  ++status_.ticks;
  return cmd;
}

void TemplateCommandSource::idle(double t_s) {
  if (pipeline_) pipeline_->poll_idle(t_s);
}

TaskStatus TemplateCommandSource::status() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

}  // namespace scs
