// One phi_s evaluation (sct eq. 1): the automaton evaluates it for every sample of every
// tick (n = hundreds), so it must stay in the microseconds.
#include <benchmark/benchmark.h>

#include <random>

#include "core/sct/sct_engine.h"

namespace scs::sct {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// A pour-like state: the bottle's tip is controlled, x1 x2 rotate it about its tip, x3
// lifts it; a max-tilt, a cone above the mug and a workspace box hold.
Template pour_like() {
  Template t;
  t.name = "bench";
  t.objects = {"mug", "bottle"};
  t.frames = {{"tip", "bottle", at(0, 0, 0.24), 0}, {"rim", "mug", at(0, 0, 0.1), 0}};
  State s;
  s.name = "rotate tip";
  s.mapping.controlled = "tip";
  AxisMapping a;
  a.input = 0;
  a.kind = MotionKind::kRotate;
  a.axis = Eigen::Vector3d::UnitX();
  a.gain = 0.5;
  s.mapping.axes.push_back(a);
  a.input = 1;
  a.axis = Eigen::Vector3d::UnitY();
  s.mapping.axes.push_back(a);
  a.input = 2;
  a.kind = MotionKind::kTranslate;
  a.axis = Eigen::Vector3d::UnitZ();
  a.gain = 0.05;
  s.mapping.axes.push_back(a);
  s.constraints.push_back(
      {"max tilt", MaxTilt{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), 120 * kPi / 180}});
  s.constraints.push_back({"above mug", Cone{"rim", Eigen::Vector3d::UnitZ(), 40 * kPi / 180}});
  s.constraints.push_back(
      {"workspace", Box{"world", Eigen::Vector3d(0, -0.5, 0), Eigen::Vector3d(1, 0.5, 1)}});
  Transition tr;
  tr.to = "rotate tip";
  tr.metric.kind = MetricKind::kAngle;
  tr.metric.a = "bottle";
  tr.metric.b = "world";
  tr.when = Comparison::kAbove;
  tr.threshold = 100 * kPi / 180;
  s.transitions = {tr};
  t.states = {s};
  t.initial = t.goal = s.name;
  return t;
}

void BM_SctPhiPourLikeState(benchmark::State& state) {
  auto engine = SctEngine::create(pour_like(), {"mug", "bottle"}).value();
  WorldState w;
  w.X_WO = {at(0.6, 0, 0), at(0.6, 0, 0.2)};
  w.X_WT = at(0.6, 0, 0.3);
  w.grasped_object = "bottle";
  engine->reset(w);
  (void)engine->step(Eigen::Vector3d::Zero(), w);  // the grasp offset
  const Eigen::Isometry3d H = engine->pose();
  std::mt19937 rng(1);
  std::normal_distribution<double> n;
  std::vector<Eigen::Vector3d> xs(256);
  for (auto& x : xs) x = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * 0.25;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(engine->phi(0, xs[i++ & 255], H));
  }
}
BENCHMARK(BM_SctPhiPourLikeState);

void BM_SctPhiAndLoss(benchmark::State& state) {
  auto engine = SctEngine::create(pour_like(), {"mug", "bottle"}).value();
  WorldState w;
  w.X_WO = {at(0.6, 0, 0), at(0.6, 0, 0.2)};
  w.X_WT = at(0.6, 0, 0.3);
  w.grasped_object = "bottle";
  engine->reset(w);
  (void)engine->step(Eigen::Vector3d::Zero(), w);
  const Eigen::Isometry3d H = engine->pose();
  std::size_t i = 0;
  for (auto _ : state) {
    const double a = 0.01 * static_cast<double>(i++ & 255);
    const Eigen::Isometry3d Hi =
        engine->phi(0, Eigen::Vector3d(std::cos(a), std::sin(a), 0.1) * 0.25, H);
    benchmark::DoNotOptimize(engine->loss(0, 0, Hi, H));
  }
}
BENCHMARK(BM_SctPhiAndLoss);

}  // namespace
}  // namespace scs::sct
