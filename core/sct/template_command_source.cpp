#include "core/sct/template_command_source.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <optional>
#include <utility>

#include "core/sct/manifold_cues.h"

namespace scs {

namespace {

Eigen::Vector4f rgba(const float (&c)[4]) { return {c[0], c[1], c[2], c[3]}; }

// The automaton's command x as an arrow at the actual TCP p_WT: along the translation of
// phi_s(x, H_t) - H_t, the task-space motion x makes from the current target (eq. (1)).
// None for a command that only turns the hand (or no command).
std::optional<OverlayShape> command_arrow(const sct::SctEngine& engine, int s,
                                          const Eigen::Vector3d& x, const Eigen::Vector3d& p_WT,
                                          const Eigen::Vector4f& colour) {
  if (x.isZero()) return std::nullopt;
  const Eigen::Isometry3d& H = engine.pose();
  const Eigen::Vector3d v_W = engine.phi(s, x, H).translation() - H.translation();
  // One tick's motion is ~5e-5 m (gain 0.1 m/s, gamma 0.5, 1 ms): far above this.
  if (v_W.norm() < 1e-9) return std::nullopt;
  OverlayShape arrow;
  arrow.kind = OverlayShape::Kind::kArrow;
  arrow.X_WS.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), v_W.normalized())
          .toRotationMatrix();
  arrow.X_WS.translation() = p_WT;
  arrow.size = Eigen::Vector3d(TemplateCommandSource::kArrowShaftRadiusM,
                               TemplateCommandSource::kArrowShaftRadiusM,
                               TemplateCommandSource::kArrowLengthM);
  arrow.rgba = colour;
  return arrow;
}

}  // namespace

TemplateCommandSource::TemplateCommandSource(sct::Template t,
                                             std::shared_ptr<InputPipeline> pipeline,
                                             std::size_t sample_capacity)
    : template_def_(std::move(t)),
      pipeline_(std::move(pipeline)),
      ring_(std::max<std::size_t>(1, sample_capacity)) {
  status_.template_name = template_def_.name;
  for (const sct::State& s : template_def_.states) status_.states.push_back(s.name);
  status_.goal = template_def_.state_index(template_def_.goal);
  status_.current = template_def_.state_index(template_def_.initial);
}

Command TemplateCommandSource::next_command(std::int64_t tick, double t_s,
                                            const ControlLoop& loop) {
  const double sim_t_s = loop.sim().time_s();
  if (loop_watch_.is_new(loop)) {
    // First tick, or the runner was reset: a new loop, a new engine.
    controller_.reset();
    controller_ticks_ = 0;
    error_.clear();
    Expected<std::unique_ptr<SctController>> created =
        SctController::create(template_def_, loop, pipeline_, controller_options_);
    if (created) {
      controller_ = std::move(created.value());
    } else {
      error_ = created.error().str();
    }
    // The plot starts again with the new run (seq goes on, so readers see only new ones).
    const std::lock_guard<std::mutex> lock(mutex_);
    ring_size_ = 0;
  }
  apply_pending_reload(loop);
  apply_pending_jump(loop);
  // Toggles from the GUI, at the one sync point of the tick (before the controller reads
  // the input): the automaton's command drives this very tick, as a button press would.
  const int toggles = pending_toggles_.exchange(0, std::memory_order_relaxed);
  if (controller_ && toggles % 2 != 0) controller_->set_autonomy(!controller_->autonomy_on());
  if (!controller_) {
    if (pipeline_) (void)pipeline_->step(tick, t_s);  // devices stay live
    const std::lock_guard<std::mutex> lock(mutex_);
    status_.error = error_;
    status_.current = -1;
    status_.goal_reached = false;
    status_.user_silenced = false;
    status_.transitions.clear();
    status_.cues.clear();
    status_.autonomy_on = false;
    status_.automaton = AutomatonStatus{};
    status_.arrows.clear();
    ++status_.ticks;
    return Command{};  // the robot holds still
  }
  if (before_step_) before_step_(*controller_);
  Command cmd = controller_->next_command(tick, t_s, loop);
  const sct::StepResult& r = controller_->last();
  const sct::SctEngine& engine = controller_->engine();
  const sct::SciaStep& a = controller_->automaton_step();
  const bool on = controller_->autonomy_on();
  // A few shapes from a few frame look-ups: under a microsecond, so every tick (outside
  // the lock: status() readers never wait for it).
  std::vector<OverlayShape> cues = sct::manifold_cues(engine, r.state, r.X_WT_target);
  // Only a direction Alg. 1 chose means something (not a silenced or waiting automaton),
  // and not while an automatic motion ignores every command.
  std::vector<OverlayShape> arrows;
  if (a.status == sct::SciaStatus::kActive && !r.user_silenced) {
    const Eigen::Vector3d& x = on ? controller_->last_x() : controller_->ghost_x();
    if (std::optional<OverlayShape> arrow =
            command_arrow(engine, r.state, x, loop.grasp_pose().translation(),
                          rgba(on ? kDrivingRgba : kGhostRgba))) {
      arrows.push_back(*arrow);
    }
  }
  AutomatonStatus automaton;
  automaton.status = a.status;
  automaton.status_text = sct::to_string(a.status);
  automaton.kappa = a.kappa;
  automaton.best_loss = a.best_loss;
  automaton.transition = a.transition;
  const auto& states = engine.templ().states;
  if (a.state >= 0 && a.state < static_cast<int>(states.size()) && a.transition >= 0) {
    const auto& transitions = states[static_cast<std::size_t>(a.state)].transitions;
    if (a.transition < static_cast<int>(transitions.size())) {
      automaton.target = transitions[static_cast<std::size_t>(a.transition)].to;
    }
  }
  automaton.engine_x = controller_->last_x();
  automaton.user_x = controller_->last_input().x;
  automaton.automaton_x = controller_->ghost_x();
  const bool sample = controller_ticks_++ % kSampleEveryTicks == 0;

  const std::lock_guard<std::mutex> lock(mutex_);
  status_.error.clear();
  status_.current = r.state;
  status_.goal_reached = r.goal_reached;
  status_.user_silenced = r.user_silenced;
  status_.transitions = r.transitions;
  status_.cues = std::move(cues);
  status_.autonomy_on = on;
  status_.arrows = std::move(arrows);
  if (sample) {
    AutomatonSample& s = ring_[ring_head_];
    s.seq = next_seq_++;
    s.t_s = sim_t_s;
    s.user_x = automaton.user_x;
    s.automaton_x = automaton.automaton_x;
    s.kappa = automaton.kappa;
    s.loss = automaton.best_loss;
    s.autonomy_on = on;
    ring_head_ = (ring_head_ + 1) % ring_.size();
    ring_size_ = std::min(ring_size_ + 1, ring_.size());
    status_.last_sample_seq = s.seq;
  }
  status_.automaton = std::move(automaton);
  ++status_.ticks;
  return cmd;
}

int TemplateCommandSource::request_reload(sct::Template t) {
  const std::lock_guard<std::mutex> lock(mutex_);
  pending_reload_ = std::move(t);  // a newer request replaces one not yet applied
  return ++reload_requests_;
}

int TemplateCommandSource::request_jump(std::string state, bool run_automaton) {
  const std::lock_guard<std::mutex> lock(mutex_);
  pending_jump_ = JumpRequest{std::move(state), run_automaton};  // the newest one counts
  return ++jump_requests_;
}

void TemplateCommandSource::apply_pending_jump(const ControlLoop& loop) {
  std::optional<JumpRequest> jump;
  int request = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!pending_jump_) return;
    jump = std::move(pending_jump_);
    pending_jump_.reset();
    request = jump_requests_;
  }
  std::string error;
  if (!controller_) {
    error = "the template is not running";
  } else {
    const sct::Template& t = controller_->engine().templ();
    const int s = t.state_index(jump->state);
    if (s < 0) {
      error = "template '" + t.name + "' has no state '" + jump->state + "'";
    } else {
      controller_->jump(s, loop, jump->run_automaton);
    }
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  status_.jump_requests_done = request;
  status_.jump_error = std::move(error);
}

sct::Template TemplateCommandSource::definition() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return template_def_;
}

void TemplateCommandSource::apply_pending_reload(const ControlLoop& loop) {
  std::optional<sct::Template> t;
  int request = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!pending_reload_) return;
    t = std::move(pending_reload_);
    pending_reload_.reset();
    request = reload_requests_;
  }
  std::string error;
  if (controller_) {
    Expected<void> done = controller_->reload(*t, loop);
    if (!done) error = done.error().str();
  } else {
    // Not running (the previous template could not run here): the new one starts afresh.
    Expected<std::unique_ptr<SctController>> created =
        SctController::create(*t, loop, pipeline_, controller_options_);
    if (created) {
      controller_ = std::move(created.value());
      controller_ticks_ = 0;
      error_.clear();
    } else {
      error = created.error().str();
    }
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  status_.reload_requests_done = request;
  status_.reload_error = error;
  if (!error.empty()) return;  // the running template stays
  template_def_ = std::move(*t);
  ++status_.revision;
  status_.template_name = template_def_.name;
  status_.states.clear();
  for (const sct::State& s : template_def_.states) status_.states.push_back(s.name);
  status_.goal = template_def_.state_index(template_def_.goal);
}

void TemplateCommandSource::idle(double t_s) {
  if (pipeline_) pipeline_->poll_idle(t_s);
}

TaskStatus TemplateCommandSource::status() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

std::vector<AutomatonSample> TemplateCommandSource::samples_since(std::uint64_t after_seq) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<AutomatonSample> out;
  // The buffer holds consecutive seqs, newest at next_seq_ - 1.
  const std::uint64_t newest = next_seq_ - 1;
  if (ring_size_ == 0 || after_seq >= newest) return out;
  const std::size_t n = std::min<std::size_t>(ring_size_, newest - after_seq);
  out.reserve(n);
  const std::size_t first = (ring_head_ + ring_.size() - n) % ring_.size();
  for (std::size_t i = 0; i < n; ++i) out.push_back(ring_[(first + i) % ring_.size()]);
  return out;
}

}  // namespace scs
