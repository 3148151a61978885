// Perception benchmarks (adaptive-dof-heuristic-behaviors §4.2; issue 7): one update of
// the perception stand-in on the shipped table scene with the Panda's wrist camera over
// the cubes -- render depth + segments by ray casting, detect, update the memory -- and
// its parts. Target: well inside a 30 Hz camera's 33 ms on one core. Counters: median_ms
// and p90_ms per call, camera_hz = the frame rate one core affords at the median.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/control/control_loop.h"
#include "core/perception/perception.h"
#include "core/robot/robot_registry.h"
#include "core/sim/scene.h"
#include "support/bench_stats.h"

namespace scs::perception {
namespace {

enum class Part { kUpdate, kRender, kDetect };

struct Rig {
  std::unique_ptr<ControlLoop> loop;
  std::unique_ptr<Perception> perception;
};

// The Panda at home over the table scene, settled: the wrist camera sees 7 segments (the
// table among them), 4 of them graspable, and the fingers.
Rig table_rig() {
  const RobotSpec* spec = RobotRegistry::builtin().find("panda");
  if (spec == nullptr) throw std::runtime_error("panda not found in " + assets_dir());
  Expected<Scene> scene = load_scene_by_name("table");
  if (!scene.ok()) throw std::runtime_error(scene.error().str());
  Expected<std::unique_ptr<ControlLoop>> loop = ControlLoop::create(*spec, scene.value());
  if (!loop.ok()) throw std::runtime_error(loop.error().str());
  const Command zero;
  for (int i = 0; i < 500; ++i) loop.value()->tick(zero);  // objects settle on the table
  Expected<std::unique_ptr<Perception>> p = Perception::create(loop.value()->sim(), spec->tcp_link);
  if (!p.ok()) throw std::runtime_error(p.error().str());
  return {std::move(loop.value()), std::move(p.value())};
}

void BM_PerceptionTable(benchmark::State& state, Part part) {
  Rig rig = table_rig();
  const PerceptionOutput& first = rig.perception->update();
  int graspable = 0;
  for (const DetectedObject& d : first.detections) graspable += d.graspable ? 1 : 0;
  CameraFrame frame;
  WristCamera camera = WristCamera::create(rig.loop->sim(), rig.loop->spec().tcp_link).value();
  camera.render(&frame);
  const ObjectDetector detector;
  std::vector<double> ms;
  ms.reserve(1 << 16);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    switch (part) {
      case Part::kUpdate:
        benchmark::DoNotOptimize(rig.perception->update());
        break;
      case Part::kRender:
        camera.render(&frame);
        benchmark::DoNotOptimize(frame.depth_m.data());
        break;
      case Part::kDetect:
        benchmark::DoNotOptimize(detector.detect(frame, Eigen::Vector3d::Zero()));
        break;
    }
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  const CameraIntrinsics& k = rig.perception->settings().camera.intrinsics;
  state.counters["pixels"] = static_cast<double>(k.width_px * k.height_px);
  state.counters["segments"] = static_cast<double>(first.detections.size());
  state.counters["graspable"] = graspable;
  if (!ms.empty()) {
    std::sort(ms.begin(), ms.end());
    state.counters["median_ms"] = bench::quantile_of_sorted(ms, 0.5);
    state.counters["p90_ms"] = bench::quantile_of_sorted(ms, 0.9);
    // Frames per second one core affords at the median.
    state.counters["camera_hz"] = 1000.0 / bench::quantile_of_sorted(ms, 0.5);
  }
}

BENCHMARK_CAPTURE(BM_PerceptionTable, update, Part::kUpdate)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PerceptionTable, render, Part::kRender)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PerceptionTable, detect, Part::kDetect)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace scs::perception
