#include "core/control/realtime_runner.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "core/control/tick_observer.h"

namespace scs {

// --- clocks ------------------------------------------------------------------------------

std::int64_t SteadyClock::now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void SteadyClock::sleep_until(std::int64_t t_ns) {
  const std::chrono::steady_clock::time_point deadline{std::chrono::nanoseconds(t_ns)};
  std::unique_lock lock(mutex_);
  cv_.wait_until(lock, deadline, [this] { return interrupted_; });
  interrupted_ = false;
}

void SteadyClock::interrupt() {
  {
    const std::lock_guard lock(mutex_);
    interrupted_ = true;
  }
  cv_.notify_all();
}

std::int64_t ManualClock::now_ns() {
  const std::lock_guard lock(mutex_);
  return now_ns_;
}

void ManualClock::sleep_until(std::int64_t t_ns) {
  std::unique_lock lock(mutex_);
  sleeping_ = true;
  sleep_until_ns_ = t_ns;
  cv_.notify_all();  // wait_idle() may be waiting for exactly this
  cv_.wait(lock, [&] { return now_ns_ >= t_ns || interrupted_; });
  // Whatever the interrupt announced (a queued action) is handled by the wake that
  // follows, so it is consumed here.
  interrupted_ = false;
  sleeping_ = false;
}

void ManualClock::interrupt() {
  {
    const std::lock_guard lock(mutex_);
    interrupted_ = true;
  }
  cv_.notify_all();
}

void ManualClock::advance_ns(std::int64_t dt_ns) {
  {
    const std::lock_guard lock(mutex_);
    now_ns_ += dt_ns;
  }
  cv_.notify_all();
}

void ManualClock::advance_s(double dt_s) { advance_ns(std::llround(dt_s * 1e9)); }

bool ManualClock::wait_idle(double timeout_s) {
  std::unique_lock lock(mutex_);
  return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                      [this] { return sleeping_ && sleep_until_ns_ > now_ns_ && !interrupted_; });
}

bool ManualClock::advance_and_wait(std::int64_t dt_ns, int steps) {
  for (int i = 0; i < steps; ++i) {
    advance_ns(dt_ns);
    if (!wait_idle()) return false;
  }
  return true;
}

// --- runner ------------------------------------------------------------------------------

namespace {

// CPU time of the calling thread (POSIX; 0 where the clock is missing).
double thread_cpu_s() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// The state before the first tick, in the shape of a tick's sample.
SampleRecord initial_sample(const ControlLoop& loop) {
  const Simulation& sim = loop.sim();
  SampleRecord r;
  r.step = sim.step_count();
  r.t_s = sim.time_s();
  r.q = sim.q();
  r.qd = sim.qd();
  r.q_target = loop.joint_command();
  r.X_WT = loop.tcp_pose();
  r.X_WT_target = loop.target_pose();
  r.gripper = sim.gripper_state();
  r.grasped_object = sim.grasped_object_name();
  r.wrench_F = sim.flange_wrench();
  return r;
}

}  // namespace

RealtimeRunner::RealtimeRunner(const Robot& robot, const Scene& scene,
                               const RealtimeRunnerOptions& options, std::shared_ptr<Clock> clock)
    : robot_(robot), scene_(scene), options_(options), clock_(std::move(clock)) {}

Expected<std::unique_ptr<RealtimeRunner>> RealtimeRunner::create(
    const Robot& robot, const Scene& scene, const RealtimeRunnerOptions& options,
    std::shared_ptr<Clock> clock) {
  if (!clock) clock = std::make_shared<SteadyClock>();
  std::unique_ptr<RealtimeRunner> runner(
      new RealtimeRunner(robot, scene, options, std::move(clock)));
  Expected<std::unique_ptr<ControlLoop>> loop =
      ControlLoop::create(robot.model, robot.spec, scene, options.loop);
  if (!loop.ok()) return loop.error();
  runner->loop_ = std::move(loop.value());
  runner->loop_options_ = options.loop;
  runner->dt_s_ = runner->loop_->sim().dt_s();
  runner->publish(initial_sample(*runner->loop_));
  runner->update_status(runner->clock_->now_ns(), false);
  return runner;
}

RealtimeRunner::~RealtimeRunner() { stop(); }

void RealtimeRunner::start() {
  const std::lock_guard lock(thread_mutex_);
  if (thread_.joinable()) return;
  stop_requested_ = false;
  last_wake_ns_ = clock_->now_ns();
  debt_ns_ = 0;
  {
    const std::lock_guard status_lock(status_mutex_);
    status_.running = true;
  }
  thread_ = std::thread([this] { thread_main(); });
}

void RealtimeRunner::stop() {
  const std::lock_guard lock(thread_mutex_);
  if (!thread_.joinable()) return;
  stop_requested_ = true;
  clock_->interrupt();
  thread_.join();
  const std::lock_guard status_lock(status_mutex_);
  status_.running = false;
}

void RealtimeRunner::enqueue(Action action) {
  {
    const std::lock_guard lock(actions_mutex_);
    actions_.push_back(action);
  }
  // Wakes the sim thread, so a step or pause takes effect now, not a period later.
  clock_->interrupt();
}

void RealtimeRunner::set_paused(bool paused) {
  enqueue({paused ? Action::Kind::kPause : Action::Kind::kResume});
}
void RealtimeRunner::step() { enqueue({Action::Kind::kStep}); }
void RealtimeRunner::set_speed(double speed) {
  if (!(speed > 0.0 && speed <= 16.0)) return;  // also rejects NaN
  enqueue({Action::Kind::kSpeed, speed});
}
void RealtimeRunner::reset() { enqueue({Action::Kind::kReset}); }
void RealtimeRunner::reset(const ControlLoopOptions& loop) {
  enqueue({Action::Kind::kReset, 1.0, loop});
}
void RealtimeRunner::set_whole_body(bool on) {
  enqueue({Action::Kind::kWholeBody, 1.0, std::nullopt, on});
}

void RealtimeRunner::set_command_source(std::shared_ptr<CommandSource> source) {
  const std::lock_guard lock(command_mutex_);
  command_source_ = std::move(source);
}

void RealtimeRunner::set_command(const Command& command) {
  const std::lock_guard lock(command_mutex_);
  command_ = command;
}

std::shared_ptr<const SimSnapshot> RealtimeRunner::snapshot() const {
  const std::lock_guard lock(snapshot_mutex_);
  return snapshot_;
}

RunnerStatus RealtimeRunner::status() const {
  const std::lock_guard lock(status_mutex_);
  return status_;
}

std::vector<SimEvent> RealtimeRunner::take_events() {
  const std::lock_guard lock(events_mutex_);
  std::vector<SimEvent> out(std::make_move_iterator(events_.begin()),
                            std::make_move_iterator(events_.end()));
  events_.clear();
  return out;
}

void RealtimeRunner::thread_main() {
  const auto period_ns = std::max<std::int64_t>(1, std::llround(options_.wake_period_s * 1e9));
  while (!stop_requested_) {
    const std::int64_t now = clock_->now_ns();
    wake(now);
    {
      const std::lock_guard lock(status_mutex_);
      status_.cpu_s = thread_cpu_s();
    }
    if (stop_requested_) break;
    // Scheduled from the start of this wake: a slow wake makes the next one come at once.
    clock_->sleep_until(now + period_ns);
  }
}

void RealtimeRunner::wake(std::int64_t now_ns) {
  apply_actions(now_ns);
  // Re-read: a reset may have taken a while, and that time must not be caught up.
  now_ns = std::max(now_ns, clock_->now_ns());
  const auto dt_ns = std::llround(dt_s_ * 1e9);
  bool dropped = false;
  int due = 0;
  if (!paused_) {
    debt_ns_ += std::llround(static_cast<double>(now_ns - last_wake_ns_) * speed_);
    const std::int64_t due_ticks = debt_ns_ / dt_ns;
    const auto max_ticks = static_cast<std::int64_t>(std::max(1, options_.max_ticks_per_wake));
    if (due_ticks > max_ticks) {
      // Behind: drop the excess rather than spiral (the sim runs slower than real time).
      dropped = true;
      dropped_s_ += static_cast<double>(due_ticks - max_ticks) * dt_s_;
      debt_ns_ -= (due_ticks - max_ticks) * dt_ns;
    }
    due = static_cast<int>(std::min(due_ticks, max_ticks));
    debt_ns_ -= due * dt_ns;
  }
  last_wake_ns_ = now_ns;
  run_ticks(due + pending_steps_);
  pending_steps_ = 0;
  update_status(now_ns, dropped);
}

void RealtimeRunner::apply_actions(std::int64_t now_ns) {
  std::vector<Action> actions;
  {
    const std::lock_guard lock(actions_mutex_);
    actions.swap(actions_);
  }
  for (const Action& a : actions) {
    switch (a.kind) {
      case Action::Kind::kPause:
        paused_ = true;
        debt_ns_ = 0;
        break;
      case Action::Kind::kResume:
        if (paused_) {
          paused_ = false;
          debt_ns_ = 0;
          last_wake_ns_ = now_ns;  // the paused time is not owed
        }
        break;
      case Action::Kind::kStep:
        if (paused_) ++pending_steps_;
        break;
      case Action::Kind::kSpeed:
        speed_ = a.speed;
        break;
      case Action::Kind::kWholeBody:
        loop_options_.whole_body = a.on;
        loop_->set_whole_body(a.on);
        break;
      case Action::Kind::kReset: {
        if (a.loop) loop_options_ = *a.loop;
        Expected<std::unique_ptr<ControlLoop>> loop =
            ControlLoop::create(robot_.model, robot_.spec, scene_, loop_options_);
        if (!loop.ok()) {
          last_error_ = "reset failed: " + loop.error().str();
          break;
        }
        loop_ = std::move(loop.value());
        ++generation_;
        pending_steps_ = 0;  // steps asked for before the reset are void
        debt_ns_ = 0;
        last_wake_ns_ = clock_->now_ns();
        publish(initial_sample(*loop_));
        break;
      }
    }
  }
}

void RealtimeRunner::run_ticks(int n) {
  Command command;
  std::shared_ptr<CommandSource> source;
  {
    const std::lock_guard lock(command_mutex_);
    command = command_;  // one command per wake: the sync point
    source = command_source_;
  }
  if (n <= 0) {
    // Only while paused: an idle poll consumes button edges the next tick would act on.
    if (source && paused_) source->idle(loop_->sim().time_s());
    return;
  }
  SampleRecord sample;
  // A source that watches its ticks (core/control/tick_observer.h) sees each one after it.
  auto* observer = dynamic_cast<TickObserver*>(source.get());
  for (int i = 0; i < n; ++i) {
    if (source) command = source->next_command(total_steps_, loop_->sim().time_s(), *loop_);
    sample = loop_->tick(command);
    ++total_steps_;
    if (observer != nullptr) observer->ticked(sample, *loop_);
    if (!sample.events.empty()) {
      const std::lock_guard lock(events_mutex_);
      for (const SimEvent& e : sample.events) events_.push_back(e);
      while (events_.size() > options_.max_pending_events) events_.pop_front();
    }
  }
  publish(sample);
}

void RealtimeRunner::publish(const SampleRecord& sample) {
  auto snap = std::make_shared<SimSnapshot>();
  const Simulation& sim = loop_->sim();
  snap->loop_generation = generation_;
  snap->sample = sample;
  snap->X_WL = sim.link_poses();
  snap->X_WO.reserve(static_cast<std::size_t>(sim.object_count()));
  for (int i = 0; i < sim.object_count(); ++i) snap->X_WO.push_back(sim.object_pose(i));
  snap->contacts = sim.contacts();
  // Built outside the lock; only the pointer swap is inside, so a reader never waits
  // for more than that (and the old snapshot lives on while a reader holds it).
  std::shared_ptr<const SimSnapshot> old;
  {
    const std::lock_guard lock(snapshot_mutex_);
    old = std::exchange(snapshot_, std::move(snap));
  }
}

void RealtimeRunner::update_status(std::int64_t now_ns, bool dropped) {
  const auto window_ns = std::llround(options_.rtf_window_s * 1e9);
  rtf_window_.push_back({now_ns, total_steps_, dropped});
  while (rtf_window_.size() > 2 && rtf_window_.front().wall_ns < now_ns - window_ns) {
    rtf_window_.pop_front();
  }
  double rtf = 0.0;
  const RtfSample& first = rtf_window_.front();
  const RtfSample& last = rtf_window_.back();
  if (!paused_ && last.wall_ns > first.wall_ns) {
    rtf = static_cast<double>(last.sim_steps - first.sim_steps) * dt_s_ /
          (static_cast<double>(last.wall_ns - first.wall_ns) * 1e-9);
  }
  const bool behind = std::any_of(rtf_window_.begin(), rtf_window_.end(),
                                  [](const RtfSample& s) { return s.dropped; });

  const std::lock_guard lock(status_mutex_);
  status_.paused = paused_;
  status_.speed = speed_;
  status_.step = loop_->sim().step_count();
  status_.sim_time_s = loop_->sim().time_s();
  status_.real_time_factor = rtf;
  status_.behind = behind;
  status_.dropped_s = dropped_s_;
  status_.ticks = static_cast<std::uint64_t>(total_steps_);
  status_.loop_generation = generation_;
  status_.whole_body = loop_->whole_body();
  status_.last_error = last_error_;
}

}  // namespace scs
