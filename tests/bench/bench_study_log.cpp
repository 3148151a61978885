// The study log under 1 kHz samples of the full width (16 joints, 12 method channels):
// - BM_StudyLogPushSample: what logging adds to a control tick on the simulation thread
//   (median and p99 of push_sample, with the writer thread committing beside it; the
//   target is under 5 us at p99). One push per 1 ms tick, paced as the real loop is, so
//   the writer runs as it would in a session.
// - BM_StudyLogWriterThroughput: samples per second the writer sustains (samples_per_s):
//   200 000 samples pushed at once into a ring that holds them all, until all are written.
// - BM_TrialRecorderDofTick: what recording the trial's input adds to a control tick (a
//   DoF command that changes every tick, the worst case: every tick is a line).
// - BM_StudyLogEndTrialWithRecording/bytes: a trial's end (durable commit of its row)
//   with an input recording of that size, against 0 bytes.
#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>
#include <vector>

#include "core/study/study_log.h"
#include "core/study/trial_recording.h"
#include "support/bench_stats.h"
#include "support/test_paths.h"

namespace scs::study {
namespace {

TickSample full_width(std::int64_t step) {
  TickSample s;
  s.step = step;
  s.t_s = 0.001 * static_cast<double>(step);
  s.joints = kMaxSampleJoints;
  for (int j = 0; j < kMaxSampleJoints; ++j) s.q_rad[static_cast<std::size_t>(j)] = 0.1 * j;
  s.channels = kMaxSampleChannels;
  for (int c = 0; c < kMaxSampleChannels; ++c) s.channel[static_cast<std::size_t>(c)] = 0.5;
  return s;
}

std::unique_ptr<StudyLog> open_trial(std::int64_t& trial, StudyLogOptions options = {}) {
  const std::string path = test::make_temp_dir("bench-study-log") + "/study.db";
  auto log = std::move(StudyLog::open(path, "bench", "id: bench\n", options).value());
  (void)log->add_participant("P01");
  const std::int64_t session = log->begin_session({"P01", 1, "bench", "", ""}).value();
  trial = log->begin_trial(session, {"c", 1, 1, false}, std::vector<std::string>(12, "x")).value();
  return log;
}

void BM_StudyLogPushSample(benchmark::State& state) {
  std::int64_t trial = 0;
  auto log = open_trial(trial);
  std::vector<double> us;
  std::int64_t step = 0;
  auto next_tick = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const TickSample s = full_width(step++);
    const auto t0 = std::chrono::steady_clock::now();
    log->push_sample(s);
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    next_tick += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next_tick);
  }
  (void)log->end_trial(trial, {});
  state.counters["dropped"] = static_cast<double>(log->samples_dropped());
  bench::report_latency(state, us);
}
BENCHMARK(BM_StudyLogPushSample)->Iterations(5000)->UseRealTime();

void BM_StudyLogWriterThroughput(benchmark::State& state) {
  for (auto _ : state) {
    constexpr int kSamples = 200000;
    StudyLogOptions options;
    options.queue_capacity = kSamples;  // nothing dropped: the writer's own pace is measured
    std::int64_t trial = 0;
    auto log = open_trial(trial, options);
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kSamples; ++i) log->push_sample(full_width(i));
    log->flush();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.counters["samples_per_s"] = static_cast<double>(log->samples_written()) / s;
    state.counters["dropped"] = static_cast<double>(log->samples_dropped());
    (void)log->end_trial(trial, {});
  }
}
BENCHMARK(BM_StudyLogWriterThroughput)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_TrialRecorderDofTick(benchmark::State& state) {
  Condition c;
  c.control.scheme = ControlScheme::kAdaptiveDof;
  TrialRecorder recorder(c, 1);
  adof::DofCommand command;
  std::vector<double> us;
  std::int64_t tick = 0;
  for (auto _ : state) {
    command.c = Eigen::Vector2d(0.5 + 1e-6 * static_cast<double>(tick), -0.25);
    ++tick;
    const auto t0 = std::chrono::steady_clock::now();
    recorder.dof(&command);
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  state.counters["bytes_per_tick"] =
      static_cast<double>(recorder.finish().size()) / static_cast<double>(tick);
  bench::report_latency(state, us);
}
BENCHMARK(BM_TrialRecorderDofTick)->Iterations(60000)->UseRealTime();

void BM_StudyLogEndTrialWithRecording(benchmark::State& state) {
  std::int64_t trial = 0;
  auto log = open_trial(trial);
  const std::int64_t session = 1;
  TrialResult result;
  result.input_recording.assign(static_cast<std::size_t>(state.range(0)), 'x');
  std::vector<double> ms;
  int index = 2;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    (void)log->end_trial(trial, result);
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    state.PauseTiming();
    trial = log->begin_trial(session, {"c", 1, index++, false}, {}).value();
    state.ResumeTiming();
  }
  bench::report_latency(state, ms, "ms");
}
BENCHMARK(BM_StudyLogEndTrialWithRecording)
    ->Arg(0)
    ->Arg(100000)
    ->Arg(1000000)
    ->Arg(4000000)
    ->Iterations(20)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace scs::study
