#pragma once
// The control loop on its own thread, paced to real time (MuJoCo `simulate` style):
// the sim thread wakes every few milliseconds, applies the queued UI actions at one
// sync point, runs as many fixed 1 ms ticks as the elapsed wall time (times the speed)
// asks for, and publishes a snapshot. The UI only queues actions and reads snapshots:
// it never blocks the sim, and the sim never waits for a frame.
//
// Pacing decides only *when* a tick runs, never what it computes: ticks see the same
// commands in the same order at any speed, so a run is reproducible (docs/architecture.md).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/control/command_source.h"
#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"

namespace scs {

// Wall time for the pacing, behind an interface so tests drive it by hand.
class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual std::int64_t now_ns() = 0;  // monotonic
  // Returns when now_ns() >= t_ns, or early after interrupt() (also one that came
  // while nobody was sleeping: the next sleep returns at once).
  virtual void sleep_until(std::int64_t t_ns) = 0;
  virtual void interrupt() = 0;
};

// std::chrono::steady_clock.
class SteadyClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() override;
  void sleep_until(std::int64_t t_ns) override;
  void interrupt() override;

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool interrupted_ = false;
};

// A clock that only moves when told to, for tests: the runner's thread sleeps until the
// test advances time, and wait_idle() tells the test when the thread has caught up.
class ManualClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() override;
  void sleep_until(std::int64_t t_ns) override;
  void interrupt() override;

  void advance_ns(std::int64_t dt_ns);
  void advance_s(double dt_s);
  // Blocks until a thread sleeps on this clock with nothing left to do at the current
  // time (its wake-up lies in the future and no interrupt is pending). False after
  // `timeout_s` of real time (a runner that is not running never gets idle).
  bool wait_idle(double timeout_s = 10.0);
  // advance_ns() then wait_idle(), in `steps` equal increments.
  bool advance_and_wait(std::int64_t dt_ns, int steps = 1);

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::int64_t now_ns_ = 0;
  bool sleeping_ = false;
  std::int64_t sleep_until_ns_ = 0;
  bool interrupted_ = false;
};

struct RealtimeRunnerOptions {
  ControlLoopOptions loop;
  // How often the sim thread wakes up. Each wake runs the ticks that became due.
  double wake_period_s = 0.002;
  // Catch-up limit: at most this many ticks per wake. When the machine cannot keep up,
  // the rest of the due time is dropped (the sim runs slower than real time) instead of
  // piling up ticks that take ever longer to run (the spiral of death). 0.1 s at 1 kHz,
  // MuJoCo simulate's resync threshold: a wake that runs long (a wrist-camera frame of
  // adaptive DoF control, ~10-20 ms) or a thread preempted by the renderer on a 2-core
  // machine is caught up, not dropped; only a sim that stays behind drops time.
  int max_ticks_per_wake = 100;
  // Real-time factor = simulated / wall time over this sliding window.
  double rtf_window_s = 1.0;
  // Sim events (grasp, restored state, ...) kept for take_events(); older ones are dropped.
  std::size_t max_pending_events = 1000;
};

// Everything one tick produced, all from that same tick.
struct SimSnapshot {
  std::uint64_t loop_generation = 0;    // +1 on every reset (a new ControlLoop)
  SampleRecord sample;                  // step, t_s, q, X_WT, X_WT_target, ...
  std::vector<Eigen::Isometry3d> X_WL;  // per model link (RobotModel::links order)
  std::vector<Eigen::Isometry3d> X_WO;  // per scene object (Scene::objects order)
  std::vector<ContactPoint> contacts;
};

// The pacing side of the runner, updated every wake (also while paused).
struct RunnerStatus {
  bool running = false;  // the thread is running
  bool paused = false;
  double speed = 1.0;
  std::int64_t step = 0;
  double sim_time_s = 0.0;
  double real_time_factor = 0.0;  // over the window; 0 while paused
  bool behind = false;            // time was dropped within the window
  double dropped_s = 0.0;         // wall time (x speed) dropped since the start
  std::uint64_t ticks = 0;        // ticks run since the start (all loops)
  // CPU time of the sim thread since it started (ticking, publishing; not its sleeps),
  // whatever the pacing clock: cpu_s / wall time is the share of a core it needs.
  double cpu_s = 0.0;
  std::uint64_t loop_generation = 0;
  bool whole_body = true;  // the running loop resolves over base and torso (false: arm only)
  std::string last_error;  // a reset that failed (the old loop kept running)
};

class RealtimeRunner {
 public:
  // Builds the ControlLoop now (so a bad robot/scene fails here, on the caller's
  // thread) and publishes the initial snapshot (t = 0). The thread starts in start().
  // `clock` may be shared (tests keep a ManualClock to advance it).
  [[nodiscard]] static Expected<std::unique_ptr<RealtimeRunner>> create(
      const Robot& robot, const Scene& scene, const RealtimeRunnerOptions& options = {},
      std::shared_ptr<Clock> clock = nullptr);
  ~RealtimeRunner();  // stops and joins the thread
  RealtimeRunner(const RealtimeRunner&) = delete;
  RealtimeRunner& operator=(const RealtimeRunner&) = delete;

  void start();
  void stop();

  // --- actions: queued, applied by the sim thread at its next sync point -------------
  void set_paused(bool paused);
  // While paused: exactly one more tick per call. Ignored while running.
  void step();
  // Sim seconds per wall second, in (0, 16]; others are ignored.
  void set_speed(double speed);
  // Rebuilds the ControlLoop from the robot and scene: back to t = 0, home posture.
  void reset();
  // The same, with `loop` as the options of this loop and of every later reset's (a study
  // trial's seeded IK).
  void reset(const ControlLoopOptions& loop);
  // Whole-body control on or off in the running loop and in every later reset's.
  void set_whole_body(bool on);

  // The latest command from the UI/input thread. Read once per wake, at the sync point,
  // and used by every tick of that wake and after, until replaced. Without one the
  // command is zero: the robot holds still.
  void set_command(const Command& command);
  void clear_command() { set_command(Command{}); }
  // A source asked for the command of every tick, on the sim thread (input devices, a
  // controller); while set it replaces set_command(). While paused it gets idle() calls
  // instead. Tick numbers count every tick since start, across resets. Null removes it.
  void set_command_source(std::shared_ptr<CommandSource> source);

  // --- reading ------------------------------------------------------------------------
  // Never null. Immutable: hold it as long as you like, the sim publishes a new one.
  [[nodiscard]] std::shared_ptr<const SimSnapshot> snapshot() const;
  [[nodiscard]] RunnerStatus status() const;
  // Sim events since the last call, oldest first.
  [[nodiscard]] std::vector<SimEvent> take_events();

  [[nodiscard]] const Robot& robot() const { return robot_; }
  [[nodiscard]] const Scene& scene() const { return scene_; }
  [[nodiscard]] double dt_s() const { return dt_s_; }
  [[nodiscard]] const RealtimeRunnerOptions& options() const { return options_; }

 private:
  struct Action {
    enum class Kind { kPause, kResume, kStep, kSpeed, kReset, kWholeBody };
    Kind kind;
    double speed = 1.0;
    std::optional<ControlLoopOptions> loop = std::nullopt;  // kReset: new loop options
    bool on = false;                                        // kWholeBody
  };
  struct RtfSample {
    std::int64_t wall_ns;
    std::int64_t sim_steps;  // steps over all loops (monotonic across resets)
    bool dropped;
  };

  RealtimeRunner(const Robot& robot, const Scene& scene, const RealtimeRunnerOptions& options,
                 std::shared_ptr<Clock> clock);
  void enqueue(Action action);
  void thread_main();
  // One wake: sync point, due ticks, publish. Runs on the sim thread only.
  void wake(std::int64_t now_ns);
  void apply_actions(std::int64_t now_ns);
  void run_ticks(int n);
  void publish(const SampleRecord& sample);
  void update_status(std::int64_t now_ns, bool dropped);

  const Robot robot_;
  const Scene scene_;
  const RealtimeRunnerOptions options_;
  const std::shared_ptr<Clock> clock_;
  double dt_s_ = 0.001;

  // --- sim thread only -----------------------------------------------------------------
  std::unique_ptr<ControlLoop> loop_;
  ControlLoopOptions loop_options_;  // of the next reset (options_.loop until told)
  std::uint64_t generation_ = 0;
  bool paused_ = false;
  double speed_ = 1.0;
  int pending_steps_ = 0;
  std::int64_t last_wake_ns_ = 0;
  std::int64_t debt_ns_ = 0;  // due sim time not yet ticked (dt_ns granularity)
  std::int64_t total_steps_ = 0;
  double dropped_s_ = 0.0;
  std::deque<RtfSample> rtf_window_;
  std::string last_error_;

  // --- shared, each behind its own short-held mutex ------------------------------------
  mutable std::mutex actions_mutex_;
  std::vector<Action> actions_;
  mutable std::mutex command_mutex_;
  Command command_;
  std::shared_ptr<CommandSource> command_source_;
  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const SimSnapshot> snapshot_;
  mutable std::mutex status_mutex_;
  RunnerStatus status_;
  std::mutex events_mutex_;
  std::deque<SimEvent> events_;

  std::mutex thread_mutex_;  // start/stop
  std::thread thread_;
  std::atomic<bool> stop_requested_{false};
};

}  // namespace scs
