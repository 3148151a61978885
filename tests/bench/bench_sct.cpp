// One phi_s evaluation (sct eq. 1): the automaton evaluates it for every sample of every
// tick (n = hundreds), so it must stay in the microseconds.
#include <benchmark/benchmark.h>

#include <random>

#include "core/sct/sct_engine.h"
#include "support/bench_templates.h"

namespace scs::sct {
namespace {

using bench::at;
using bench::kPi;

Template pour_like() { return bench::pour_like(false); }

void BM_SctPhiPourLikeState(benchmark::State& state) {
  auto [engine, w] = bench::holding_the_bottle(pour_like());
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
  auto [engine, w] = bench::holding_the_bottle(pour_like());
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
