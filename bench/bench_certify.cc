// Certificates: exact rigidity (modular rank) up to dn = 3000 and certified
// λ_{d+2} enclosures (verified Cholesky + Rayleigh quotient) up to 100 agents
// in R³. Medians over repeats.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench/random_formation.h"
#include "lib/spectrum.h"
#include "verify/enclosures.h"
#include "verify/exact_rigidity.h"

using namespace bearing_cert;

namespace {
double Seconds(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 3;
  std::printf("exact rigidity (random 3D formations, ~6 neighbours each)\n");
  std::printf("%8s %8s %10s %8s %10s\n", "n", "dn", "verdict", "rank", "seconds");
  for (int n : {100, 334, 1000}) {
    Formation f = bench::RandomFormation3D(n, 6, 7 + n);
    std::vector<double> t;
    RigidityCertificate c;
    for (int r = 0; r < (n >= 1000 ? 1 : repeats); ++r) {
      auto t0 = std::chrono::steady_clock::now();
      c = CertifyRigidity(f);
      t.push_back(Seconds(t0));
    }
    std::printf("%8d %8d %10s %8d %10.3f\n", n, 3 * n, ToString(c.verdict), c.rank_lower, Median(t));
  }
  std::printf("\ncertified lambda_d2 enclosures\n");
  std::printf("%8s %8s %14s %14s %12s %10s\n", "n", "dn", "lower", "upper", "rel_width", "seconds");
  for (int n : {8, 30, 100}) {
    Formation f = bench::RandomFormation3D(n, 6, 11 + n);
    const SpectrumResult s = ComputeSpectrum(f);
    std::vector<double> t;
    SpectralEnclosures e;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      e = EncloseSpectrum(f, s);
      t.push_back(Seconds(t0));
    }
    const double lo = e.lambda_d2.lower(), hi = e.lambda_d2.upper();
    std::printf("%8d %8d %14.10g %14.10g %12.2e %10.3f\n", n, 3 * n, lo, hi, (hi - lo) / lo, Median(t));
  }
  std::printf("(seconds: median of %d runs; enclosure time covers all six quantities of EncloseSpectrum)\n", repeats);
  return 0;
}
