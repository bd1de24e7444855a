// Per-call latency percentiles for Google Benchmark programs. Google Benchmark reports the mean
// over an iteration batch; a control loop cares about the median and the tail of single calls,
// so each call is also timed on its own and the percentiles are attached as counters.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <ctime>
#include <vector>

namespace pronk::bench {

inline std::int64_t nowNs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

// Runs body() once per benchmark iteration, timing each call; reports p50/p99/max in ns.
template <typename F>
void timePerCall(benchmark::State& state, F&& body) {
  std::vector<std::int64_t> samples;
  samples.reserve(1 << 20);
  for (auto _ : state) {
    const std::int64_t t0 = nowNs();
    body();
    const std::int64_t t1 = nowNs();
    if (samples.size() < samples.capacity()) samples.push_back(t1 - t0);
  }
  if (samples.empty()) return;
  std::sort(samples.begin(), samples.end());
  auto pct = [&](double p) {
    return static_cast<double>(
        samples[std::min(samples.size() - 1, static_cast<std::size_t>(p * static_cast<double>(samples.size())))]);
  };
  state.counters["p50_ns"] = pct(0.50);
  state.counters["p99_ns"] = pct(0.99);
  state.counters["max_ns"] = static_cast<double>(samples.back());
}

}  // namespace pronk::bench
