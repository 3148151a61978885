// Physics benchmarks: one 1 kHz control tick (IK + physics step) after settling (resting
// objects asleep): the shipped Panda in the table scene, and Rollin' Justin (47 DoF: base,
// torso, neck, two arms, two four-finger hands) on a bare floor. Target for both: >= 50x
// real time, i.e. < 20 us per tick.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/control/control_loop.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"

namespace scs {
namespace {

// kTickMovingBare: kTickMoving without the body's clearance to the scene (measured for the
// whole-body IK's collision avoidance), to show what that costs.
enum class Mode { kTick, kRawStep, kTickMoving, kTickMovingBare };

// The mobile robots stand on a floor (the shipped scenes put the base on the table top).
constexpr const char* kFloorScene =
    "name: floor\n"
    "robot:\n"
    "  base: {xyz: [0, 0, 0]}\n"
    "objects:\n"
    "  - {name: floor, shape: box, size: [6, 6, 0.1], mass: 0, pose: {xyz: [0, 0, -0.05]}}\n";

std::unique_ptr<ControlLoop> settled(const std::string& robot, const std::string& scene_name,
                                     const ControlLoopOptions& options) {
  const RobotSpec* spec = RobotRegistry::builtin().find(robot);
  if (spec == nullptr) throw std::runtime_error(robot + " not found in " + assets_dir());
  Expected<Scene> scene = scene_name == "floor" ? load_scene_string(kFloorScene, "floor")
                                                : load_scene_by_name(scene_name);
  if (!scene.ok()) throw std::runtime_error(scene.error().str());
  Expected<std::unique_ptr<ControlLoop>> loop = ControlLoop::create(*spec, scene.value(), options);
  if (!loop.ok()) throw std::runtime_error(loop.error().str());
  // 3 s: everything resting has fallen asleep (Bullet's deactivation time is 2 s).
  const Command zero;
  for (int i = 0; i < 3000; ++i) loop.value()->tick(zero);
  return std::move(loop.value());
}

void run_ticks(benchmark::State& state, const std::string& robot, const std::string& scene,
               Mode mode) {
  ControlLoopOptions options;
  if (mode == Mode::kTickMovingBare) options.body_avoid_influence_m = 0.0;
  auto loop = settled(robot, scene, options);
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
      case Mode::kTickMoving:
      case Mode::kTickMovingBare: {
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

void BM_PhysicsStepPandaTable(benchmark::State& state, Mode mode) {
  run_ticks(state, "panda", "table", mode);
}

void BM_PhysicsStepJustinFloor(benchmark::State& state, Mode mode) {
  run_ticks(state, "justin", "floor", mode);
}

BENCHMARK_CAPTURE(BM_PhysicsStepPandaTable, tick, Mode::kTick)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStepPandaTable, raw_step, Mode::kRawStep)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStepPandaTable, tick_moving, Mode::kTickMoving)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStepJustinFloor, tick, Mode::kTick)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStepJustinFloor, tick_moving, Mode::kTickMoving)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PhysicsStepJustinFloor, tick_moving_bare, Mode::kTickMovingBare)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace scs
