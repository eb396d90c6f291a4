// Tests of verify/enclosures.h: every enclosure contains the 50-digit value;
// λ_{d+2} enclosures are at most 1e-8 relative width where well conditioned;
// traps (tiny eigenvalues, non-rigid, huge/tiny scales, a wrong estimate).
#include "verify/enclosures.h"

#include <chrono>
#include <cstdlib>
#include <set>
#include <random>

#include <catch2/catch.hpp>

#include "tests/support/fixtures.h"
#include "tests/support/high_precision.h"

using namespace bearing_cert;
using bc_test::Big;
using bc_test::Stack;

namespace {

// x ∈ [lower, upper] for the 50-digit value x (endpoints are exact doubles),
// allowing the recomputation's own error, about 1e-46·‖A‖ (we allow 1e-40·‖A‖).
bool Encloses(const Enclosure& e, const Big& x, const Big& norm) {
  const Big slack = Big("1e-40") * norm;
  return Big(e.lower()) - slack <= x && x <= Big(e.upper()) + slack;
}

void CheckAll(const Formation& f, const SpectralEnclosures& e, const bc_test::HpSpectrum& hp) {
  INFO("lambda_d2 [" << e.lambda_d2.lower() << ", " << e.lambda_d2.upper() << "] hp " << bc_test::Str(hp.lambda_d2)
                     << "; " << e.lambda_d2.method);
  CHECK(Encloses(e.lambda_d2, hp.lambda_d2, hp.B_norm));
  INFO("lambda_w [" << e.lambda_w.lower() << ", " << e.lambda_w.upper() << "] hp " << bc_test::Str(hp.lambda_w));
  CHECK(Encloses(e.lambda_w, hp.lambda_w, hp.Bw_norm));
  INFO("B_norm [" << e.B_norm.lower() << ", " << e.B_norm.upper() << "] hp " << bc_test::Str(hp.B_norm));
  CHECK(Encloses(e.B_norm, hp.B_norm, hp.B_norm));
  INFO("H_norm2 [" << e.H_norm2.lower() << ", " << e.H_norm2.upper() << "] hp " << bc_test::Str(hp.H_norm2));
  CHECK(Encloses(e.H_norm2, hp.H_norm2, hp.H_norm2));
  CHECK(e.has_ff == f.leader_follower());
  if (e.has_ff) {
    INFO("lambda_ff [" << e.lambda_ff.lower() << ", " << e.lambda_ff.upper() << "] hp " << bc_test::Str(hp.lambda_ff));
    CHECK(Encloses(e.lambda_ff, hp.lambda_ff, hp.B_norm));
    CHECK(Encloses(e.lambda_w_ff, hp.lambda_w_ff, hp.Bw_norm));
  }
}

SpectralEnclosures Enclose(const Formation& f) { return EncloseSpectrum(f, ComputeSpectrum(f)); }

// A well-conditioned random 3D formation: uniform integer points in a cube,
// each agent joined to its 6 nearest neighbours and to a few random agents.
Formation RandomWellConditioned3D(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> coord(-100, 100);
  VecX p(3 * n);
  for (int i = 0; i < 3 * n; ++i) p[i] = coord(rng);
  std::set<std::pair<int, int>> es;
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<double, int>> dist;
    for (int j = 0; j < n; ++j)
      if (j != i) dist.push_back({(p.segment(3 * i, 3) - p.segment(3 * j, 3)).norm(), j});
    std::sort(dist.begin(), dist.end());
    for (int k = 0; k < 6; ++k) es.insert({std::min(i, dist[k].second), std::max(i, dist[k].second)});
    std::uniform_int_distribution<int> any(0, n - 1);
    const int j = any(rng);
    if (j != i) es.insert({std::min(i, j), std::max(i, j)});
  }
  std::vector<Edge> edges;
  for (auto [i, j] : es) edges.push_back({i, j});
  return bc_test::MakeFormation(3, p, edges);
}

}  // namespace

TEST_CASE("cube: all six enclosures contain the 50-digit values, λ_{d+2} within 1e-8", "[verify][enclosures]") {
  const Formation f = bc_test::Example("cube.json");
  const SpectralEnclosures e = Enclose(f);
  CheckAll(f, e, bc_test::ComputeHpSpectrum(f));
  CHECK(e.lambda_d2.tight);
  CHECK(RelativeWidth(e.lambda_d2.range) <= 1e-8);
  CHECK(RelativeWidth(e.lambda_w.range) <= 1e-8);
  CHECK(RelativeWidth(e.B_norm.range) <= 1e-8);
  CHECK(RelativeWidth(e.H_norm2.range) <= 1e-8);
}

TEST_CASE("six robots: follower-block enclosures contain the 50-digit values", "[verify][enclosures]") {
  const Formation f = bc_test::Example("six_robots.json");
  const SpectralEnclosures e = Enclose(f);
  CheckAll(f, e, bc_test::ComputeHpSpectrum(f));
  CHECK(e.lambda_ff.tight);
  CHECK(RelativeWidth(e.lambda_ff.range) <= 1e-8);
  CHECK(RelativeWidth(e.lambda_w_ff.range) <= 1e-8);
}

TEST_CASE("non-rigid box: λ_{d+2} = 0 is enclosed, never a positive lower bound", "[verify][enclosures]") {
  const Formation f = bc_test::Example("box_not_rigid.json");
  const SpectralEnclosures e = Enclose(f);
  CHECK(e.lambda_d2.lower() <= 0.0);
  CHECK(e.lambda_d2.upper() >= 0.0);
  CHECK_FALSE(e.lambda_d2.tight);
  CheckAll(f, e, bc_test::ComputeHpSpectrum(f));
}

TEST_CASE("trap: triangle of height 1e-7, λ_{d+2} near 1e-14", "[verify][enclosures][trap]") {
  const Formation f = bc_test::MakeFormation(2, Stack({{0, 0}, {1, 0}, {0.5, 1e-7}}), bc_test::CompleteGraph(3));
  const bc_test::HpSpectrum hp = bc_test::ComputeHpSpectrum(f);
  CHECK(hp.lambda_d2 > Big("1e-15"));
  CHECK(hp.lambda_d2 < Big("1e-13"));
  const SpectralEnclosures e = Enclose(f);
  CheckAll(f, e, hp);
  CHECK(e.lambda_d2.lower() >= 0.0);
}

TEST_CASE("trap: collinear formation, enclosure contains 0", "[verify][enclosures][trap]") {
  const Formation f = bc_test::MakeFormation(2, Stack({{0, 1}, {1, 3}, {3, 7}, {-2, -3}}), bc_test::CompleteGraph(4));
  const SpectralEnclosures e = Enclose(f);
  CheckAll(f, e, bc_test::ComputeHpSpectrum(f));
  CHECK(e.lambda_d2.lower() <= 0.0);
}

TEST_CASE("huge and tiny coordinate scales", "[verify][enclosures][scale]") {
  for (double s : {1e6, 1e-6, 3.0e5, 7e-7}) {
    for (const char* name : {"cube.json", "six_robots.json"}) {
      Formation f = bc_test::Example(name);
      f.target *= s;
      INFO(name << " scaled by " << s);
      const SpectralEnclosures e = Enclose(f);
      const bc_test::HpSpectrum hp = bc_test::ComputeHpSpectrum(f);
      CheckAll(f, e, hp);
      // λ_{d+2}(B) is scale invariant; B_w scales as 1/s.
      CHECK(RelativeWidth(e.lambda_d2.range) <= 1e-8);
      CHECK(RelativeWidth(e.lambda_w.range) <= 1e-8);
      const Formation g = bc_test::Example(name);
      const bc_test::HpSpectrum hp1 = bc_test::ComputeHpSpectrum(g);
      CHECK(bc_test::RelClose(bc_test::ToDouble(hp.lambda_d2), hp1.lambda_d2, 1e-13));
      CHECK(bc_test::RelClose(bc_test::ToDouble(hp.lambda_w * s), hp1.lambda_w, 1e-13));
    }
  }
}

TEST_CASE("a wrong floating-point estimate gives a wider but sound enclosure", "[verify][enclosures]") {
  const Formation f = bc_test::Example("six_robots.json");
  const bc_test::HpSpectrum hp = bc_test::ComputeHpSpectrum(f);
  const SpectrumResult good = ComputeSpectrum(f);
  std::mt19937 rng(1);
  std::normal_distribution<double> nd;
  for (double factor : {0.5, 1.5, 10.0, 1e-3}) {
    SpectrumResult bad = good;
    for (EigenEstimate* e :
         {&bad.lambda_d2, &bad.lambda_w, &bad.lambda_ff, &bad.lambda_w_ff, &bad.B_norm, &bad.H_norm2}) {
      e->value *= factor;
      for (Eigen::Index i = 0; i < e->vector.size(); ++i) e->vector[i] += 0.3 * nd(rng);
    }
    INFO("factor " << factor);
    CheckAll(f, EncloseSpectrum(f, bad), hp);
  }
  SpectrumResult empty = good;
  for (EigenEstimate* e :
       {&empty.lambda_d2, &empty.lambda_w, &empty.lambda_ff, &empty.lambda_w_ff, &empty.B_norm, &empty.H_norm2}) {
    e->vector.resize(0);
    e->value = 0;
  }
  CheckAll(f, EncloseSpectrum(f, empty), hp);
}

TEST_CASE("above the dense limit the sparse inertia path proves λ_{d+2}(K8 cube) = 4", "[verify][enclosures]") {
  const Formation f = bc_test::Example("cube.json");
  EnclosureOptions o;
  o.max_dense_dim = 10;
  const SpectralEnclosures e = EncloseSpectrum(f, ComputeSpectrum(f), o);
  CheckAll(f, e, bc_test::ComputeHpSpectrum(f));
  INFO(e.lambda_d2.method);
  CHECK(e.lambda_d2.tight);
  CHECK(e.lambda_d2.lower() <= 4.0);
  CHECK(4.0 <= e.lambda_d2.upper());
  CHECK(RelativeWidth(e.lambda_d2.range) <= 1e-6);
  CHECK(e.lambda_d2.method.find("LDL^T inertia") != std::string::npos);
}

TEST_CASE("random well-conditioned 3D formations: contained, ≤ 1e-8 wide up to n = 100", "[verify][enclosures]") {
  struct Case {
    int n;
    unsigned seed;
    bool hp;
  };
  for (const Case& c : {Case{12, 1, true}, Case{20, 2, true}, Case{50, 3, false}, Case{100, 4, false}}) {
    const Formation f = RandomWellConditioned3D(c.n, c.seed);
    const SpectrumResult s = ComputeSpectrum(f);
    REQUIRE(s.ok);
    const auto t0 = std::chrono::steady_clock::now();
    const SpectralEnclosures e = EncloseSpectrum(f, s);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO("n = " << c.n << ": lambda_d2 [" << e.lambda_d2.lower() << ", " << e.lambda_d2.upper() << "], " << secs
                << " s");
    if (std::getenv("BC_TEST_TIMING"))  // observed, never asserted
      WARN("EncloseSpectrum n = " << c.n << " (dn = " << 3 * c.n << "): " << secs << " s, lambda_d2 rel width "
                                  << RelativeWidth(e.lambda_d2.range));
    REQUIRE(s.lambda_d2.value > 1e-3 * s.B_norm.value);  // well conditioned indeed
    CHECK(e.lambda_d2.tight);
    CHECK(RelativeWidth(e.lambda_d2.range) <= 1e-8);
    CHECK(e.lambda_d2.lower() <= s.lambda_d2.value);
    CHECK(s.lambda_d2.value <= e.lambda_d2.upper());
    if (c.hp) CheckAll(f, e, bc_test::ComputeHpSpectrum(f));
  }
}
