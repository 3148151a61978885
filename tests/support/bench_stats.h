#pragma once
// Percentiles of per-iteration times that benchmarks report as counters (a median and a
// p99 say more about a step inside a control tick than Google Benchmark's mean).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

namespace scs::bench {

// The p-quantile (p in [0, 1]) of sorted values (nearest rank).
inline double quantile_of_sorted(const std::vector<double>& sorted, double p) {
  return sorted[std::min(sorted.size() - 1,
                         static_cast<std::size_t>(p * static_cast<double>(sorted.size())))];
}

// Sorts `times` and sets median_<unit>, p99_<unit> and max_<unit>.
inline void report_latency(benchmark::State& state, std::vector<double>& times,
                           const std::string& unit = "us") {
  if (times.empty()) return;
  std::sort(times.begin(), times.end());
  state.counters["median_" + unit] = quantile_of_sorted(times, 0.5);
  state.counters["p99_" + unit] = quantile_of_sorted(times, 0.99);
  state.counters["max_" + unit] = times.back();
}

}  // namespace scs::bench
