#include "core/sct/sct_controller.h"

namespace scs {

sct::WorldState world_state(const ControlLoop& loop) {
  const Simulation& sim = loop.sim();
  sct::WorldState w;
  w.t_s = sim.time_s();
  w.X_WB = sim.link_pose(0);  // the root link is the base
  // The template's hand frame ("tcp") is the grasp point: a grasp is aimed between the
  // finger pads, wherever the robot's tool frame lies (the Jaco's is 2-3 cm past them).
  w.X_WT = loop.grasp_pose();
  w.X_WO.reserve(static_cast<std::size_t>(sim.object_count()));
  for (int i = 0; i < sim.object_count(); ++i) w.X_WO.push_back(sim.object_pose(i));
  // The flange wrench is in the flange frame; the SCT reads forces in W.
  const int flange = std::max(0, loop.model().link_index(loop.spec().flange_link));
  const Eigen::Matrix3d R_WF = sim.link_pose(flange).linear();
  w.wrench_W.head<3>() = R_WF * sim.flange_wrench().head<3>();
  w.wrench_W.tail<3>() = R_WF * sim.flange_wrench().tail<3>();
  w.contact_force_W = sim.contact_force_W();
  w.grasped_object = sim.grasped_object_name();
  return w;
}

namespace {

Expected<std::unique_ptr<sct::SctEngine>> make_engine(sct::Template t, const ControlLoop& loop) {
  std::vector<std::string> objects;
  for (const SceneObject& o : loop.sim().scene().objects) objects.push_back(o.name);
  sct::EngineOptions options;
  options.dt_s = loop.sim().dt_s();
  options.robot_id = loop.spec().id;
  return sct::SctEngine::create(std::move(t), objects, options);
}

}  // namespace

sct::SciaOptions SctController::automaton_options(const sct::Template& t) const {
  sct::SciaOptions scia = options_.automaton;
  // The template's own automaton parameters (its `automaton:` block) win over the defaults.
  if (t.automaton.n_samples) scia.n_samples = *t.automaton.n_samples;
  if (t.automaton.gamma) scia.gamma = *t.automaton.gamma;
  if (t.automaton.p_elite) scia.p_elite = *t.automaton.p_elite;
  if (robot_loss_) {
    scia.extra_loss = make_extra_loss(robot_loss_);
    scia.extra_loss_weight = 1.0;  // the weights are the loss's own
  }
  if (options_.escape_blocked && !(scia.blocked_penalty > 0.0)) scia.blocked_penalty = 1.0;
  return scia;
}

Expected<std::unique_ptr<SctController>> SctController::create(
    sct::Template t, const ControlLoop& loop, std::shared_ptr<InputPipeline> pipeline,
    SctControllerOptions controller_options) {
  const sct::Template& def = t;
  std::unique_ptr<SctController> c(new SctController(controller_options));
  if (controller_options.robot_aware_loss) {
    c->robot_loss_ = std::make_shared<RobotAwareLoss>(loop, controller_options.robot_aware);
  }
  c->automaton_ = sct::SciaAutomaton(c->automaton_options(def));
  Expected<std::unique_ptr<sct::SctEngine>> engine = make_engine(std::move(t), loop);
  if (!engine) return engine.error();
  c->engine_ = std::move(engine.value());
  c->pipeline_ = std::move(pipeline);
  c->engine_->reset(world_state(loop));
  c->automaton_.start(*c->engine_);  // the ghost plans from the initial state
  return c;
}

Expected<void> SctController::reload(sct::Template t, const ControlLoop& loop) {
  sct::SciaOptions scia = automaton_options(t);
  Expected<std::unique_ptr<sct::SctEngine>> made = make_engine(std::move(t), loop);
  if (!made) return made.error();
  std::unique_ptr<sct::SctEngine> engine = std::move(made.value());
  const std::string& current =
      engine_->templ().states[static_cast<std::size_t>(engine_->state())].name;
  const int s = engine->templ().state_index(current);
  if (s >= 0) {
    engine->resume(world_state(loop), s, engine_->pose());
  } else {
    engine->reset(world_state(loop));
  }
  engine_ = std::move(engine);
  restart_automaton(std::move(scia));
  return {};
}

void SctController::jump(int s, const ControlLoop& loop, bool run_automaton) {
  engine_->jump(world_state(loop), s);
  restart_automaton(automaton_options(engine_->templ()));
  if (run_automaton) autonomy_on_ = true;  // the plan was just made from s
}

void SctController::restart_automaton(sct::SciaOptions scia) {
  automaton_ = sct::SciaAutomaton(std::move(scia));
  automaton_.start(*engine_);
  held_back_ticks_ = 0;
  ghost_x_.setZero();
}

Command SctController::next_command(std::int64_t tick, double t_s, const ControlLoop& loop) {
  last_input_ = pipeline_ ? pipeline_->step(tick, t_s) : InputCommand{};
  // The autonomy button counts on the tick it goes down: switched on, the automaton's
  // command drives this very tick; switched off, the user's does.
  if (last_input_.is_pressed(Action::kAutonomyToggle)) set_autonomy(!autonomy_on_);
  Eigen::Vector3d x = last_input_.x;
  if (autonomy_on_) {
    // Alg. 1 on the engine's H_{t-1}; the user's x is silenced (sct §IV).
    ghost_x_ = step_automaton(loop).x;
    x = ghost_x_;
  } else if (ghost_every_ticks_ > 0 && tick % ghost_every_ticks_ == 0) {
    // The ghost (Fig. 5, grey): what the automaton would issue. Never fed to the engine.
    ghost_x_ = step_automaton(loop).x;
  }
  if (x_override_) x = *x_override_;
  last_x_ = x;
  last_ = engine_->step(x, world_state(loop));
  // Beyond the paper: a direction refused for long enough is remembered as blocked.
  held_back_ticks_ = (autonomy_on_ && last_.held_back) ? held_back_ticks_ + 1 : 0;
  if (held_back_ticks_ >= blocked_after_ticks_) {
    automaton_.block_direction(x);
    held_back_ticks_ = 0;
  }
  // Task complete: control goes back to the user (§IV-B).
  if (autonomy_on_ && last_.goal_reached) autonomy_on_ = false;
  Command cmd;
  cmd.X_WT = last_.X_WT_target * loop.X_TG().inverse();  // the engine's H is the grasp point's
  if (last_.gripper == sct::GripperAction::kClose) cmd.gripper = GripperCommand::kClose;
  if (last_.gripper == sct::GripperAction::kOpen) cmd.gripper = GripperCommand::kOpen;
  // The user's buttons win over the template's on-enter action.
  if (last_input_.is_held(Action::kGripperClose) || close_held_) {
    cmd.gripper = GripperCommand::kClose;
  }
  if (last_input_.is_held(Action::kGripperOpen) || open_held_) cmd.gripper = GripperCommand::kOpen;
  return cmd;
}

sct::SciaStep SctController::step_automaton(const ControlLoop& loop) {
  // The n candidates of this step share the robot state: J, J^+, grad M once, here.
  if (robot_loss_) robot_loss_->prepare(loop.joint_command());
  return automaton_.step(*engine_);
}

void SctController::set_autonomy(bool on) {
  // Switched on: the plan is queried now and followed without replanning (§IV-B), (mu,
  // kappa) start afresh (Alg. 1 line 1).
  if (on && !autonomy_on_) automaton_.start(*engine_);
  autonomy_on_ = on;
}

void SctController::idle(double t_s) {
  if (pipeline_) pipeline_->poll_idle(t_s);
}

}  // namespace scs
