// λ_{d+2}(B*) of random 3D formations with ~6 neighbours per agent: the sparse
// path (CHOLMOD + deflated shift-invert Lanczos) against the dense solver
// where the dense one finishes in reasonable time (Google Benchmark, medians).
//   bench_spectrum [MAX_N=10000] [REPEATS=3] [DENSE_MAX_DN=3000] [--benchmark_...]
// Each run is one ComputeLambdaD2 call, assembly and factorisation included;
// the dense solver runs once for n >= 1000. The label holds λ_{d+2}, its
// residual and, on the dense line, |sparse - dense|.
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "bench/bench_util.h"
#include "bench/random_formation.h"
#include "lib/spectrum.h"

using namespace bearing_cert;

namespace {

const Formation& Cached(int n) {
  static std::map<int, Formation> formations;
  auto it = formations.find(n);
  if (it == formations.end()) it = formations.emplace(n, bench::RandomFormation3D(n, 6, 42 + n)).first;
  return it->second;
}

EigenEstimate LambdaD2(int n, SpectrumOptions::Path path) {
  SpectrumOptions o;
  o.path = path;
  return ComputeLambdaD2(Cached(n), o);
}

std::string Label(const EigenEstimate& e) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "lambda_d2 %.8g, residual %.2e%s", e.value, e.residual, e.ok ? "" : "  NOT OK");
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const int max_n = bench::IntArg(argc, argv, 1, 10000);
  const int repeats = bench::IntArg(argc, argv, 2, 3);
  const int dense_max = bench::IntArg(argc, argv, 3, 3000);  // largest dn for the dense solver
  static std::map<int, double> sparse_value;
  for (int n : {100, 1000, 10000, 20000}) {
    if (n > max_n) break;
    Cached(n);  // built before any timing
    const std::string size = "/n=" + std::to_string(n) + "/dn=" + std::to_string(3 * n);
    bench::Add(
        "lambda_d2/sparse" + size, repeats, [n] { return LambdaD2(n, SpectrumOptions::Path::kSparse); },
        [n](const EigenEstimate& e, benchmark::State&) {
          sparse_value[n] = e.value;
          return std::to_string(Cached(n).m()) + " edges, " + Label(e);
        });
    if (3 * n <= dense_max)
      bench::Add(
          "lambda_d2/dense" + size, n >= 1000 ? 1 : repeats, [n] { return LambdaD2(n, SpectrumOptions::Path::kDense); },
          [n](const EigenEstimate& e, benchmark::State&) {
            if (!sparse_value.count(n)) sparse_value[n] = LambdaD2(n, SpectrumOptions::Path::kSparse).value;
            char diff[48];
            std::snprintf(diff, sizeof diff, ", |sparse-dense| %.2e", std::abs(sparse_value[n] - e.value));
            return Label(e) + diff;
          });
  }
  return bench::RunAll();
}
