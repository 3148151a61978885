// Kinematics benchmarks: FK + Jacobian of the flange, and one full IK solve, for the
// shipped Panda. Target (issue 2): IK solve median < 50 us.
#include <benchmark/benchmark.h>

#include <random>

#include "core/robot/ik.h"
#include "core/robot/robot_registry.h"

namespace scs {
namespace {

const Robot& panda() {
  static const Robot robot = [] {
    const RobotSpec* spec = RobotRegistry::builtin().find("panda");
    if (!spec) throw std::runtime_error("panda not found in " + assets_dir());
    auto r = load_robot(*spec);
    if (!r) throw std::runtime_error(r.error().str());
    return std::move(r.value());
  }();
  return robot;
}

std::vector<Eigen::VectorXd> random_configurations(const Robot& r, int count) {
  std::mt19937_64 rng(11);
  const Eigen::VectorXd lo = r.model.lower_limits(), hi = r.model.upper_limits();
  std::vector<Eigen::VectorXd> out;
  for (int n = 0; n < count; ++n) {
    Eigen::VectorXd q = r.home_q();
    for (int i : r.arm_q_indices())
      q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    out.push_back(q);
  }
  return out;
}

void BM_FkJacobianPandaAllLinks(benchmark::State& state) {
  const Robot& r = panda();
  const Kinematics kin(r.model);
  const auto qs = random_configurations(r, 256);
  std::vector<Eigen::Isometry3d> X_WL;
  Matrix6Xd J;
  std::size_t i = 0;
  for (auto _ : state) {
    kin.forward(qs[i++ % qs.size()], &X_WL);
    kin.jacobian(X_WL, r.flange_link, Eigen::Vector3d::Zero(), &J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_FkJacobianPandaAllLinks);

void BM_IkSolvePandaFromHome(benchmark::State& state) {
  // One solve to a random reachable flange pose, starting at the home posture.
  const Robot& r = panda();
  const Kinematics kin(r.model);
  const IkSolver ik(kin, r.flange_link);
  std::vector<Eigen::Isometry3d> goals;
  for (const auto& q : random_configurations(r, 256)) goals.push_back(ik.tip_pose(q));
  const Eigen::VectorXd home = r.home_q();
  // One solve per repetition, a new goal each time: the median aggregate is then the
  // median solve time over the goals, not a mean dragged up by the slow tail.
  static std::size_t next_goal = 0;
  int failures = 0;
  for (auto _ : state) {
    const IkResult res = ik.solve(goals[next_goal++ % goals.size()], home, home);
    failures += !res.converged;
    benchmark::DoNotOptimize(res.q.data());
  }
  state.counters["not_converged"] = failures;
}
BENCHMARK(BM_IkSolvePandaFromHome)->Iterations(1)->Repetitions(256)->ReportAggregatesOnly(true);

void BM_IkTrackingStepPanda(benchmark::State& state) {
  // One DLS step as the control loop does every tick.
  const Robot& r = panda();
  const Kinematics kin(r.model);
  const IkSolver ik(kin, r.flange_link);
  const Eigen::VectorXd home = r.home_q();
  Eigen::Isometry3d goal = ik.tip_pose(home);
  goal.translation().x() += 0.01;
  for (auto _ : state) {
    const Eigen::VectorXd dq = ik.step(goal, home, home);
    benchmark::DoNotOptimize(dq.data());
  }
}
BENCHMARK(BM_IkTrackingStepPanda);

}  // namespace
}  // namespace scs
