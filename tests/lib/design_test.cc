// Tests of lib/design.h: every design scalar against an independent 50-digit
// recomputation (issue 2 "Done when": 1e-9 relative, both modes, both
// dimensions), and the supremum of the peak profile.
#include "lib/design.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "lib/errors.h"
#include "tests/support/fixtures.h"
#include "tests/support/high_precision.h"

using namespace bearing_cert;
using bc_test::Big;
using bc_test::RelClose;
using bc_test::Stack;

namespace {

const ConditionEstimate& Find(const DesignResult& r, const std::string& name) {
  for (const auto& c : r.conditions)
    if (c.name == name) return c;
  FAIL("no condition " << name);
  return r.conditions.front();
}

// Four well-conditioned problems: (2D, 3D) × (leaderless, leader-follower).
Formation Planar5() {
  Formation f =
      bc_test::MakeFormation(2, Stack({{0, 0}, {4, 0}, {5, 3}, {2, 5}, {-1, 3}}),
                             bc_test::Edges({{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 0}, {0, 2}, {1, 3}, {2, 4}}));
  VecX p0 = f.target + Stack({{0.25, -0.125}, {-0.125, 0.25}, {0.0625, 0.125}, {-0.25, 0}, {0.125, -0.0625}});
  bc_test::SetProblem(&f, p0, 0.5, 3, 2, 10, 0.2);
  return f;
}

Formation CubeLeaders() {
  Formation f = bc_test::CubeK8();
  f.leaders = {0, 7};
  VecX p0 = f.target;
  for (int i = 1; i < 7; ++i) p0.segment(i * 3, 3) += Stack({{0.0625 * i, -0.03125 * i, 0.046875}});
  bc_test::SetProblem(&f, p0, 0.2, 5, 5, 4, 0.5, 4.5);
  return f;
}

void CrossCheck(const Formation& f) {
  const SpectrumResult s = ComputeSpectrum(f);
  REQUIRE(s.ok);
  const DesignResult r = ComputeDesign(f, s);
  const bc_test::HpSpectrum hps = bc_test::ComputeHpSpectrum(f);
  const bc_test::HpConditions hp = bc_test::ComputeHpConditions(f, hps, bc_test::ToBig(*f.initial));
  const double tol = 1e-9;
  CHECK(r.leader_follower == f.leader_follower());
  CHECK(RelClose(r.scalars.dmin, hp.dmin, 1e-15));
  CHECK(RelClose(r.scalars.s_star, hp.s_star, 1e-15));
  CHECK(RelClose(r.scalars.delta0, hp.delta0, 1e-14));
  CHECK(RelClose(r.scalars.lambda, hp.lambda, tol));
  CHECK(RelClose(r.scalars.lambda_w, hp.lambda_w, tol));
  CHECK(RelClose(r.scalars.H2, hp.H2, tol));
  CHECK(RelClose(r.scalars.B_norm, hp.B_norm, tol));
  INFO("b_min = " << r.b_min << " (hp " << bc_test::Str(f.leader_follower() ? hp.b_min20 : hp.b_min9) << ")");
  CHECK(RelClose(r.b_min, f.leader_follower() ? hp.b_min20 : hp.b_min9, tol));
  CHECK(RelClose(r.gamma_max, hp.gamma_max, tol));
  CHECK(RelClose(r.K, hp.K, tol));
  CHECK(RelClose(r.alpha, hp.alpha, tol));
  CHECK(RelClose(r.beta, hp.beta, tol));
  CHECK(RelClose(r.b_sharp_bounded, hp.b_sharp_bounded, tol));
  CHECK(RelClose(r.b_sharp_c1, hp.b_sharp_c1, tol));
  const Big peak = bc_test::HpPeakInputBound(hp);
  if (boost::multiprecision::isinf(peak)) {
    CHECK(!r.peak_input_bound);
  } else {
    REQUIRE(r.peak_input_bound);
    CHECK(RelClose(*r.peak_input_bound, peak, tol));
  }
  const auto& c7 = Find(r, "collision_7");
  CHECK(RelClose(c7.lhs, hp.delta0, tol));
  CHECK(RelClose(c7.rhs, hp.bound7, tol));
  if (f.leader_follower()) {
    const auto& g = Find(r, "gain_20");
    CHECK(RelClose(g.lhs, hp.lhs20, tol));
    CHECK(RelClose(g.rhs, hp.rhs20, tol));
    CHECK(g.holds == (hp.lhs20 > hp.rhs20));
  } else {
    const auto& g = Find(r, "gain_9");
    CHECK(RelClose(g.lhs, hp.lhs9, tol));
    CHECK(RelClose(g.rhs, hp.rhs9, tol));
    CHECK(g.holds == (hp.lhs9 > hp.rhs9));
    CHECK(RelClose(Find(r, "scale").lhs, hp.scale0, 1e-14));
    CHECK(RelClose(Find(r, "not_reflected").lhs, hp.reflect_norm, 1e-12));
    CHECK(std::abs(Find(r, "centroid").lhs - bc_test::ToDouble(hp.centroid_error)) <= 1e-15 * hp.s_star);
  }
}

}  // namespace

TEST_CASE("design agrees with a 50-digit recomputation to 1e-9", "[lib][design][crosscheck]") {
  SECTION("3D leaderless: the bundled cube") { CrossCheck(bc_test::Example("cube.json")); }
  SECTION("2D leader-follower: the bundled six robots (schedule (23))") {
    CrossCheck(bc_test::Example("six_robots.json"));
  }
  SECTION("2D leaderless pentagon") { CrossCheck(Planar5()); }
  SECTION("3D leader-follower cube with T_bar") { CrossCheck(CubeLeaders()); }
  SECTION("3D leaderless cube with schedule (23)") {
    Formation f = bc_test::Example("cube.json");
    f.gains.T_bar = 4.2;
    CrossCheck(f);
  }
  SECTION("2D leaderless with hβ̄ < 1 and schedule (3): no finite peak bound") {
    Formation f = Planar5();
    f.gains.b = 0.01;
    CrossCheck(f);
  }
}

TEST_CASE("the cube's paper gains meet (7) and (9)", "[lib][design]") {
  const Formation f = bc_test::Example("cube.json");
  const DesignResult r = ComputeDesign(f, ComputeSpectrum(f));
  CHECK(Find(r, "collision_7").holds);
  CHECK(Find(r, "gain_9").holds);
  CHECK(r.b_min < 5);
  CHECK(r.gamma_max > 0.5);
  // The file's start has the target's centroid and scale exactly (it says so).
  CHECK(Find(r, "centroid").holds);
  CHECK(Find(r, "scale").holds);
  CHECK(Find(r, "not_reflected").holds);
  // Sharp thresholds are below the paper's sufficient b_min (docs/theory.md §4).
  CHECK(r.b_sharp_bounded < r.b_sharp_c1);
  CHECK(r.b_sharp_c1 == Approx(2 * r.b_sharp_bounded));
}

TEST_CASE("a point-reflected start fails not_reflected", "[lib][design]") {
  Formation f = bc_test::Example("cube.json");
  // 2p̄* − p* with p̄* = 0: δ(t0) = −2r* exactly.
  f.initial = -f.target;
  const DesignResult r = ComputeDesign(f, ComputeSpectrum(f));
  CHECK_FALSE(Find(r, "not_reflected").holds);
  CHECK(Find(r, "not_reflected").lhs == 0.0);
  // sin²θ = 0 for δ ∥ −r*: b_min of (9) is infinite.
  CHECK(r.scalars.sin2 == 0.0);
  CHECK_FALSE(Find(r, "gain_9").holds);
}

TEST_CASE("design names what is missing", "[lib][design]") {
  Formation f = bc_test::CubeK8();
  const SpectrumResult s = ComputeSpectrum(f);
  CHECK_THROWS_AS(ComputeDesign(f, s), InputError);
  f.gains.a = 1;
  f.gains.b = 1;
  f.gains.h = 1;
  f.gains.T = 1;
  CHECK_THROWS_WITH(ComputeDesign(f, s), Catch::Matchers::Contains("gamma"));
  f.gamma = 0.1;
  CHECK_THROWS_WITH(ComputeDesign(f, s), Catch::Matchers::Contains("initial"));
}

TEST_CASE("PeakProfileSup is the supremum over [y_min, 1]", "[lib][design]") {
  GainScalars<double> g{};
  g.a = 0.12;
  g.b = 0.3;
  g.h = 2;
  g.T = 35;
  for (bool tbar : {false, true}) {
    g.horizon = tbar ? 35.4 : 35;
    g.y_min = tbar ? 1 - 35 / 35.4 : 0;
    for (double beta : {0.1, 0.4, 0.5, 0.9, 3.0}) {
      for (double alpha : {0.0, 0.05, 1.0}) {
        const std::optional<double> bound = PeakProfileSup(g, alpha, beta);
        INFO("T_bar " << tbar << " alpha " << alpha << " beta " << beta);
        if (!tbar && g.h * beta < 1) {
          // f(y) ~ (bh/T) y^{hβ̄−1} → ∞ as y → 0: no finite bound.
          CHECK(!bound);
          continue;
        }
        REQUIRE(bound);
        const double sup = *bound;
        // Dense grid: nothing above the reported sup, and the sup is attained.
        double grid_max = 0;
        const double lo = std::max(g.y_min, 1e-9);
        for (int k = 0; k <= 20000; ++k) {
          const double y = lo + (1 - lo) * k / 20000.0;
          grid_max = std::max(grid_max, PeakProfile(g, alpha, beta, y));
        }
        CHECK(grid_max <= sup * (1 + 1e-12));
        CHECK(grid_max >= sup * (1 - 1e-12));
      }
    }
  }
  // Hand value: hβ̄ ≥ 1 with schedule (3): sup = f(1) = a + bh/T.
  g.horizon = 35;
  g.y_min = 0;
  CHECK(PeakProfileSup(g, 0.1, 0.5).value() == Approx(0.12 + 0.6 / 35).epsilon(1e-15));
}

TEST_CASE("ConditionScalarsOf and GainScalarsOf", "[lib][design]") {
  const Formation f = bc_test::Example("six_robots.json");
  const SpectrumResult s = ComputeSpectrum(f);
  const ConditionScalars<double> c = ConditionScalarsOf(f, s);
  CHECK(c.n == 6);
  CHECK(c.lambda == s.lambda_ff.value);  // leaders: λ_min(B*_ff)
  CHECK(c.lambda_w == s.lambda_w_ff.value);
  CHECK(c.delta0 == (*f.initial - f.target).norm());
  const GainScalars<double> g = GainScalarsOf<double>(ResolveGains(f));
  CHECK(g.horizon == 35.4);
  CHECK(g.y_min == Approx(0.4 / 35.4).epsilon(1e-13));
  Formation nl = bc_test::Example("cube.json");
  const ConditionScalars<double> cn = ConditionScalarsOf(nl, ComputeSpectrum(nl));
  CHECK(cn.dmin == 2.0);  // cube edge
  CHECK(cn.s_star == Approx(std::sqrt(3.0)).epsilon(1e-15));
  nl.gains.T_bar.reset();
  CHECK(GainScalarsOf<double>(ResolveGains(nl)).y_min == 0.0);
}
