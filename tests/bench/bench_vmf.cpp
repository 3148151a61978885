// The vMF statistics of one automaton tick (sct-integrated-autonomy Alg. 1): draw the n = 100
// candidates (line 3), then kappa and mu from the 20 % elite (lines 10-11). Next to the
// hundred phi_s evaluations of a tick (bench_sct.cpp) these should be noise.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "core/sct/von_mises_fisher.h"

namespace scs::sct {
namespace {

const Eigen::Vector3d kMu = Eigen::Vector3d(0.3, -0.5, 0.81).normalized();

void BM_VmfSample100(benchmark::State& state) {
  const double kappa = static_cast<double>(state.range(0));
  std::mt19937_64 rng(1);
  std::vector<Eigen::Vector3d> xs(100);
  for (auto _ : state) {
    sample_vmf(kMu, kappa, rng, xs);
    benchmark::DoNotOptimize(xs.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 100);
}
BENCHMARK(BM_VmfSample100)->Arg(3)->Arg(100);

void BM_VmfEstimateFromElite20(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::vector<Eigen::Vector3d> elite(20);
  sample_vmf(kMu, 3.0, rng, elite);
  for (auto _ : state) {
    benchmark::DoNotOptimize(elite.data());
    const double kappa = clamp_kappa(estimate_kappa_given_mean(elite, kMu));  // lines 10, 12
    const Eigen::Vector3d mu = estimate_mean(elite, kMu);                     // line 11
    benchmark::DoNotOptimize(kappa);
    benchmark::DoNotOptimize(mu);
  }
}
BENCHMARK(BM_VmfEstimateFromElite20);

}  // namespace
}  // namespace scs::sct
