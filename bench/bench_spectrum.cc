// λ_{d+2}(B*) of random 3D formations with ~6 neighbours per agent: the sparse
// path (CHOLMOD + deflated shift-invert Lanczos) against the dense solver
// where the dense one finishes in reasonable time. Medians over repeats.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "bench/random_formation.h"
#include "lib/spectrum.h"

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
  const int max_n = argc > 1 ? std::atoi(argv[1]) : 10000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const int dense_max = argc > 3 ? std::atoi(argv[3]) : 3000;  // largest dn for the dense solver
  std::printf("%8s %8s %8s %14s %12s %12s %14s %12s\n", "n", "dn", "edges", "lambda_d2", "sparse_s", "dense_s",
              "|sparse-dense|", "residual");
  for (int n : {100, 1000, 10000, 20000}) {
    if (n > max_n) break;
    Formation f = bench::RandomFormation3D(n, 6, 42 + n);
    std::vector<double> ts, td;
    SpectrumResult sparse, dense;
    SpectrumOptions so;
    so.path = SpectrumOptions::Path::kSparse;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      sparse.lambda_d2 = ComputeLambdaD2(f, so);
      ts.push_back(Seconds(t0));
    }
    const bool run_dense = 3 * n <= dense_max;
    if (run_dense) {
      SpectrumOptions dopt;
      dopt.path = SpectrumOptions::Path::kDense;
      for (int r = 0; r < (n >= 1000 ? 1 : repeats); ++r) {
        auto t0 = std::chrono::steady_clock::now();
        dense.lambda_d2 = ComputeLambdaD2(f, dopt);
        td.push_back(Seconds(t0));
      }
    }
    char dense_s[32] = "(skipped)", diff[32] = "-";
    if (run_dense) {
      std::snprintf(dense_s, sizeof dense_s, "%.3f", Median(td));
      std::snprintf(diff, sizeof diff, "%.2e", std::abs(sparse.lambda_d2.value - dense.lambda_d2.value));
    }
    std::printf("%8d %8d %8d %14.8g %12.3f %12s %14s %12.2e%s\n", n, 3 * n, f.m(), sparse.lambda_d2.value, Median(ts),
                dense_s, diff, sparse.lambda_d2.residual, sparse.lambda_d2.ok ? "" : "  NOT OK");
  }
  std::printf("(times: median of %d runs of ComputeLambdaD2, including assembly and factorisation; dense solver up to dn = %d)\n",
              repeats, dense_max);
  return 0;
}
