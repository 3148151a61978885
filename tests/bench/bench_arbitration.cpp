// One arbitration step of adaptive-arbitration-expertise (Algorithm 1's e_x, Algorithm 2's
// simulated annealing for alpha with the shipped settings, the blend of eqs. 1-2) on
// random reach states: it runs once per user press inside a control tick, so its p99 must
// stay under 50 us (issue 8; the paper reports < 30 ms). The agent's a_R is computed
// outside the timed part (the DQN forward pass is its own benchmark below). Median and
// p99 of the per-step times are counters (median_us, p99_us).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "core/arbitration/adaptive_arbitration.h"
#include "core/arbitration/agent_factory.h"
#include "core/arbitration/reach_agent.h"
#include "support/bench_stats.h"

namespace scs::arb {
namespace {

struct Inputs {
  std::vector<ArbitrationInput> in;
};

Inputs random_inputs(const ArbitrationSettings& settings, const ReachAgent& agent, int n) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d lo = settings.task.workspace_min_W, hi = settings.task.workspace_max_W;
  const auto point = [&] {
    return Eigen::Vector3d(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                           lo.z() + u(rng) * (hi.z() - lo.z()));
  };
  Inputs inputs;
  for (int k = 0; k < n; ++k) {
    ArbitrationInput in;
    in.p_WS = point();
    in.p_WG = point();
    in.a_H = static_cast<DiscreteAction>(rng() % kDiscreteActionCount);
    in.a_R = agent.act(in.p_WS, in.p_WG);
    in.tau_s = 0.3 * u(rng);
    inputs.in.push_back(in);
  }
  return inputs;
}

void BM_ArbitrationStep(benchmark::State& state) {
  const auto method = static_cast<ArbitrationMethod>(state.range(0));
  const ArbitrationSettings settings = load_shipped_arbitration_settings().value();
  const GreedyReachAgent greedy{ReachTask(settings.task)};
  const Inputs inputs = random_inputs(settings, greedy, 4096);
  Arbitrator arbitrator(settings, method);
  std::vector<double> us;
  us.reserve(1 << 20);
  std::size_t k = 0;
  for (auto _ : state) {
    const ArbitrationInput& in = inputs.in[k++ % inputs.in.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const ArbitrationStep s = arbitrator.step(in);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(s.p_WS_next);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  state.SetLabel(arbitration_method_name(method));
  bench::report_latency(state, us);
}
BENCHMARK(BM_ArbitrationStep)
    ->Arg(static_cast<int>(ArbitrationMethod::kAdaptive))
    ->Arg(static_cast<int>(ArbitrationMethod::kAnnealing))
    ->Arg(static_cast<int>(ArbitrationMethod::kDiscretized))
    ->Unit(benchmark::kMicrosecond);

// a_R from the shipped DQN: one forward pass of the 6-64-64-6 network.
void BM_DqnAgentAct(benchmark::State& state) {
  const ArbitrationSettings settings = load_shipped_arbitration_settings().value();
  const auto agent = make_reach_agent("dqn", settings.task).value();
  const Inputs inputs = random_inputs(settings, *agent, 4096);
  std::size_t k = 0;
  for (auto _ : state) {
    const ArbitrationInput& in = inputs.in[k++ % inputs.in.size()];
    benchmark::DoNotOptimize(agent->act(in.p_WS, in.p_WG));
  }
}
BENCHMARK(BM_DqnAgentAct);

}  // namespace
}  // namespace scs::arb
