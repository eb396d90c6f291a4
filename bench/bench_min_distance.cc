// Cost of the certified d*_min (verify/min_distance.h) against the
// floating-point sweep (lib/geometry.h), n agents uniform in a cube in R³,
// with and without a pair 1e-300 apart, and a 40 x 40 x 40 lattice (64 000
// agents, spacing 0.1: the sweep's worst case, O(n^{5/3}); the grid's O(n))
// (Google Benchmark, medians of 5).
// Usage: bench_min_distance [N_MAX=100000] [--benchmark_...]
// The certified line's label holds the enclosure and the floating-point value.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "bench/bench_util.h"
#include "lib/geometry.h"
#include "verify/min_distance.h"

using namespace bearing_cert;

namespace {

// n agents uniform in a cube of side n^{1/3}; `tiny`: agent 1 at 1e-300 from agent 0.
VecX Positions(int n, bool tiny) {
  std::mt19937_64 rng(42);
  const double side = std::cbrt(static_cast<double>(n));
  std::uniform_real_distribution<double> u(0, side);
  VecX p(3 * n);
  for (auto& x : p) x = u(rng);
  if (tiny) p.head(6) << 0, 0, 0, 1e-300, 0, 0;
  return p;
}

// A k x k x k lattice of spacing 0.1.
VecX Lattice(int k) {
  VecX p(3 * k * k * k);
  int q = 0;
  for (int x = 0; x < k; ++x)
    for (int y = 0; y < k; ++y)
      for (int z = 0; z < k; ++z) {
        p[q++] = 0.1 * x;
        p[q++] = 0.1 * y;
        p[q++] = 0.1 * z;
      }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const int n_max = bench::IntArg(argc, argv, 1, 100000);
  for (int n = 1000; n <= n_max; n *= 10) {
    for (bool tiny : {false, true}) {
      const VecX p = Positions(n, tiny);
      const std::string size = "/n=" + std::to_string(n) + (tiny ? "/pair=1e-300" : "/pair=none");
      bench::Add(
          "min_distance/float" + size, 5, [p] { return MinDistance(3, p).distance; },
          [](double, benchmark::State&) { return std::string(); });
      bench::Add(
          "min_distance/certified" + size, 5, [p] { return EncloseMinDistance(3, p); },
          [p](const Interval& enc, benchmark::State&) {
            char label[128];
            std::snprintf(label, sizeof label, "[%.17g, %.17g] (float %.17g)", enc.lower(), enc.upper(),
                          MinDistance(3, p).distance);
            return std::string(label);
          });
    }
  }
  const VecX lattice = Lattice(40);
  bench::Add(
      "min_distance/certified/lattice=40^3", 5, [lattice] { return EncloseMinDistance(3, lattice); },
      [](const Interval& enc, benchmark::State&) {
        char label[96];
        std::snprintf(label, sizeof label, "[%.17g, %.17g]", enc.lower(), enc.upper());
        return std::string(label);
      });
  return bench::RunAll();
}
