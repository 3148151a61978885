#pragma once
// A study trial driven by a person in real time (the GUI's participant): a command source
// on the RealtimeRunner's thread that runs the condition's controllers on the trial's loop
// with the person's input (their devices through the bindings), and after every tick
// shows it to the session engine's TrialSink (samples, events, the experimenter's
// requests) and to the task's judge (core/study/task_judge.h) — the same judge that judges
// the task headless, so a live and a headless trial of a task get one verdict and the
// same metrics. When the trial has ended it commands nothing (the robot holds still) and
// wait() hands the outcome to the engine's thread.
//
// Per task kind (LiveTask, live_trial_tasks.cpp):
// - template_goal: the condition's template sources in turn (pour is grasp, then pour).
// - shelf (classic modes, adaptive DoF): the DoF controller built as a headless trial
//   builds it; the stick's two axes and the next-mode / previous-mode / fallback / accept
//   buttons as the bindings map them. The person is done with an object when they have
//   let go of it for half a second after holding it; the arm then goes home (the
//   experimenter's reset) and the next object follows; after the last, a second in which
//   nobody commands, then the judge looks where everything ended.
// - reach_grasp (arbitration): the goal's ArbitrationController, the discrete actions and
//   the gripper buttons as the bindings map them; after each grasped goal the runner is
//   reset (LiveTrialHooks::fresh_scene) and the next goal's controller starts on the
//   fresh scene. The ticks the old loop runs until then command nothing and are not the
//   trial's.
//
// The trial's clock is the loop's: it starts at the first tick of a fresh loop (t = 0, the
// runner reset for the trial, which `ready` tells); ticks of the loop before get a zero
// command.
//
// - template_goal, the input: the person's stick x and gripper buttons and (where the
//   condition has the automaton) the autonomy button, read from the pipeline by the task
//   and applied to the template's controller as its replay applies them
//   (TemplateInputApplier); the controllers' automata seeded as a headless trial's are.
//
// The input recording (TrialOutcome::input_recording): the person's input in the headless
// trials' format (core/study/trial_recording.h), so `scstudio replay` replays every live
// trial bit for bit. The runner's loop for the trial is built with the trial's loop
// options (trial_loop_options(): a template trial's IK seeded from the trial's seed).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/adaptive_dof/dof_command_source.h"
#include "core/arbitration/arbitration_command_source.h"
#include "core/common/diagnostic.h"
#include "core/control/command_source.h"
#include "core/control/tick_observer.h"
#include "core/input/input_pipeline.h"
#include "core/sct/template_command_source.h"
#include "core/study/condition_trial.h"
#include "core/study/protocol.h"
#include "core/study/task_judge.h"

namespace scs::study {

// What the participant's smart glasses show of the running trial, from the sources the
// GUI's own schemes show theirs with: shelf, the DoF controller's status as the Control
// Modes dock reads it (dof_control_status()); reach, the goal the controller pursues
// (reach_goal_view()) and the gripper. Template trials have none.
struct LiveTrialHud {
  std::optional<DofControlStatus> dof;
  std::optional<ReachGoalView> reach_goal;
  double gripper_opening = 1.0;
  bool holding = false;
};

// What the experimenter's console shows of the running trial (any thread).
struct LiveTrialStatus {
  bool started = false;  // the first tick of the trial's loop ran
  bool ended = false;
  double t_s = 0.0;   // trial time
  std::string state;  // "grasp/approach", "shelf_can", "goal red_cube": the task's state
  LiveTrialHud hud;   // refreshed every LiveTrial::kHudEveryTicks ticks
};

// What a live trial asks of whoever runs it.
struct LiveTrialHooks {
  // Runner's thread: the loop it ticks is the trial's (the runner's reset for the trial
  // has been applied). Null: the first loop it sees is.
  std::function<bool()> ready;
  // Runner's thread: reset the runner (queued: a fresh scene at its next wake). The reach
  // task asks for it between goals; null: a reach trial cannot run.
  std::function<void()> fresh_scene;
};

// Where a live task reads the person's input each tick: the pipeline (their devices
// through the bindings), or `read` instead (a test's person, a recording played back).
struct LiveInput {
  std::shared_ptr<InputPipeline> pipeline;
  std::function<InputCommand(std::int64_t tick, double t_s)> read;
  [[nodiscard]] InputCommand step(std::int64_t tick, double t_s) const {
    if (read) return read(tick, t_s);
    return pipeline ? pipeline->step(tick, t_s) : InputCommand{};
  }
  void idle(double t_s) const {
    if (pipeline) pipeline->poll_idle(t_s);
  }
};

// One task kind run live, on the runner's thread (live_trial_tasks.cpp).
class LiveTask {
 public:
  virtual ~LiveTask() = default;
  // The trial's loop (or, reach, a goal's fresh one) before its first tick.
  virtual Expected<void> start(const ControlLoop& loop) = 0;
  // The command of the tick, from the person's input (recorded).
  virtual Command command(std::int64_t tick, double t_s, const ControlLoop& loop) = 0;
  // After the tick: events and samples to `sink`, the judge shown the tick.
  virtual void ticked(const SampleRecord& sample, ControlLoop& loop, TrialSink& sink,
                      const Command& command, double t_before_s) = 0;
  virtual void idle(double t_s) = 0;
  // Null before start().
  [[nodiscard]] virtual const TaskJudge* judge() const = 0;
  // Reach: the goal is grasped, the next one wants a fresh scene.
  [[nodiscard]] virtual bool wants_fresh_scene() const { return false; }
  [[nodiscard]] virtual std::string state() const = 0;
  [[nodiscard]] virtual double duration_s(const ControlLoop& loop) const = 0;
  [[nodiscard]] virtual std::string recording() = 0;
  // After a tick: what the participant's glasses show now (`ticks`: the trial's so far).
  [[nodiscard]] virtual LiveTrialHud hud(const ControlLoop& /*loop*/,
                                         std::int64_t /*ticks*/) const {
    return {};
  }
  // The template source that drives now (null for the other tasks).
  [[nodiscard]] virtual std::shared_ptr<TemplateCommandSource> template_stage() const {
    return nullptr;
  }
};

class LiveTrial final : public CommandSource, public TickObserver {
 public:
  // The HUD's refresh (50 Hz at 1 kHz), as DofCommandSource refreshes the dock's status.
  static constexpr int kHudEveryTicks = DofCommandSource::kRefreshEveryTicks;
  LiveTrial(TrialSink& sink, std::unique_ptr<LiveTask> task, LiveTrialHooks hooks = {});

  // --- the runner's thread -------------------------------------------------------------
  [[nodiscard]] Command next_command(std::int64_t tick, double t_s,
                                     const ControlLoop& loop) override;
  void idle(double t_s) override;
  void ticked(const SampleRecord& sample, ControlLoop& loop) override;  // TickObserver

  // --- the engine's thread -------------------------------------------------------------
  // Blocks until the trial has ended (or cancel()); its outcome, or cancel()'s diagnostic.
  [[nodiscard]] Expected<TrialOutcome> wait();

  // --- any thread ----------------------------------------------------------------------
  // Ends wait() with `why` (the window closed): the trial's outcome is lost.
  void cancel(const std::string& why);
  [[nodiscard]] LiveTrialStatus status() const;
  // The template source that drives now (the GUI's Task dock and overlay show it); null
  // for shelf and reach trials.
  [[nodiscard]] std::shared_ptr<TemplateCommandSource> stage() const;

 private:
  void finish(const ControlLoop& loop, bool success, std::string failure);

  TrialSink& sink_;
  std::unique_ptr<LiveTask> task_;
  LiveTrialHooks hooks_;

  // Runner's thread only.
  const ControlLoop* loop_ = nullptr;  // the one ticking the trial (null until it starts)
  double last_t_s_ = 0.0;              // a clock that goes back: the runner was reset
  bool awaiting_scene_ = false;        // reach: a fresh scene was asked for
  Command command_;                    // of the tick under way
  std::int64_t ticks_ = 0;             // of the trial
  double t_before_s_ = 0.0;

  mutable std::mutex mutex_;
  std::condition_variable ended_cv_;
  LiveTrialStatus status_;                        // guarded by mutex_
  std::optional<TrialOutcome> outcome_;           // guarded by mutex_
  std::string cancelled_;                         // guarded by mutex_
  std::shared_ptr<TemplateCommandSource> stage_;  // guarded by mutex_
  std::atomic<bool> ended_{false};
};

// The live task of condition `c` (its input from `pipeline`: the person's devices and
// bindings; `agent`: a_R of a reach task, null: the greedy policy). A condition whose
// scheme is not run live (direct) is refused, at its line of the protocol
// (`protocol_source` names it): "study.db (its protocol):12: condition 'direct': the
// direct scheme is run by the scripted user's runner only; a live trial runs template,
// shelf and reach-and-grasp tasks with their own schemes (conditions)".
[[nodiscard]] Expected<std::unique_ptr<LiveTask>> make_live_task(
    const Condition& c, std::uint64_t seed, LiveInput input,
    std::shared_ptr<const arb::ReachAgent> agent, const std::string& protocol_source = "");

// A LiveTrial for condition `c` with make_live_task's task.
[[nodiscard]] Expected<std::shared_ptr<LiveTrial>> make_live_trial(
    const Condition& c, std::uint64_t seed, TrialSink& sink,
    const std::shared_ptr<InputPipeline>& pipeline, LiveTrialHooks hooks = {},
    const std::string& protocol_source = "",
    std::shared_ptr<const arb::ReachAgent> agent = nullptr);

}  // namespace scs::study
