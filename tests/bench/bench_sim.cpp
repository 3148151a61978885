// Physics benchmarks: one 1 kHz step of the shipped Panda in the table scene, after
// settling (resting objects asleep). Target: >= 50x real time, i.e. < 20 us per step.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"

namespace scs {
namespace {

enum class Mode { kTick, kRawStep, kTickMoving };

std::unique_ptr<ControlLoop> settled_panda_on_table() {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  if (spec == nullptr) throw std::runtime_error("panda not found in " + assets_dir());
  Expected<Scene> scene = load_scene_by_name("table");
  if (!scene.ok()) throw std::runtime_error(scene.error().str());
  Expected<std::unique_ptr<ControlLoop>> loop = ControlLoop::create(*spec, scene.value());
  if (!loop.ok()) throw std::runtime_error(loop.error().str());
  // 3 s: everything resting has fallen asleep (Bullet's deactivation time is 2 s).
  const Command zero;
  for (int i = 0; i < 3000; ++i) loop.value()->tick(zero);
  return std::move(loop.value());
}

void BM_PhysicsStepPandaTable(benchmark::State& state, Mode mode) {
  auto loop = settled_panda_on_table();
  const Command zero;
  Command moving;
  std::int64_t i = 0;
  for (auto _ : state) {
    switch (mode) {
      case Mode::kTick:
        benchmark::DoNotOptimize(loop->tick(zero));
        break;
      case Mode::kRawStep:
        loop->sim().step();
        break;
      case Mode::kTickMoving: {
        // A slow circle in the horizontal plane, as a user steering the arm would do.
        const double t = 0.001 * static_cast<double>(i++);
        moving.twist_W[0] = 0.1 * std::cos(t);
        moving.twist_W[1] = 0.1 * std::sin(t);
        benchmark::DoNotOptimize(loop->tick(moving));
        break;
      }
    }
  }
  // Simulated seconds per wall-clock second (1 step = 1 ms).
  state.counters["x_realtime"] = benchmark::Counter(static_cast<double>(state.iterations()) * 0.001,
                                                    benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_PhysicsStepPandaTable, tick, Mode::kTick)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStepPandaTable, raw_step, Mode::kRawStep)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStepPandaTable, tick_moving, Mode::kTickMoving)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scs
