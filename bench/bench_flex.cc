// Refuting rigidity with an exact flex at scale (issue 10, item 2): random 3D
// formations with about 6 neighbours per agent plus one agent hanging on a
// single edge (Google Benchmark, medians).
//   bench_flex [MAX_N=100000] [REPEATS=1] [--benchmark_...]
// Lines: CertifyRigidity as `check` runs it; the sparse search with the local
// candidates off (the floating-point null vector, rationalised and checked
// exactly); CertifyRigidity on the rigid formation without the dangling agent
// (no flex: must end quickly). With BC_FLEX_JSON_DIR set, each dangling
// formation is also written there as dangling_N.json for `bearing-cert check`.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include "bench/bench_util.h"
#include "bench/random_formation.h"
#include "lib/formation_io.h"
#include "verify/exact_rigidity.h"
#include "verify/flex_search.h"

using namespace bearing_cert;

namespace {

const Formation& Rigid(int n) {
  static std::map<int, Formation> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, bench::RandomFormation3D(n, 6, 42 + n)).first;
  return it->second;
}

// Rigid(n) plus agent n, joined to agent 0 by one edge.
const Formation& Dangling(int n) {
  static std::map<int, Formation> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    Formation f = Rigid(n);
    f.name = "dangling-" + std::to_string(n);
    f.target.conservativeResize(f.target.size() + 3);
    for (int c = 0; c < 3; ++c) f.target[3 * n + c] = f.target[c] + 0.375 + 0.25 * c;
    f.edges.push_back({0, n});
    it = cache.emplace(n, std::move(f)).first;
  }
  return it->second;
}

std::string Describe(const RigidityCertificate& c) {
  return std::string(ToString(c.verdict)) + " (" + c.method + "): " + c.reason.substr(0, 160);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const int max_n = bench::IntArg(argc, argv, 1, 100000);
  const int repeats = bench::IntArg(argc, argv, 2, 1);
  const char* json_dir = std::getenv("BC_FLEX_JSON_DIR");
  for (int n : {1000, 10000, 100000}) {
    if (n > max_n) break;
    Dangling(n);  // built before any timing
    if (json_dir)
      std::ofstream(std::string(json_dir) + "/dangling_" + std::to_string(n) + ".json") << FormationToJson(Dangling(n));
    const std::string size = "/n=" + std::to_string(n + 1);
    bench::Add(
        "certify_rigidity/dangling" + size, repeats, [n] { return CertifyRigidity(Dangling(n)); },
        [](const RigidityCertificate& c, benchmark::State&) { return Describe(c); });
    bench::Add(
        "sparse_flex/float_only/dangling" + size, repeats,
        [n] {
          FlexSearchOptions o;
          o.local_candidates = false;
          return SearchSparseFlex(Dangling(n), o);
        },
        [](const FlexSearchResult& r, benchmark::State&) {
          char t[96];
          std::snprintf(t, sizeof t, "factor %.2f s, inverse iteration %.2f s; ", r.factor_seconds, r.solve_seconds);
          return t + std::string(r.found ? "flex on agents " + r.support_summary + " from " + r.source
                                         : "no flex: " + r.reason);
        });
    bench::Add(
        "certify_rigidity/rigid" + size, repeats, [n] { return CertifyRigidity(Rigid(n)); },
        [](const RigidityCertificate& c, benchmark::State&) { return Describe(c); });
  }
  return bench::RunAll();
}
