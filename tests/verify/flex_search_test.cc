// Tests of verify/flex_search.h: exact flexes found by the sparse search
// (local candidates and floating-point null vectors rationalised on their
// support), the exact check rejecting wrong vectors, and rigid formations
// never refuted.
#include "verify/flex_search.h"

#include <random>

#include <catch2/catch.hpp>

#include "bench/random_formation.h"
#include "tests/support/exact.h"
#include "tests/support/fixtures.h"
#include "verify/exact_rigidity.h"

using namespace bearing_cert;
using bc_test::Edges;
using bc_test::Stack;

namespace {

// A random rigid 3D formation (about 6 neighbours per agent) plus agent n
// hanging on a single edge to agent 3.
Formation Dangling(int n) {
  Formation f = bench::RandomFormation3D(n, 6, 7);
  f.target.conservativeResize(f.target.size() + 3);
  for (int c = 0; c < 3; ++c) f.target[3 * n + c] = f.target[9 + c] + 0.3 + 0.1 * c;
  f.edges.push_back({3, n});
  return f;
}

// A generic rigid 2D body (complete graph on 8 agents) plus a two-agent chain
// a = 8, b = 9 hinged on agents 0 and 1: v_a ∥ e_0a, v_b − v_a ∥ e_ab,
// v_b ∥ e_1b leaves one flex, supported on {a, b}; neither agent has parallel edges.
Formation HingedChain2D() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3, 3);
  VecX p(20);
  for (int i = 0; i < 16; ++i) p[i] = u(rng);
  p.segment(16, 4) << 4.25, 1.5, 4.75, -0.625;
  std::vector<Edge> e = bc_test::CompleteGraph(8);
  e.push_back({0, 8});
  e.push_back({8, 9});
  e.push_back({1, 9});
  return bc_test::MakeFormation(2, p, e);
}

void RequireExactFlex(const Formation& f, const std::vector<std::string>& flex) {
  REQUIRE(flex.size() == static_cast<size_t>(f.d * f.n()));
  CHECK(CheckFlexExactly(f, flex).ok());
  CHECK(bc_test::ExactlyInKernel(f, flex));
  CHECK(bc_test::OutsideTrivialSpan(f, flex));
}

}  // namespace

TEST_CASE("a dangling agent is refuted with its edge direction as the exact flex", "[verify][rigidity][flex]") {
  const int n = 200;
  const Formation f = Dangling(n);
  SECTION("CertifyRigidity") {
    const RigidityCertificate c = CertifyRigidity(f);
    INFO(c.reason);
    REQUIRE(c.verdict == Verdict::kRefuted);
    CHECK(c.method == "exact rational flex");
    CHECK(c.rank_upper == c.expected_rank - 1);
    RequireExactFlex(f, c.flex);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) CHECK(c.flex[3 * i + k] == "0");
  }
  for (int dense_max : {0, 1000}) {
    SECTION("floating-point null vector only, " + std::string(dense_max ? "dense" : "sparse") + " eigensolver") {
      FlexSearchOptions o;
      o.local_candidates = false;
      o.dense_max_dim = dense_max;
      const FlexSearchResult r = SearchSparseFlex(f, o);
      INFO(r.reason);
      REQUIRE(r.found);
      CHECK(r.support == std::vector<int>{n});
      CHECK_THAT(r.source, Catch::Matchers::Contains("floating-point null vector"));
      RequireExactFlex(f, r.flex);
      // The flex is the edge direction: v_n × (p_n − p_3) = 0 exactly.
      std::vector<mpq_class> v(3), e(3);
      for (int k = 0; k < 3; ++k) {
        v[k] = mpq_class(r.flex[3 * n + k]);
        e[k] = mpq_class(f.target[3 * n + k]) - mpq_class(f.target[9 + k]);
      }
      CHECK(v[0] * e[1] - v[1] * e[0] == 0);
      CHECK(v[1] * e[2] - v[2] * e[1] == 0);
    }
  }
  SECTION("beyond the modular-rank limit") {
    RigidityOptions o;
    o.max_dim = 10;
    const RigidityCertificate c = CertifyRigidity(f, o);
    REQUIRE(c.verdict == Verdict::kRefuted);
    RequireExactFlex(f, c.flex);
  }
}

TEST_CASE("2D: the rectangle stretches, the hinged chain swings", "[verify][rigidity][flex]") {
  SECTION("a 4-cycle on a rectangle: v = (x_i, 0) is a flex") {
    const Formation f =
        bc_test::MakeFormation(2, Stack({{0, 0}, {2, 0}, {2, 1}, {0, 1}}), Edges({{0, 1}, {1, 2}, {2, 3}, {3, 0}}));
    CHECK(CheckFlexExactly(f, {"0", "0", "2", "0", "2", "0", "0", "0"}).ok());
    FlexSearchOptions o;
    o.local_candidates = false;
    const FlexSearchResult r = SearchSparseFlex(f, o);
    INFO(r.reason);
    REQUIRE(r.found);
    RequireExactFlex(f, r.flex);
  }
  SECTION("a two-agent chain on a rigid body: support {8, 9}") {
    const Formation f = HingedChain2D();
    FlexSearchOptions o;
    o.local_candidates = false;
    for (int dense_max : {0, 600}) {
      o.dense_max_dim = dense_max;
      const FlexSearchResult r = SearchSparseFlex(f, o);
      INFO(r.reason);
      REQUIRE(r.found);
      CHECK(r.support == std::vector<int>{8, 9});
      RequireExactFlex(f, r.flex);
    }
    const RigidityCertificate c = CertifyRigidity(f);
    REQUIRE(c.verdict == Verdict::kRefuted);
    RequireExactFlex(f, c.flex);
  }
}

TEST_CASE("the exact check rejects wrong vectors", "[verify][rigidity][flex]") {
  const Formation f = Dangling(60);
  const RigidityCertificate c = CertifyRigidity(f);
  REQUIRE(c.verdict == Verdict::kRefuted);
  REQUIRE(CheckFlexExactly(f, c.flex).ok());
  const size_t q = 3 * 60;  // the dangling agent's x coordinate
  SECTION("one entry perturbed by 2^-60") {
    std::vector<std::string> w = c.flex;
    w[q] = mpq_class(mpq_class(w[q]) + mpq_class(1, mpz_class(1) << 60)).get_str();
    const ExactFlexCheck k = CheckFlexExactly(f, w);
    CHECK(k.parsed);
    CHECK(!k.in_kernel);
    CHECK(!k.ok());
  }
  SECTION("a nonzero entry on a rigid agent") {
    std::vector<std::string> w = c.flex;
    w[0] = "1/3";
    CHECK(!CheckFlexExactly(f, w).in_kernel);
  }
  SECTION("trivial motions are in the kernel but not flexes") {
    std::vector<std::string> p(static_cast<size_t>(3 * f.n())), t(p.size(), "0");
    for (size_t k = 0; k < p.size(); ++k) p[k] = mpq_class(f.target[static_cast<Eigen::Index>(k)]).get_str();
    for (size_t k = 1; k < t.size(); k += 3) t[k] = "-7/2";
    for (const auto& w : {p, t}) {
      const ExactFlexCheck k = CheckFlexExactly(f, w);
      CHECK(k.in_kernel);
      CHECK(!k.outside_trivial);
      CHECK(!k.ok());
    }
    // The flex plus a translation is still a flex.
    std::vector<std::string> s = c.flex;
    for (size_t k = 1; k < s.size(); k += 3) s[k] = mpq_class(mpq_class(s[k]) - mpq_class(7, 2)).get_str();
    CHECK(CheckFlexExactly(f, s).ok());
  }
  SECTION("malformed input") {
    CHECK(!CheckFlexExactly(f, {"1"}).parsed);
    std::vector<std::string> w = c.flex;
    w[q] = "one half";
    CHECK(!CheckFlexExactly(f, w).parsed);
  }
}

TEST_CASE("rigid formations are never refuted by the sparse search", "[verify][rigidity][flex]") {
  for (const Formation& f :
       {bench::RandomFormation3D(300, 6, 11), bc_test::Example("cube.json"), bc_test::Example("six_robots.json")}) {
    FlexSearchOptions o;
    for (int dense_max : {0, 600}) {
      o.dense_max_dim = dense_max;
      const FlexSearchResult r = SearchSparseFlex(f, o);
      INFO(r.reason);
      CHECK(!r.found);
      CHECK(r.flex.empty());
      CHECK(!r.reason.empty());
    }
  }
  // Beyond the modular-rank limit: inconclusive at once, with both reasons.
  RigidityOptions o;
  o.max_dim = 100;
  const RigidityCertificate c = CertifyRigidity(bench::RandomFormation3D(300, 6, 11), o);
  CHECK(c.verdict == Verdict::kInconclusive);
  CHECK_THAT(c.reason, Catch::Matchers::Contains("exceeds the exact-rigidity limit of 100"));
  CHECK_THAT(c.reason, Catch::Matchers::Contains("no floating-point null vector"));
  CHECK(c.flex.empty());
}
