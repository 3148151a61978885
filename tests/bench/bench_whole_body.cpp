// Whole-body control (issue 19): one whole-body IK step (target p99 < 30 us) and the
// simulation's real-time factor at 1 kHz with a mobile-base robot (target >= 50x).
// The robot is the whole-body test robot, tests/data/mobile_arm.urdf (a holonomic base,
// a coupled three-joint torso, a 6-DoF arm: 12 joints) until Justin ships.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "support/bench_stats.h"
#include "support/mobile_arm.h"

namespace scs {
namespace {

void BM_WholeBodyIkStep(benchmark::State& state) {
  const test::MobileArm robot(state.range(0) == 0 ? MobileBaseSpec::Kind::holonomic
                                                  : MobileBaseSpec::Kind::differential);
  auto loop = robot.loop();
  const WholeBodyIk& wbik = *loop->whole_body_ik();
  WholeBodyIkOptions options;
  options.posture_gain = 0.0005;
  options.max_posture_step_rad = 1e-4;
  options.limit_gain_rad = 3e-4;
  Eigen::Isometry3d goal = loop->tcp_pose();
  goal.translation() += Eigen::Vector3d(0.6, 0.2, -0.1);  // out of the arm's reach
  Eigen::VectorXd q = loop->joint_command();
  const Eigen::VectorXd q_home = loop->home();
  WholeBodyStep step;
  std::vector<double> times_us;
  times_us.reserve(1 << 20);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    wbik.step(goal, q, q_home, options, &step);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(step.dq.data());
    q += step.dq;  // track the target, so every step is a different configuration
    times_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  bench::report_latency(state, times_us);
}
BENCHMARK(BM_WholeBodyIkStep)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("differential")
    ->Unit(benchmark::kMicrosecond);

// Control tick + 1 kHz physics step, the base driving and turning under a moving target.
void BM_MobileBaseRealtime(benchmark::State& state) {
  const test::MobileArm robot;
  auto loop = robot.loop();
  const Eigen::Isometry3d X0 = loop->tcp_pose();
  std::int64_t i = 0;
  for (auto _ : state) {
    const double t = 0.001 * static_cast<double>(i++);
    Command c;
    Eigen::Isometry3d X = X0;
    X.translation() +=
        Eigen::Vector3d(0.8 * std::sin(0.2 * t), 0.8 * (1.0 - std::cos(0.2 * t)), 0.0);
    c.X_WT = X;
    benchmark::DoNotOptimize(loop->tick(c));
  }
  state.counters["x_realtime"] = benchmark::Counter(static_cast<double>(state.iterations()) * 0.001,
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MobileBaseRealtime)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scs
