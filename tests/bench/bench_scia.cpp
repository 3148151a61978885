// One SCIA automaton step (sct-integrated-autonomy Algorithm 1 lines 3-13) with n = 100
// samples on a pour-like state: it runs inside the 1 kHz control tick, so its p99 must
// stay under 0.5 ms (issue 6; the paper's comparable step took ~30 ms). The median and the
// p99 of the per-step times are reported as counters (median_us, p99_us).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <span>
#include <vector>

#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/sct/robot_aware_loss.h"
#include "core/sct/scia_automaton.h"
#include "core/sct/sct_engine.h"
#include "core/sct/von_mises_fisher.h"
#include "core/sim/scene.h"
#include "support/bench_stats.h"
#include "support/bench_templates.h"

namespace scs::sct {
namespace {

using bench::at;
using bench::kPi;

Template pour_like() { return bench::pour_like(true); }

void BM_SciaStepPourLikeN100(benchmark::State& state) {
  EngineOptions options;
  options.transitions_on_actual_pose = false;
  auto [engine, w] = bench::holding_the_bottle(pour_like(), options);
  SciaOptions o;
  o.n_samples = 100;
  SciaAutomaton automaton(o);
  automaton.start(*engine);
  // The engine advances with the automaton's commands, so kappa and mu evolve as in a run;
  // restarted before the goal, so every timed step is a full Algorithm 1 tick.
  std::vector<double> us;
  us.reserve(1 << 20);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const SciaStep s = automaton.step(*engine);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(s.x);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    state.PauseTiming();
    w.X_WT = engine->pose();
    const StepResult r = engine->step(s.x, w);
    if (r.goal_reached || s.status != SciaStatus::kActive) {
      engine->reset(w);
      (void)engine->step(Eigen::Vector3d::Zero(), w);
      automaton.start(*engine);
    }
    state.ResumeTiming();
  }
  scs::bench::report_latency(state, us);
}
BENCHMARK(BM_SciaStepPourLikeN100)->Unit(benchmark::kMicrosecond);

// Alg. 1 lines 5-6 alone for n = 100 candidates on the pour-like state, the two ways the
// automaton can evaluate them, in one run: one phi + loss call per candidate (the step
// before issue 20) and phi_and_loss (the step now), which computes the frames that do not
// ride with the hand and the controlled frame's offset once. Same results bit for bit
// (test SctTemplates.CandidatesAtOnceAreBitForBitTheOneAtATimeResults).
template <bool kAtOnce>
void BM_SciaCandidatesN100(benchmark::State& state) {
  EngineOptions options;
  options.transitions_on_actual_pose = false;
  auto [engine, w] = bench::holding_the_bottle(pour_like(), options);
  std::mt19937_64 rng(3);
  std::vector<Eigen::Vector3d> x(100);
  sample_vmf(Eigen::Vector3d(0.3, -0.2, 0.9), 10.0, rng, std::span<Eigen::Vector3d>(x));
  constexpr double kGamma = 0.5;
  std::vector<Eigen::Isometry3d> H(x.size());
  std::vector<double> L(x.size());
  const Eigen::Isometry3d H_prev = engine->pose();
  const int s = engine->state();
  std::vector<double> us;
  us.reserve(1 << 20);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    if constexpr (kAtOnce) {
      benchmark::DoNotOptimize(engine->phi_and_loss(s, 0, kGamma, x, H_prev, L).data());
    } else {
      for (std::size_t i = 0; i < x.size(); ++i) {
        H[i] = engine->phi(s, kGamma * x[i], H_prev);
        L[i] = engine->loss(s, 0, H[i], H_prev);
      }
    }
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(L.data());
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  scs::bench::report_latency(state, us);
}
BENCHMARK(BM_SciaCandidatesN100<false>)
    ->Name("BM_SciaCandidatesN100/one_at_a_time")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SciaCandidatesN100<true>)
    ->Name("BM_SciaCandidatesN100/at_once")
    ->Unit(benchmark::kMicrosecond);

// The same step with the robot-aware loss on (beyond the paper, issue 6): the timed part is
// what SctController does per tick, prepare(q) (J, J^+, grad M: 2 n + 1 Jacobians) then
// the n = 100 step, each sample paying the extra term. The Panda's joint command follows
// the engine's target by one IK step per tick (untimed).
void BM_SciaStepPourLikeN100RobotAware(benchmark::State& state) {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  Expected<Scene> scene = load_scene_by_name("table");
  if (spec == nullptr || !scene.ok()) {
    state.SkipWithError("no panda or table scene");
    return;
  }
  auto loop = ControlLoop::create(*spec, scene.value()).value();
  EngineOptions options;
  options.transitions_on_actual_pose = false;
  auto engine = SctEngine::create(pour_like(), {"mug", "bottle"}, options).value();
  WorldState w;
  w.X_WO = {at(0.5, 0, 0.1), at(0.5, 0, 0.3)};
  w.X_WT = at(0.5, 0, 0.4);
  w.X_WT.linear() = loop->tcp_pose().linear();
  w.grasped_object = "bottle";
  const auto restart = [&](SciaAutomaton& a) {
    engine->reset(w);
    (void)engine->step(Eigen::Vector3d::Zero(), w);
    a.start(*engine);
  };
  auto loss = std::make_shared<RobotAwareLoss>(*loop);
  SciaOptions o;
  o.n_samples = 100;
  o.extra_loss = make_extra_loss(loss);
  o.extra_loss_weight = 1.0;
  SciaAutomaton automaton(o);
  restart(automaton);
  Eigen::VectorXd q = loop->ik().solve(engine->pose(), loop->home(), loop->home()).q;
  std::vector<double> us;
  us.reserve(1 << 20);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    loss->prepare(q);
    const SciaStep s = automaton.step(*engine);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(s.x);
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    state.PauseTiming();
    w.X_WT = engine->pose();
    const StepResult r = engine->step(s.x, w);
    q += loop->ik().step(engine->pose(), q, loop->home());
    if (r.goal_reached || s.status != SciaStatus::kActive) {
      restart(automaton);
      q = loop->ik().solve(engine->pose(), q, loop->home()).q;
    }
    state.ResumeTiming();
  }
  scs::bench::report_latency(state, us);
}
BENCHMARK(BM_SciaStepPourLikeN100RobotAware)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scs::sct
