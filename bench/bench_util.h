// Shared set-up of the Google Benchmark programs: every timed run is one call
// (Iterations(1)), repeated as asked, and only the aggregates are reported
// (mean, median, stddev, cv; the median is the figure the README quotes).
// Google Benchmark's own flags (--benchmark_filter=..., --benchmark_format=json,
// --benchmark_repetitions=...) are accepted before or after the positional
// arguments each program documents.
#pragma once

#include <cstdlib>
#include <string>
#include <utility>

#include <benchmark/benchmark.h>

namespace bearing_cert::bench {

/// Registers benchmark `name`: `run()` is the timed region; `describe(result,
/// state)`, untimed, returns the line's label (and may set state.counters).
template <class Run, class Describe>
benchmark::internal::Benchmark* Add(const std::string& name, int repetitions, Run run, Describe describe) {
  return benchmark::RegisterBenchmark(name.c_str(),
                                      [run = std::move(run), describe = std::move(describe)](benchmark::State& state) {
                                        for (auto _ : state) {
                                          const auto result = run();
                                          state.PauseTiming();
                                          state.SetLabel(describe(result, state));
                                          state.ResumeTiming();
                                        }
                                      })
      ->Iterations(1)
      ->Repetitions(repetitions < 1 ? 1 : repetitions)
      ->ReportAggregatesOnly(true)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
}

/// Positional argument k (after Google Benchmark removed its flags), or `fallback`.
inline int IntArg(int argc, char** argv, int k, int fallback) { return argc > k ? std::atoi(argv[k]) : fallback; }

/// Runs what was registered; the exit status of main.
inline int RunAll() {
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace bearing_cert::bench
