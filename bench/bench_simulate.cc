// Benchmark of the analysis stage (issue 4): one cube simulation to t0+T, and
// campaign throughput (Google Benchmark, medians). Timing is reported, never
// asserted.
//   bench_simulate [FILE=examples/cube.json] [SAMPLES=2000] [--benchmark_...]
// simulate/*: 25 runs of Simulate, to t0+T only and with output rows and the
// post-T phase; the label holds steps, F evaluations and ||delta(t0+T)||.
// campaign/*: one campaign of SAMPLES starts on all hardware threads, and of
// SAMPLES/4 on one thread (no falsifier); the simulations/s counter is the
// campaign's own throughput.
#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>

#include "analysis/campaign.h"
#include "analysis/simulate.h"
#include "bench/bench_util.h"
#include "lib/formation_io.h"
#include "lib/spectrum.h"

#ifndef BC_SOURCE_DIR
#define BC_SOURCE_DIR "."
#endif

namespace bc = bearing_cert;
namespace an = bearing_cert::analysis;

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const std::string file = argc > 1 ? argv[1] : std::string(BC_SOURCE_DIR) + "/examples/cube.json";
  const int samples = bc::bench::IntArg(argc, argv, 2, 2000);
  const bc::Formation f = bc::LoadFormation(file);
  const bc::SpectrumResult s = bc::ComputeSpectrum(f);

  for (const bool record : {false, true}) {
    an::SimulateOptions o;
    o.record = record;
    if (!record) o.post_time = 0;
    bc::bench::Add(
        std::string("simulate/") + (record ? "with_output_rows_and_post_T" : "to_t0+T_only"), 25,
        [f, s, o] { return an::Simulate(f, s, o); },
        [](const an::SimulationResult& r, benchmark::State&) {
          char label[128];
          std::snprintf(label, sizeof label, "%ld steps, %ld F evaluations, ||delta(t0+T)|| = %.3g", r.steps,
                        r.rhs_evaluations, r.delta_final);
          return std::string(label);
        });
  }

  for (const int threads : {0, 1}) {
    an::CampaignOptions co;
    co.samples = threads == 1 ? std::max(1, samples / 4) : samples;
    co.seed = 1;
    co.falsify = false;
    co.threads = threads;
    bc::bench::Add(
        "campaign/samples=" + std::to_string(co.samples) +
            (threads == 1 ? "/threads=1" : "/threads=" + std::to_string(std::thread::hardware_concurrency())),
        1, [f, s, co] { return an::RunCampaign(f, s, co); },
        [](const an::CampaignResult& r, benchmark::State& st) {
          st.counters["simulations/s"] = r.sims_per_second;
          st.counters["threads"] = r.threads;
          return std::string();
        });
  }
  return bc::bench::RunAll();
}
