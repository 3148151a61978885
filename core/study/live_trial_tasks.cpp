// The task kinds a LiveTrial runs (core/study/live_trial.h): the condition's controllers
// built as a headless trial builds them, the person's input from the pipeline, the task's
// judge (core/study/task_judge.h), the events and samples a headless trial logs.
#include <nlohmann/json.hpp>

#include "core/adaptive_dof/adaptive_dof_controller.h"
#include "core/arbitration/arbitration_controller.h"
#include "core/arbitration/arbitration_settings.h"
#include "core/sct/sct_yaml.h"
#include "core/study/live_trial.h"
#include "core/study/trial_recording.h"

namespace scs::study {
namespace {

// --- template_goal ---------------------------------------------------------------------

// The person's device input drives each template as a headless trial's scripted user does
// (core/study/condition_trial.cpp): the stick's x and the gripper buttons through the
// recording's TemplateInputApplier, the autonomy button as its events (only where the
// condition has the automaton), on a controller seeded as the headless trial seeds its own.
class LiveTemplateTask final : public LiveTask {
 public:
  LiveTemplateTask(const Condition& c, std::uint64_t seed, LiveInput input,
                   std::vector<std::shared_ptr<TemplateCommandSource>> stages)
      : condition_(c), input_(std::move(input)), stages_(std::move(stages)), recorder_(c, seed) {
    for (std::size_t k = 0; k < stages_.size(); ++k) {
      SctControllerOptions options;  // as Session::next_template builds template k's
      options.automaton.seed = seed + k;
      stages_[k]->set_trial_hooks(options, [this](SctController& sct) { apply_input(sct); });
    }
  }

  Expected<void> start(const ControlLoop& loop) override {
    judge_.emplace(condition_.task.time_limit_s, loop, static_cast<int>(stages_.size()));
    recorder_.template_start();
    return {};
  }

  Command command(std::int64_t tick, double t_s, const ControlLoop& loop) override {
    input_now_ = input_.step(tick, t_s);
    recorded_ = false;
    const Command command = stages_[stage_]->next_command(tick, t_s, loop);  // apply_input()
    if (!recorded_) recorder_.template_x(std::nullopt);  // no controller: a tick all the same
    return command;
  }

  void ticked(const SampleRecord& sample, ControlLoop& loop, TrialSink& sink,
              const Command& command, double t_before_s) override {
    const TaskStatus task = stages_[stage_]->status();
    const bool on = task.autonomy_on;
    if (on != last_autonomy_) {
      sink.event(sample.t_s, on ? "autonomy_on" : "autonomy_off", task.template_name);
      last_autonomy_ = on;
    }
    TemplateTickView view{state_, false, task.goal_reached, on, task.error};
    if (task.current >= 0 && task.current < static_cast<int>(task.states.size())) {
      view.state = task.template_name + "/" + task.states[static_cast<std::size_t>(task.current)];
      view.entered = task.current != last_state_ && last_state_ >= 0;
      if (view.entered) sink.event(sample.t_s, "state_transition", view.state);
      last_state_ = task.current;
    }
    state_ = view.state;
    log_sim_events(sample, sink);
    const AutomatonStatus& a = task.automaton;
    sink.tick(sample, loop,
              {static_cast<double>(task.current), on ? 1.0 : 0.0, a.kappa, a.best_loss,
               a.engine_x.x(), a.engine_x.y(), a.engine_x.z()});
    judge_->observe({sample, loop, command, t_before_s, sink.stop_requested()}, view);
    if (!judge_->verdict() && static_cast<std::size_t>(judge_->stage()) != stage_) {
      stage_ = static_cast<std::size_t>(judge_->stage());  // the next template takes over
      recorder_.template_start();
      applier_.reset();
      last_state_ = -1;
    }
  }

  void idle(double t_s) override { input_.idle(t_s); }
  [[nodiscard]] const TaskJudge* judge() const override { return judge_ ? &*judge_ : nullptr; }
  [[nodiscard]] std::string state() const override { return state_; }
  [[nodiscard]] double duration_s(const ControlLoop& loop) const override {
    return loop.sim().time_s();
  }
  [[nodiscard]] std::string recording() override { return recorder_.finish(); }
  [[nodiscard]] std::shared_ptr<TemplateCommandSource> template_stage() const override {
    return stages_[stage_];
  }

 private:
  // On the sim thread, before the controller's step: the tick's input recorded, then
  // applied as its replay applies it.
  void apply_input(SctController& sct) {
    if (condition_.control.automaton && input_now_.is_pressed(Action::kAutonomyToggle)) {
      const char* event = sct.autonomy_on() ? "autonomy_off" : "autonomy_on";
      if (sct.autonomy_on()) {
        recorder_.autonomy_release();
      } else {
        recorder_.autonomy_press();
      }
      (void)applier_.apply_event(sct, event);
    }
    const Eigen::Vector3d& x = input_now_.x;
    const bool close = input_now_.is_held(Action::kGripperClose);
    const bool open = input_now_.is_held(Action::kGripperOpen);
    const CommandSample sample{{x.x(), x.y(), x.z()}, {close, open}};
    recorder_.template_x(x, close, open);
    recorded_ = true;
    applier_.apply(sct, &sample);
  }

  const Condition condition_;
  LiveInput input_;
  std::vector<std::shared_ptr<TemplateCommandSource>> stages_;
  TrialRecorder recorder_;
  TemplateInputApplier applier_;
  InputCommand input_now_;  // of the tick under way
  bool recorded_ = false;   // the tick under way is in the recording
  std::optional<TemplateJudge> judge_;
  std::size_t stage_ = 0;
  int last_state_ = -1;
  bool last_autonomy_ = false;
  std::string state_;
};

// --- shelf -----------------------------------------------------------------------------

// The person is done with an object once they have let go of it for this long after
// holding it (the scripted user's release, core/study/dof_study.cpp).
constexpr double kLetGo_s = 0.5;

class LiveShelfTask final : public LiveTask {
 public:
  LiveShelfTask(const Condition& c, std::uint64_t seed, LiveInput input)
      : condition_(c), input_(std::move(input)), recorder_(c, seed) {}

  Expected<void> start(const ControlLoop& loop) override {
    AdaptiveDofControllerOptions options;  // as Session::start_trial builds it
    options.scheme = condition_.control.scheme == ControlScheme::kAdaptiveDof
                         ? adof::DofScheme::kAdaptive
                         : adof::DofScheme::kClassic;
    Expected<std::unique_ptr<AdaptiveDofController>> made =
        AdaptiveDofController::create(loop, nullptr, options);
    if (!made) return made.error();
    controller_ = std::move(made.value());
    const DofStudyOptions defaults;
    std::vector<std::string> objects =
        condition_.task.objects.empty() ? defaults.objects : condition_.task.objects;
    for (const std::string& name : objects) {
      if (loop.sim().object_index(name) < 0) {
        return Diagnostic{"", condition_.line, 0,
                          "condition '" + condition_.id + "': scene '" + condition_.scene +
                              "' has no object '" + name + "'",
                          "conditions"};
      }
    }
    if (loop.sim().object_index(defaults.basket) < 0) {
      return Diagnostic{"", condition_.line, 0,
                        "condition '" + condition_.id + "': scene '" + condition_.scene +
                            "' has no '" + defaults.basket + "'",
                        "conditions"};
    }
    judge_.emplace(loop.sim(), std::move(objects), defaults.basket, condition_.task.time_limit_s);
    return {};
  }

  Command command(std::int64_t tick, double t_s, const ControlLoop& loop) override {
    const InputCommand input = input_.step(tick, t_s);  // devices stay live while settling
    if (judge_->settling()) {
      recorder_.dof(nullptr);  // nobody commands from here on
      return Command{};
    }
    // The buttons and axes as the controller reads them from the bindings.
    adof::DofCommand dof;
    for (int j = 0; j < std::min<int>(adof::kInputAxes, static_cast<int>(input.c.size())); ++j) {
      dof.c[j] = input.c[j];
    }
    dof.next_mode = input.is_pressed(Action::kNextMode);
    dof.previous_mode = input.is_pressed(Action::kPreviousMode);
    dof.fallback = input.is_pressed(Action::kCardinalFallback);
    dof.accept = input.is_pressed(Action::kAcceptDof);
    recorder_.dof(&dof);
    controller_->set_command_override(dof);
    return controller_->next_command(user_ticks_++, t_s, loop);
  }

  void ticked(const SampleRecord& sample, ControlLoop& loop, TrialSink& sink,
              const Command& command, double t_before_s) override {
    const adof::DofModeController& modes = controller_->modes();
    if (modes.counters().mode_switches != switches_) {
      switches_ = modes.counters().mode_switches;
      sink.event(sample.t_s, "mode_switch", std::to_string(modes.cardinal_index()));
    }
    log_sim_events(sample, sink);
    sink.tick(sample, loop,
              {static_cast<double>(modes.cardinal_index()), modes.adaptive_active() ? 1.0 : 0.0,
               static_cast<double>(modes.counters().selection_gestures)});
    const bool settling = judge_->settling();
    judge_->observe({sample, loop, command, t_before_s, sink.stop_requested()},
                    {controller_->counters(), state()});
    if (judge_->verdict() || settling) return;
    // Done with the object: held, then let go of for kLetGo_s.
    const Simulation& sim = loop.sim();
    const int object = sim.object_index(judge_->object());
    if (sim.grasped_object() == object) {
      held_ = true;
      let_go_s_ = -1.0;
    } else if (held_ && let_go_s_ < 0.0) {
      let_go_s_ = sim.time_s();
    }
    if (!held_ || let_go_s_ < 0.0 || sim.time_s() - let_go_s_ <= kLetGo_s) return;
    held_ = false;
    let_go_s_ = -1.0;
    judge_->retrieved();
    if (judge_->settling()) return;
    // The experimenter puts the robot back at its start pose (the hand is open).
    loop.sim().set_joint_positions(loop.home());
    loop.reset_target_to_actual();
    controller_->start_new_trial();
    recorder_.arm_reset();
  }

  void idle(double t_s) override { input_.idle(t_s); }
  [[nodiscard]] const TaskJudge* judge() const override { return judge_ ? &*judge_ : nullptr; }
  [[nodiscard]] std::string state() const override {
    if (!judge_) return "";
    return judge_->settling() ? std::string("settling") : "retrieving " + judge_->object();
  }
  [[nodiscard]] double duration_s(const ControlLoop& loop) const override {
    return judge_ && judge_->verdict() ? judge_->result().time_s : loop.sim().time_s();
  }
  [[nodiscard]] std::string recording() override { return recorder_.finish(); }
  [[nodiscard]] LiveTrialHud hud(const ControlLoop& loop, std::int64_t ticks) const override {
    LiveTrialHud hud;
    hud.dof = dof_control_status(*controller_, loop, ticks);
    hud.gripper_opening = hud.dof->gripper_opening;
    hud.holding = hud.dof->holding;
    return hud;
  }

 private:
  const Condition condition_;
  LiveInput input_;
  TrialRecorder recorder_;
  std::unique_ptr<AdaptiveDofController> controller_;
  std::optional<ShelfJudge> judge_;
  std::int64_t user_ticks_ = 0;
  int switches_ = 0;
  bool held_ = false;
  double let_go_s_ = -1.0;
};

// --- reach_grasp -----------------------------------------------------------------------

class LiveReachTask final : public LiveTask {
 public:
  LiveReachTask(const Condition& c, std::uint64_t seed, LiveInput input,
                arb::ArbitrationSettings settings, std::shared_ptr<const arb::ReachAgent> agent)
      : condition_(c),
        input_(std::move(input)),
        settings_(std::move(settings)),
        agent_(std::move(agent)),
        recorder_(c, seed),
        // As run_arbitration's options: every goal within the trial's time limit.
        judge_(c.task.time_limit_s, c.task.time_limit_s,
               ArbitrationStudyOptions{}.max_steps_per_trial) {
    settings_.seed = seed;  // the goal order of this trial (TrialResources::trial_session)
  }

  Expected<void> start(const ControlLoop& loop) override {
    if (controller_) {
      sink_offset_s_ = judge_.t_offset_s();
      ++goal_;
    }
    ArbitrationControllerOptions options;
    options.method = arb::arbitration_method_from_name(condition_.control.arbitration_method)
                         .value_or(arb::ArbitrationMethod::kAdaptive);
    options.first_trial = goal_;
    Expected<std::unique_ptr<ArbitrationController>> made =
        ArbitrationController::create(loop, settings_, options, agent_);
    if (!made) return made.error();
    controller_ = std::move(made.value());
    goal_ticks_ = 0;
    judge_.start_goal(*controller_, loop);
    return {};
  }

  Command command(std::int64_t tick, double t_s, const ControlLoop& loop) override {
    InputCommand input = input_.step(tick, t_s);
    input.tick = goal_ticks_++;  // each goal's loop counts from 0, as the recording does
    recorder_.arbitration(input);
    return controller_->next_command(input, loop);
  }

  void ticked(const SampleRecord& sample, ControlLoop& loop, TrialSink& sink,
              const Command& command, double t_before_s) override {
    sink.t_offset_s = sink_offset_s_;  // each goal's loop starts at 0; the trial's clock goes on
    double beta = 1.0, alpha = 1.0, e_x = 1.0;
    if (!controller_->steps().empty()) {
      const arb::ArbitrationStep& st = controller_->steps().back().result;
      beta = st.beta;
      alpha = st.alpha;
      e_x = st.e_x;
    }
    log_sim_events(sample, sink);
    sink.tick(sample, loop, {beta, alpha, e_x});
    judge_.observe({sample, loop, command, t_before_s, sink.stop_requested()}, *controller_);
  }

  void idle(double t_s) override { input_.idle(t_s); }
  [[nodiscard]] const TaskJudge* judge() const override { return &judge_; }
  [[nodiscard]] bool wants_fresh_scene() const override {
    return judge_.goal_done() && !judge_.verdict();
  }
  [[nodiscard]] std::string state() const override {
    return controller_ ? "goal " + controller_->current_goal() : std::string();
  }
  [[nodiscard]] double duration_s(const ControlLoop& loop) const override {
    return judge_.verdict() ? judge_.result().time_s : judge_.t_offset_s() + loop.sim().time_s();
  }
  [[nodiscard]] std::string recording() override { return recorder_.finish(); }
  [[nodiscard]] LiveTrialHud hud(const ControlLoop& loop, std::int64_t /*ticks*/) const override {
    LiveTrialHud hud;
    hud.reach_goal = reach_goal_view(*controller_, loop);
    const GripperState gripper = loop.sim().gripper_state();
    hud.gripper_opening = gripper.opening;
    hud.holding = gripper.grasped_object >= 0;
    return hud;
  }

 private:
  const Condition condition_;
  LiveInput input_;
  arb::ArbitrationSettings settings_;
  std::shared_ptr<const arb::ReachAgent> agent_;
  TrialRecorder recorder_;
  ReachJudge judge_;
  std::unique_ptr<ArbitrationController> controller_;
  int goal_ = 0;
  std::int64_t goal_ticks_ = 0;
  double sink_offset_s_ = 0.0;
};

Diagnostic not_live(const Condition& c, const std::string& protocol_source) {
  return Diagnostic{protocol_source, c.line, 0,
                    "condition '" + c.id + "': the " + scheme_name(c.control.scheme) +
                        " scheme on the " + task_name(c.task.kind) +
                        " task is run by the scripted user's runner only; a live trial runs "
                        "template, shelf and reach-and-grasp tasks with their own schemes",
                    "conditions"};
}

}  // namespace

Expected<std::unique_ptr<LiveTask>> make_live_task(const Condition& c, std::uint64_t seed,
                                                   LiveInput input,
                                                   std::shared_ptr<const arb::ReachAgent> agent,
                                                   const std::string& protocol_source) {
  const ControlScheme scheme = c.control.scheme;
  if (c.task.kind == TaskKind::kTemplateGoal && scheme == ControlScheme::kTemplate) {
    std::vector<std::shared_ptr<TemplateCommandSource>> stages;
    for (const std::string& name : template_sequence(c.control.template_name)) {
      Expected<sct::Template> t = sct::resolve_template(name);
      if (!t) return t.error();
      // No pipeline of its own: the task reads the person's input and records it.
      stages.push_back(std::make_shared<TemplateCommandSource>(std::move(t.value()), nullptr));
    }
    return std::unique_ptr<LiveTask>(
        std::make_unique<LiveTemplateTask>(c, seed, std::move(input), std::move(stages)));
  }
  if (c.task.kind == TaskKind::kShelf &&
      (scheme == ControlScheme::kClassicModes || scheme == ControlScheme::kAdaptiveDof)) {
    return std::unique_ptr<LiveTask>(std::make_unique<LiveShelfTask>(c, seed, std::move(input)));
  }
  if (c.task.kind == TaskKind::kReachGrasp && scheme == ControlScheme::kArbitration) {
    Expected<arb::ArbitrationSettings> settings = arb::load_shipped_arbitration_settings();
    if (!settings) return settings.error();
    return std::unique_ptr<LiveTask>(std::make_unique<LiveReachTask>(
        c, seed, std::move(input), std::move(settings.value()), std::move(agent)));
  }
  return not_live(c, protocol_source);
}

}  // namespace scs::study
