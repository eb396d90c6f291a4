// Certificates: exact rigidity (modular rank) up to dn = 3000 and certified
// λ_{d+2} enclosures (verified Cholesky + Rayleigh quotient) up to 100 agents
// in R³ (Google Benchmark, medians).
//   bench_certify [REPEATS=3] [--benchmark_...]
// Rigidity runs once for n >= 1000; the enclosure time covers all six
// quantities of EncloseSpectrum. Labels hold the verdict and rank, or the
// enclosure of λ_{d+2} and its relative width.
#include <cstdio>
#include <string>

#include "bench/bench_util.h"
#include "bench/random_formation.h"
#include "lib/spectrum.h"
#include "verify/enclosures.h"
#include "verify/exact_rigidity.h"

using namespace bearing_cert;

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const int repeats = bench::IntArg(argc, argv, 1, 3);
  for (int n : {100, 334, 1000}) {
    const Formation f = bench::RandomFormation3D(n, 6, 7 + n);
    bench::Add(
        "exact_rigidity/n=" + std::to_string(n) + "/dn=" + std::to_string(3 * n), n >= 1000 ? 1 : repeats,
        [f] { return CertifyRigidity(f); },
        [](const RigidityCertificate& c, benchmark::State&) {
          return std::string(ToString(c.verdict)) + ", rank >= " + std::to_string(c.rank_lower);
        });
  }
  for (int n : {8, 30, 100}) {
    const Formation f = bench::RandomFormation3D(n, 6, 11 + n);
    const SpectrumResult s = ComputeSpectrum(f);
    bench::Add(
        "lambda_d2_enclosure/n=" + std::to_string(n) + "/dn=" + std::to_string(3 * n), repeats,
        [f, s] { return EncloseSpectrum(f, s); },
        [](const SpectralEnclosures& e, benchmark::State&) {
          const double lo = e.lambda_d2.lower(), hi = e.lambda_d2.upper();
          char label[96];
          std::snprintf(label, sizeof label, "[%.10g, %.10g], relative width %.2e", lo, hi, (hi - lo) / lo);
          return std::string(label);
        });
  }
  return bench::RunAll();
}
