// The real-time runner: pacing (pause, step, speed, catch-up limit), reset, the zero
// command, and snapshots that are consistent and independent of the pacing. All on a
// ManualClock, so the tests run as fast as the ticks and never depend on timing.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <thread>

#include "core/control/realtime_runner.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "support/scenes.h"

namespace scs {
namespace {

constexpr std::int64_t kMs = 1'000'000;

const Robot& panda() {
  static const Robot robot = [] {
    Expected<Robot> r = resolve_robot("panda");
    if (!r.ok()) throw std::runtime_error(r.error().str());
    return std::move(r.value());
  }();
  return robot;
}

Command twist_x(double v) {
  Command c;
  c.twist_W[0] = v;
  return c;
}

class RealtimeRunnerTest : public ::testing::Test {
 protected:
  std::unique_ptr<RealtimeRunner> make(RealtimeRunnerOptions options = {}) {
    Expected<std::unique_ptr<RealtimeRunner>> r =
        RealtimeRunner::create(panda(), test::table_scene(), options, clock_);
    if (!r.ok()) {
      ADD_FAILURE() << r.error().str();
      return nullptr;
    }
    return std::move(r.value());
  }
  // Starts the thread and waits until it sleeps on the clock.
  std::unique_ptr<RealtimeRunner> started(RealtimeRunnerOptions options = {}) {
    auto runner = make(options);
    if (runner) {
      runner->start();
      EXPECT_TRUE(clock_->wait_idle());
    }
    return runner;
  }
  // Real time passes in 1 ms increments, each one waited for.
  void run_wall_ms(int ms) { ASSERT_TRUE(clock_->advance_and_wait(kMs, ms)); }
  // An action was queued: wait until the sim thread applied it.
  void sync() { ASSERT_TRUE(clock_->wait_idle()); }

  std::shared_ptr<ManualClock> clock_ = std::make_shared<ManualClock>();
};

TEST_F(RealtimeRunnerTest, TicksFollowWallTimeAtSpeedOne) {
  auto runner = started();
  ASSERT_TRUE(runner);
  EXPECT_EQ(runner->snapshot()->sample.step, 0);
  run_wall_ms(100);
  const RunnerStatus s = runner->status();
  EXPECT_TRUE(s.running);
  EXPECT_EQ(s.step, 100);
  EXPECT_DOUBLE_EQ(s.sim_time_s, 0.1);
  EXPECT_EQ(runner->snapshot()->sample.step, 100);
  EXPECT_NEAR(s.real_time_factor, 1.0, 1e-9);
  EXPECT_FALSE(s.behind);
}

TEST_F(RealtimeRunnerTest, PauseStopsSimTimeAndResumeDoesNotCatchUp) {
  auto runner = started();
  ASSERT_TRUE(runner);
  run_wall_ms(20);
  runner->set_paused(true);
  sync();
  const std::int64_t paused_at = runner->status().step;
  EXPECT_EQ(paused_at, 20);
  run_wall_ms(500);
  RunnerStatus s = runner->status();
  EXPECT_TRUE(s.paused);
  EXPECT_EQ(s.step, paused_at) << "no tick while paused";
  EXPECT_EQ(runner->snapshot()->sample.step, paused_at);
  EXPECT_EQ(s.real_time_factor, 0.0);

  runner->set_paused(false);
  sync();
  EXPECT_EQ(runner->status().step, paused_at) << "the paused time is not owed";
  run_wall_ms(10);
  s = runner->status();
  EXPECT_FALSE(s.paused);
  EXPECT_EQ(s.step, paused_at + 10);
}

TEST_F(RealtimeRunnerTest, StepAdvancesExactlyOneTickWhilePaused) {
  auto runner = started();
  ASSERT_TRUE(runner);
  runner->set_paused(true);
  sync();
  const double dt = runner->dt_s();
  for (int i = 1; i <= 3; ++i) {
    runner->step();
    sync();
    EXPECT_EQ(runner->status().step, i);
    EXPECT_DOUBLE_EQ(runner->snapshot()->sample.t_s, i * dt);
  }
  run_wall_ms(50);
  EXPECT_EQ(runner->status().step, 3) << "still paused after stepping";

  runner->set_paused(false);
  runner->step();  // ignored while running: it would not be "one tick" any more
  sync();
  EXPECT_EQ(runner->status().step, 3);
}

TEST_F(RealtimeRunnerTest, SpeedScalesTicksPerWallSecond) {
  auto runner = started();
  ASSERT_TRUE(runner);
  run_wall_ms(1000);
  const std::int64_t at_x1 = runner->status().step;
  EXPECT_EQ(at_x1, 1000);

  runner->set_speed(2.0);
  sync();
  run_wall_ms(1000);
  RunnerStatus s = runner->status();
  EXPECT_EQ(s.speed, 2.0);
  EXPECT_EQ(s.step - at_x1, 2000) << "x2: twice as many ticks per wall second";
  EXPECT_NEAR(s.real_time_factor, 2.0, 1e-9);

  runner->set_speed(0.25);
  sync();
  run_wall_ms(1000);
  s = runner->status();
  EXPECT_EQ(s.step - at_x1 - 2000, 250);
  EXPECT_NEAR(s.real_time_factor, 0.25, 1e-9);

  runner->set_speed(0.0);  // not a speed: ignored
  runner->set_speed(-1.0);
  runner->set_speed(std::nan(""));
  sync();
  EXPECT_EQ(runner->status().speed, 0.25);
}

TEST_F(RealtimeRunnerTest, ResetReturnsToTheInitialState) {
  auto runner = started();
  ASSERT_TRUE(runner);
  const std::shared_ptr<const SimSnapshot> initial = runner->snapshot();
  runner->set_command(twist_x(0.1));
  run_wall_ms(300);
  const std::shared_ptr<const SimSnapshot> moved = runner->snapshot();
  ASSERT_GT((moved->sample.X_WT.translation() - initial->sample.X_WT.translation()).norm(), 0.01)
      << "the command moved the arm";

  runner->clear_command();
  runner->set_paused(true);
  runner->reset();
  sync();
  const std::shared_ptr<const SimSnapshot> after = runner->snapshot();
  EXPECT_EQ(after->sample.step, 0);
  EXPECT_EQ(after->sample.t_s, 0.0);
  EXPECT_EQ(after->loop_generation, initial->loop_generation + 1);
  EXPECT_EQ(after->sample.q, initial->sample.q);
  EXPECT_TRUE(after->sample.X_WT.isApprox(initial->sample.X_WT, 0.0));
  EXPECT_EQ(after->X_WO.size(), initial->X_WO.size());
  for (std::size_t i = 0; i < after->X_WO.size(); ++i) {
    EXPECT_TRUE(after->X_WO[i].isApprox(initial->X_WO[i], 0.0))
        << test::table_scene().objects[i].name;
  }
  const RunnerStatus s = runner->status();
  EXPECT_EQ(s.step, 0);
  EXPECT_TRUE(s.paused) << "reset keeps the pause state";
  EXPECT_TRUE(s.last_error.empty()) << s.last_error;
}

TEST_F(RealtimeRunnerTest, WithoutACommandTheRobotHoldsStill) {
  auto runner = started();
  ASSERT_TRUE(runner);
  const std::shared_ptr<const SimSnapshot> initial = runner->snapshot();
  run_wall_ms(1000);
  const std::shared_ptr<const SimSnapshot> later = runner->snapshot();
  ASSERT_EQ(later->sample.step, 1000);
  EXPECT_TRUE(later->sample.command.is_zero());
  EXPECT_LT((later->sample.X_WT.translation() - initial->sample.X_WT.translation()).norm(), 1e-3);
  EXPECT_TRUE(later->sample.X_WT_target.isApprox(initial->sample.X_WT_target, 0.0))
      << "the target does not move";
  EXPECT_LT((later->sample.q - initial->sample.q).cwiseAbs().maxCoeff(), 1e-3);
}

TEST_F(RealtimeRunnerTest, FallingBehindDropsTimeInsteadOfSpiralling) {
  RealtimeRunnerOptions options;
  options.max_ticks_per_wake = 10;
  auto runner = started(options);
  ASSERT_TRUE(runner);
  // One second passes between two wakes (a machine that stalled): only 10 ticks run.
  ASSERT_TRUE(clock_->advance_and_wait(1000 * kMs));
  RunnerStatus s = runner->status();
  EXPECT_EQ(s.step, 10);
  EXPECT_TRUE(s.behind);
  EXPECT_NEAR(s.dropped_s, 0.99, 1e-9);
  EXPECT_LT(s.real_time_factor, 0.02);
  // Back to normal: no debt left over, two ticks per 2 ms wake.
  run_wall_ms(2);
  EXPECT_EQ(runner->status().step, 12);
  run_wall_ms(1500);  // the drop leaves the 1 s window
  s = runner->status();
  EXPECT_FALSE(s.behind);
  EXPECT_NEAR(s.real_time_factor, 1.0, 1e-9);
}

// Every published snapshot equals the state of a directly ticked loop at the same step,
// field by field: nothing mixes two ticks, and the pacing changes nothing.
struct Pacing {
  double speed;
  std::int64_t increment_ns;
  int increments;
};

class RealtimeRunnerPacing : public RealtimeRunnerTest,
                             public ::testing::WithParamInterface<Pacing> {};

TEST_P(RealtimeRunnerPacing, SnapshotsAreConsistentAndMatchADirectRun) {
  const Pacing pacing = GetParam();
  const Command command = twist_x(0.08);

  // Reference: the same command ticked directly.
  Expected<std::unique_ptr<ControlLoop>> direct =
      ControlLoop::create(panda().model, panda().spec, test::table_scene(), {});
  ASSERT_TRUE(direct.ok()) << direct.error().str();
  struct Ref {
    Eigen::VectorXd q;
    Eigen::Isometry3d X_WT;
    std::vector<Eigen::Isometry3d> X_WO;
  };
  const int max_steps = 500;
  std::vector<Ref> ref(max_steps + 1);
  const auto record = [&](int step) {
    ref[static_cast<std::size_t>(step)] = {
        direct.value()->sim().q(), direct.value()->tcp_pose(), {}};
    for (int i = 0; i < direct.value()->sim().object_count(); ++i)
      ref[static_cast<std::size_t>(step)].X_WO.push_back(direct.value()->sim().object_pose(i));
  };
  record(0);
  for (int k = 1; k <= max_steps; ++k) {
    direct.value()->tick(command);
    record(k);
  }

  auto runner = make();
  ASSERT_TRUE(runner);
  runner->set_command(command);
  runner->set_speed(pacing.speed);
  runner->start();
  sync();

  // A reader thread, like the viewport, grabs snapshots while the sim runs. The clock
  // waits for at least one read per increment, so a loaded machine that starves the
  // reader cannot make it see too few snapshots to check.
  std::atomic<bool> done{false};
  std::atomic<long> reads{0};
  std::vector<std::shared_ptr<const SimSnapshot>> seen;
  std::thread reader([&] {
    while (!done) {
      auto s = runner->snapshot();
      if (seen.empty() || seen.back() != s) seen.push_back(std::move(s));
      reads.fetch_add(1);
    }
  });
  for (int i = 0; i < pacing.increments; ++i) {
    const long before = reads.load();
    clock_->advance_ns(pacing.increment_ns);
    ASSERT_TRUE(clock_->wait_idle());
    while (reads.load() <= before + 1) std::this_thread::yield();  // one whole read after
  }
  done = true;
  reader.join();
  seen.push_back(runner->snapshot());

  const double dt = runner->dt_s();
  const int tcp = panda().tcp_link;
  EXPECT_GT(seen.size(), 5u) << "the reader saw the sim move";
  ASSERT_GT(seen.back()->sample.step, 100);
  ASSERT_LE(seen.back()->sample.step, max_steps);
  for (const auto& snap : seen) {
    const SampleRecord& s = snap->sample;
    SCOPED_TRACE("step " + std::to_string(s.step));
    const Ref& r = ref[static_cast<std::size_t>(s.step)];
    EXPECT_EQ(s.t_s, static_cast<double>(s.step) * dt);
    EXPECT_EQ(s.q, r.q);
    EXPECT_TRUE(s.X_WT.isApprox(r.X_WT, 0.0));
    EXPECT_TRUE(snap->X_WL[static_cast<std::size_t>(tcp)].isApprox(s.X_WT, 0.0))
        << "link poses from the same tick as the sample";
    ASSERT_EQ(snap->X_WO.size(), r.X_WO.size());
    for (std::size_t i = 0; i < r.X_WO.size(); ++i)
      EXPECT_TRUE(snap->X_WO[i].isApprox(r.X_WO[i], 0.0));
  }
}

INSTANTIATE_TEST_SUITE_P(Speeds, RealtimeRunnerPacing,
                         ::testing::Values(Pacing{1.0, kMs, 300},        // 1 ms steps
                                           Pacing{4.0, 3'100'000, 30},   // x4, odd steps
                                           Pacing{0.5, 700'000, 700}));  // x0.5, sub-ms

TEST_F(RealtimeRunnerTest, CreateFailsOnABadRobotAndStopIsIdempotent) {
  Robot broken = panda();
  broken.spec.flange_link = "no_such_link";
  Expected<std::unique_ptr<RealtimeRunner>> r =
      RealtimeRunner::create(broken, test::table_scene(), {}, clock_);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().str().find("flange link 'no_such_link' not found"), std::string::npos)
      << r.error().str();

  auto runner = make();
  ASSERT_TRUE(runner);
  runner->stop();  // never started: nothing to do
  EXPECT_FALSE(runner->status().running);
  runner->start();
  runner->start();
  sync();
  runner->stop();
  runner->stop();
  EXPECT_FALSE(runner->status().running);
}

}  // namespace
}  // namespace scs
