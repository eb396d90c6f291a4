// Cost of the certified d*_min (verify/min_distance.h) against the
// floating-point sweep (lib/geometry.h), n agents uniform in a cube in R³,
// with and without a pair 1e-300 apart. Medians over 5 repeats, one run.
// Usage: bench_min_distance [n_max=100000]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "lib/geometry.h"
#include "verify/min_distance.h"

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <typename F>
double Time(F&& f) {
  std::vector<double> t;
  for (int r = 0; r < 5; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return Median(t);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace bearing_cert;
  const int n_max = argc > 1 ? std::atoi(argv[1]) : 100000;
  std::printf("%8s %6s %12s %12s %8s   %s\n", "n", "pair", "float [s]", "certified [s]", "ratio", "enclosure");
  for (int n = 1000; n <= n_max; n *= 10) {
    for (bool tiny : {false, true}) {
      std::mt19937_64 rng(42);
      const double side = std::cbrt(static_cast<double>(n));
      std::uniform_real_distribution<double> u(0, side);
      VecX p(3 * n);
      for (auto& x : p) x = u(rng);
      if (tiny) {  // agent 1 at 1e-300 from agent 0, both near the origin
        p.head(6) << 0, 0, 0, 1e-300, 0, 0;
      }
      double fl = 0;
      Interval enc(0.0);
      const double tf = Time([&] { fl = MinDistance(3, p).distance; });
      const double tc = Time([&] { enc = EncloseMinDistance(3, p); });
      std::printf("%8d %6s %12.4f %12.4f %8.2f   [%.17g, %.17g] (float %.17g)\n", n, tiny ? "1e-300" : "none", tf, tc,
                  tc / tf, enc.lower(), enc.upper(), fl);
    }
  }
  return 0;
}
