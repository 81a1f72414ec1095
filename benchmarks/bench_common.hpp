// Shared by the benchmarks: the mean comes from Google Benchmark's own loop; the worst case
// from a second pass that times each call alone with the steady clock (so it includes the
// clock's own ~20 ns) and reports p50, p99 and max per call as counters.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace pbench {

inline constexpr int kWorstCaseSamples = 20000;

template <class F>
void run_with_worst_case(benchmark::State& state, F&& step) {
  for (auto _ : state) step();
  std::vector<double> ns(kWorstCaseSamples);
  for (double& t : ns) {
    const auto t0 = std::chrono::steady_clock::now();
    step();
    const auto t1 = std::chrono::steady_clock::now();
    t = std::chrono::duration<double, std::nano>(t1 - t0).count();
  }
  std::sort(ns.begin(), ns.end());
  state.counters["p50_ns"] = ns[ns.size() / 2];
  state.counters["p99_ns"] = ns[ns.size() * 99 / 100];
  state.counters["max_ns"] = ns.back();
}

}  // namespace pbench
