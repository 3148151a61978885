// One adaptive-DoF update (adaptive-dof-heuristic-behaviors Fig. 2, perception excluded):
// all seven behaviors with 2-5 remembered objects, the mixture (eqs. (8)-(9)), the 7x7
// eigen-decomposition of eq. (14) and the axis tracker. Target: median < 20 us a tick.
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/adaptive_dof/heuristic_behavior_mixture.h"

namespace scs::adof {
namespace {

DofSituation situation(int targets, double phase) {
  DofSituation s;
  const double heading = 0.3 * std::sin(phase);
  const Eigen::Vector3d z(std::cos(heading), std::sin(heading), 0.0);
  s.X_WE.linear().col(0) = Eigen::Vector3d::UnitZ();
  s.X_WE.linear().col(1) = z.cross(Eigen::Vector3d::UnitZ());
  s.X_WE.linear().col(2) = z;
  s.X_WE.linear() = s.X_WE.linear() * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).matrix();
  s.X_WE.translation() = Eigen::Vector3d(0.35 + 0.1 * std::sin(0.7 * phase), 0.05, 0.32);
  s.X_WB.translation() = Eigen::Vector3d(0.0, 0.0, 0.05);
  s.close_pixels = 40;
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.translation() = Eigen::Vector3d(0.1, 0.4, 0.3);
  s.X_WH = H;
  for (int i = 0; i < targets; ++i) {
    s.targets.push_back({i, Eigen::Vector3d(0.7, -0.3 + 0.15 * i, 0.25 + 0.02 * i), 0.5 * i});
  }
  return s;
}

void BM_AdaptiveDofUpdate(benchmark::State& state) {
  HeuristicBehaviorMixture mixture{AdaptiveDofSettings{}};
  // A smoothly changing situation, as from tick to tick; precomputed so only the update is
  // timed.
  std::vector<DofSituation> ticks;
  for (int i = 0; i < 256; ++i)
    ticks.push_back(situation(static_cast<int>(state.range(0)), 0.01 * i));
  std::size_t i = 0;
  for (auto _ : state) {
    const DofSuggestion& g = mixture.update(ticks[i++ & 255]);
    benchmark::DoNotOptimize(g.columns_E.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_AdaptiveDofUpdate)->Arg(2)->Arg(5)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scs::adof
