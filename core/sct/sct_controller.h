#pragma once
// Shared control through a template (sct-integrated-autonomy §III, the control
// loop): the input command x drives the SCT engine, whose H_t is the TCP target of the
// tick; the IK and the simulation follow. The gripper obeys the user's buttons and the
// states' on-enter actions. With no command the target stays put: the robot holds still.
//
// Integrated autonomy (sct-integrated-autonomy §IV, Algorithm 1): the autonomy button
// (Action::kAutonomyToggle) switches the SCIA automaton on and off at any time. When on,
// the user's x is silenced and the automaton's gamma x* goes through the same engine step
// (same IMs, ACs, transitions), from the very tick of the press; the press that switches
// it off gives the user's x back on its own tick; reaching the goal state hands control
// back. While the user drives, the automaton runs in the background and its would-be
// command is ghost_x() (Fig. 5's grey arrow); it never feeds the engine then.
#include <algorithm>
#include <memory>
#include <optional>
#include <string>

#include "core/common/diagnostic.h"
#include "core/control/command_source.h"
#include "core/input/input_pipeline.h"
#include "core/sct/robot_aware_loss.h"
#include "core/sct/scia_automaton.h"
#include "core/sct/sct_engine.h"
#include "core/sct/sct_template.h"

namespace scs {

// What the SCT sees of the simulation: base, the hand (its grasp point: a template's "tcp"
// frame is where the finger pads meet), objects, the wrench on the hand (in W), the
// grasped object.
[[nodiscard]] sct::WorldState world_state(const ControlLoop& loop);

struct SctControllerOptions {
  sct::SciaOptions automaton;
  // The background (ghost) automaton runs on every this many ticks while the user drives
  // (0: never; ghost_x() stays zero). One run costs n phi_s + loss evaluations (median
  // ~80 us at n = 100 on a pour-like state, tests/bench/bench_scia.cpp): 8 % of a 1 kHz
  // tick, so every tick by default.
  int ghost_every_ticks = 1;
  // Beyond the paper (issue 6): the automaton's loss gets the robot's manipulability and
  // joint-limit terms (core/sct/robot_aware_loss.h), refreshed from the loop's joint
  // command before every automaton step (the ghost's too). Off: the paper's loss exactly
  // (automaton.extra_loss is left as given).
  bool robot_aware_loss = false;
  RobotAwareLossOptions robot_aware;
  // Beyond the paper (issue 6): while the automaton drives, a direction the engine keeps
  // refusing for this many ticks (held back: a contact pushing back, or a hand that cannot
  // follow its target) is remembered as blocked (SciaOptions::blocked_penalty must be > 0
  // for it to matter; SctController::create sets it from `escape_blocked`).
  bool escape_blocked = false;
  int blocked_after_ticks = 300;  // 0.3 s at 1 kHz: a brief touch is not a wall
};

class SctController final : public CommandSource {
 public:
  // The engine is built for the loop's scene objects and robot id.
  [[nodiscard]] static Expected<std::unique_ptr<SctController>> create(
      sct::Template t, const ControlLoop& loop, std::shared_ptr<InputPipeline> pipeline,
      SctControllerOptions options = {});

  // Hot reload (template authoring): a new engine for `t` that goes on from where this one
  // is, without touching the simulation. The current state, if `t` still has one of that
  // name, continues from the engine's H_t (aligning onto the new manifold if it moved);
  // else the initial state is entered from the actual TCP, with its alignment. The
  // automaton starts afresh (Alg. 1 step zero: a new plan, (mu, kappa) reset, the blocked
  // directions forgotten), with the new template's parameters; whether it drives is
  // unchanged. On failure (an object the scene lacks) nothing changes.
  [[nodiscard]] Expected<void> reload(sct::Template t, const ControlLoop& loop);
  // A template author's jump: the engine enters state `s` from the actual TCP pose, with
  // its alignment (only while a command is given) and its on_enter action pending (SctEngine::
  // jump); the automaton starts afresh as on a reload; whether it drives is unchanged,
  // unless `run_automaton` switches it on ("run the automaton from here").
  void jump(int s, const ControlLoop& loop, bool run_automaton);

  [[nodiscard]] Command next_command(std::int64_t tick, double t_s,
                                     const ControlLoop& loop) override;
  void idle(double t_s) override;

  // A command that replaces the user's x for the next tick (the automaton, a test); the
  // user's buttons still count.
  void set_x_override(std::optional<Eigen::Vector3d> x) { x_override_ = x; }
  // The user's gripper buttons held (close, open) when no device gives them: a study
  // trial's recorded input, and its replay. Held until changed; they win over the
  // template's on-enter action, as a device's buttons do.
  void set_gripper_buttons(bool close, bool open) {
    close_held_ = close;
    open_held_ = open;
  }

  // Integrated autonomy. Switching on stores the plan from the current state to the goal
  // and resets (mu, kappa) (Alg. 1 step zero); the automaton's command drives from the
  // next next_command() on. Off: the user's x drives again.
  void set_autonomy(bool on);
  [[nodiscard]] bool autonomy_on() const { return autonomy_on_; }
  // The participant's press of the autonomy button: the stick's override is let go and the
  // automaton drives. A trial and its replay both press through here, so they cannot differ.
  void hand_over() {
    set_x_override(std::nullopt);
    set_autonomy(true);
  }
  // The automaton's command of the last tick it ran: the would-be command while the user
  // drives (the ghost), the issued one while it is on. Zero before it first runs.
  [[nodiscard]] const Eigen::Vector3d& ghost_x() const { return ghost_x_; }
  // The command that went into the engine on the last tick (user's, automaton's, override).
  [[nodiscard]] const Eigen::Vector3d& last_x() const { return last_x_; }
  // kappa, mu, best loss, targeted transition, status of the automaton's last tick.
  [[nodiscard]] const sct::SciaStep& automaton_step() const { return automaton_.last(); }
  [[nodiscard]] const sct::SciaAutomaton& automaton() const { return automaton_; }
  // The robot-aware loss terms (null when SctControllerOptions::robot_aware_loss is off).
  [[nodiscard]] const RobotAwareLoss* robot_aware_loss() const { return robot_loss_.get(); }

  [[nodiscard]] const sct::SctEngine& engine() const { return *engine_; }
  [[nodiscard]] sct::SctEngine& engine() { return *engine_; }
  [[nodiscard]] const sct::StepResult& last() const { return last_; }
  [[nodiscard]] const InputCommand& last_input() const { return last_input_; }
  [[nodiscard]] const SctControllerOptions& options() const { return options_; }

 private:
  explicit SctController(const SctControllerOptions& options)
      : options_(options),
        automaton_(options.automaton),
        ghost_every_ticks_(options.ghost_every_ticks),
        blocked_after_ticks_(std::max(1, options.blocked_after_ticks)) {}
  // One automaton tick on the engine's H_{t-1}, the robot-aware loss refreshed first.
  sct::SciaStep step_automaton(const ControlLoop& loop);
  // The automaton's options for `t`: options_ with the template's `automaton:` block and
  // the robot-aware loss.
  [[nodiscard]] sct::SciaOptions automaton_options(const sct::Template& t) const;
  // Alg. 1 from step zero on the current engine (a reload, a jump).
  void restart_automaton(sct::SciaOptions scia);
  SctControllerOptions options_;  // as given to create()
  std::unique_ptr<sct::SctEngine> engine_;
  std::shared_ptr<InputPipeline> pipeline_;
  std::optional<Eigen::Vector3d> x_override_;
  bool close_held_ = false, open_held_ = false;  // set_gripper_buttons()
  sct::StepResult last_;
  InputCommand last_input_;
  sct::SciaAutomaton automaton_;
  std::shared_ptr<RobotAwareLoss> robot_loss_;  // shared with automaton_'s extra_loss
  int ghost_every_ticks_ = 1;
  bool autonomy_on_ = false;
  int blocked_after_ticks_ = 300;
  int held_back_ticks_ = 0;
  Eigen::Vector3d ghost_x_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_x_ = Eigen::Vector3d::Zero();
};

}  // namespace scs
