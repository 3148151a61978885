#pragma once
// A Shared Control Template as the runner's command source: the SctController is built
// lazily on the sim thread for the loop it ticks (and again after a runner reset, which
// builds a new ControlLoop). If the template cannot run in this scene the robot holds
// still and status() says why. Qt-free; status(), samples_since() and
// request_autonomy_toggle() may be called from any thread.
//
// The SCIA automaton's side for the GUI (sct-integrated-autonomy §IV, Fig. 5 centre): the
// status carries its diagnostics and the arrows of its command (grey: the ghost while the
// user drives; blue: the issued command while it drives); a ring buffer keeps the last
// minute of its plot samples.
#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/common/overlay_shape.h"
#include "core/control/command_source.h"
#include "core/input/input_pipeline.h"
#include "core/sct/sct_controller.h"
#include "core/sct/sct_engine.h"
#include "core/sct/sct_template.h"

namespace scs {

// The automaton's last tick, for the Task dock's status line.
struct AutomatonStatus {
  sct::SciaStatus status = sct::SciaStatus::kNoPlan;
  std::string status_text;  // sct::to_string(status): "active", "no plan", ...
  double kappa = 0.0;       // after the update (the next tick's samples)
  double best_loss = 0.0;
  int transition = -1;  // k of the current state the loss measures (-1: none)
  std::string target;   // the state that transition leads to ("" = none)
  // What went into the engine (the user's x, or the automaton's while it drives) and the
  // automaton's own command (the ghost's would-be x while the user drives).
  Eigen::Vector3d engine_x = Eigen::Vector3d::Zero();
  Eigen::Vector3d user_x = Eigen::Vector3d::Zero();
  Eigen::Vector3d automaton_x = Eigen::Vector3d::Zero();
};

// One point of the live plot (Fig. 5 centre), taken every
// TemplateCommandSource::kSampleEveryTicks ticks.
struct AutomatonSample {
  std::uint64_t seq = 0;  // 1, 2, ... over the source's life (a runner reset does not restart it)
  double t_s = 0.0;       // simulation time
  Eigen::Vector3d user_x = Eigen::Vector3d::Zero();       // the device's command
  Eigen::Vector3d automaton_x = Eigen::Vector3d::Zero();  // issued (on) or ghost (off)
  double kappa = 0.0;
  double loss = 0.0;
  bool autonomy_on = false;
};

struct TaskStatus {
  std::string template_name;
  std::vector<std::string> states;
  int current = -1;  // index into states; -1 = not running (yet)
  int goal = -1;
  bool goal_reached = false;
  bool user_silenced = false;  // an automatic motion runs (alignment): input is ignored
  std::vector<sct::TransitionStatus> transitions;  // of the current state
  // The current state's active constraints at H_t, in W (sct/manifold_cues.h): what the
  // viewport draws as the manifold. Empty while not running.
  std::vector<OverlayShape> cues;
  bool autonomy_on = false;  // the automaton drives (the user's x is silenced)
  AutomatonStatus automaton;
  // The automaton's command as an arrow at the actual TCP along the task-space motion it
  // makes (grey: ghost, blue: issued); empty while it has no direction or a motion runs.
  std::vector<OverlayShape> arrows;
  std::uint64_t last_sample_seq = 0;  // AutomatonSample::seq of the newest sample (0: none)
  std::string error;                  // the controller could not be created
  // Hot reloads (request_reload): how many were applied, and why the last one was not
  // ("" = it was, or none was asked for). The running template is definition().
  int revision = 0;
  int reload_requests_done = 0;  // requests handled, applied or not
  std::string reload_error;
  // State jumps (request_jump): handled so far, and why the last one was not ("" = it was).
  int jump_requests_done = 0;
  std::string jump_error;
  std::int64_t ticks = 0;  // ticks run with this template
};

class TemplateCommandSource final : public CommandSource {
 public:
  // 100 Hz at the 1 kHz control rate: smooth enough for a plot, 1 % of the ticks.
  static constexpr int kSampleEveryTicks = 10;
  static constexpr std::size_t kSampleCapacity = 6000;  // 60 s at 100 Hz
  // Arrow colours (rgba): Fig. 5's grey ghost, and a distinct blue while it drives.
  static constexpr float kGhostRgba[4] = {0.5f, 0.5f, 0.5f, 0.6f};
  static constexpr float kDrivingRgba[4] = {0.15f, 0.45f, 0.95f, 0.8f};
  static constexpr double kArrowLengthM = 0.1;
  static constexpr double kArrowShaftRadiusM = 0.004;

  // sample_capacity: the ring buffer's size (tests make it small; at least 1).
  TemplateCommandSource(sct::Template t, std::shared_ptr<InputPipeline> pipeline,
                        std::size_t sample_capacity = kSampleCapacity);

  [[nodiscard]] Command next_command(std::int64_t tick, double t_s,
                                     const ControlLoop& loop) override;
  void idle(double t_s) override;

  [[nodiscard]] TaskStatus status() const;
  // The buffered samples with seq > after_seq, oldest first (all of them for 0): a reader
  // at 10 Hz copies ~10 new samples, not the minute the buffer holds.
  [[nodiscard]] std::vector<AutomatonSample> samples_since(std::uint64_t after_seq) const;
  // Switches the automaton on or off at the start of the next tick (SctController::
  // set_autonomy on the sim thread), as the autonomy button does: for the GUI, no device
  // needed. Requests before a tick add up (two cancel out).
  void request_autonomy_toggle() { pending_toggles_.fetch_add(1, std::memory_order_relaxed); }
  // A request not yet applied (the sim is paused, say): the GUI keeps its check mark.
  [[nodiscard]] bool autonomy_toggle_pending() const {
    return pending_toggles_.load(std::memory_order_relaxed) != 0;
  }
  // Hot reload (template authoring): `t` replaces the running template at the start of the
  // next tick, without touching the simulation (SctController::reload: the state goes on
  // if `t` still has it, the automaton starts afresh). The caller has validated `t`; if it
  // cannot run in this scene the running template stays and TaskStatus::reload_error says
  // why. Returns the request's number (TaskStatus::reload_requests_done reaches it).
  int request_reload(sct::Template t);
  // Template authoring: the engine jumps to the state named `state` at the start of the
  // next tick (SctController::jump: from the actual TCP pose, with the state's alignment,
  // the automaton reset), and the automaton drives from there if `run_automaton`. A name
  // the running template lacks (replaced meanwhile) is refused: TaskStatus::jump_error.
  // Returns the request's number (TaskStatus::jump_requests_done reaches it).
  int request_jump(std::string state, bool run_automaton = false);
  // The running template (a copy: a reload may replace it on the sim thread).
  [[nodiscard]] sct::Template definition() const;
  // A study trial's set-up, before the first tick: the controller's options (its
  // automaton's seed, as the headless trial seeds it) and a call on the sim thread before
  // every step of the controller (the trial's recorded input goes in there).
  void set_trial_hooks(SctControllerOptions options,
                       std::function<void(SctController&)> before_step) {
    controller_options_ = std::move(options);
    before_step_ = std::move(before_step);
  }

 private:
  // On the sim thread, at the tick's sync point.
  void apply_pending_reload(const ControlLoop& loop);
  void apply_pending_jump(const ControlLoop& loop);

  sct::Template template_def_;  // written on the sim thread under mutex_, read under it
  std::shared_ptr<InputPipeline> pipeline_;
  SctControllerOptions controller_options_;          // set_trial_hooks()
  std::function<void(SctController&)> before_step_;  // set_trial_hooks()
  // Sim thread only.
  std::unique_ptr<SctController> controller_;
  LoopWatch loop_watch_;  // the loop controller_ (or error) was made for, reset-aware
  std::string error_;
  std::int64_t controller_ticks_ = 0;  // since controller_ was made (sampling phase)
  std::atomic<int> pending_toggles_{0};

  mutable std::mutex mutex_;
  TaskStatus status_;                            // guarded by mutex_
  std::optional<sct::Template> pending_reload_;  // guarded by mutex_
  int reload_requests_ = 0;                      // guarded by mutex_
  struct JumpRequest {
    std::string state;
    bool run_automaton = false;
  };
  std::optional<JumpRequest> pending_jump_;  // guarded by mutex_
  int jump_requests_ = 0;                    // guarded by mutex_
  // Ring buffer, guarded by mutex_: allocated once, so the sim thread never allocates for
  // it. The oldest is at (ring_head_ + ring_.size() - ring_size_) % ring_.size().
  std::vector<AutomatonSample> ring_;
  std::size_t ring_head_ = 0;  // where the next sample goes
  std::size_t ring_size_ = 0;
  std::uint64_t next_seq_ = 1;
};

}  // namespace scs
