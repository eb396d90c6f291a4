// Benchmark of the analysis stage (issue 4): one cube simulation to t0+T, and
// campaign throughput on all cores. Timing is reported, never asserted.
//   bench_simulate [FILE] [SAMPLES]   (default: examples/cube.json, 2000)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "analysis/campaign.h"
#include "analysis/simulate.h"
#include "lib/formation_io.h"
#include "lib/spectrum.h"

#ifndef BC_SOURCE_DIR
#define BC_SOURCE_DIR "."
#endif

namespace bc = bearing_cert;
namespace an = bearing_cert::analysis;

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : std::string(BC_SOURCE_DIR) + "/examples/cube.json";
  const int samples = argc > 2 ? std::atoi(argv[2]) : 2000;
  const bc::Formation f = bc::LoadFormation(file);
  const bc::SpectrumResult s = bc::ComputeSpectrum(f);

  // 1. One simulation to t0+T (the state underflows), best and median of 25.
  for (const bool record : {false, true}) {
    an::SimulateOptions o;
    o.record = record;
    if (!record) o.post_time = 0;
    std::vector<double> ms;
    an::SimulationResult last;
    for (int k = 0; k < 25; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      last = an::Simulate(f, s, o);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("simulate %s (%s): best %.2f ms, median %.2f ms; %ld steps, %ld F evaluations, ||delta(t0+T)|| = %.3g\n",
                file.c_str(), record ? "with output rows and post-T phase" : "to t0+T only", ms.front(),
                ms[ms.size() / 2], last.steps, last.rhs_evaluations, last.delta_final);
  }

  // 2. Campaign throughput on all cores (no falsifier).
  an::CampaignOptions co;
  co.samples = samples;
  co.seed = 1;
  co.falsify = false;
  const an::CampaignResult r = an::RunCampaign(f, s, co);
  std::printf("campaign %s: %d samples on %d threads in %.3f s = %.0f simulations/s (hardware threads: %u)\n",
              file.c_str(), r.samples, r.threads, r.elapsed_s, r.sims_per_second,
              std::thread::hardware_concurrency());
  co.threads = 1;
  co.samples = std::max(1, samples / 4);
  const an::CampaignResult r1 = an::RunCampaign(f, s, co);
  std::printf("campaign %s: %d samples on 1 thread in %.3f s = %.0f simulations/s\n", file.c_str(), r1.samples,
              r1.elapsed_s, r1.sims_per_second);
  return 0;
}
