// Tests of verify/certify.h: the certificates of Theorems 2 and 4 against a
// 50-digit recomputation, the exact preconditions, the normalised start, the
// reflection trap, and the exit codes.
#include "verify/certify.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "lib/errors.h"
#include "tests/support/certify_check.h"
#include "tests/support/exact.h"
#include "tests/support/fixtures.h"

using namespace bearing_cert;
using bc_test::Stack;
using Catch::Matchers::Contains;

namespace {

const CertifiedCondition& Find(const CertifyResult& r, const std::string& name) {
  for (const auto& c : r.conditions)
    if (c.name == name) return c;
  FAIL("no condition " << name);
  return r.conditions.front();
}

CertifyResult Run(const Formation& f, const CertifyOptions& o = {}) { return Certify(f, ComputeSpectrum(f), o); }

// Certifies and checks soundness against 50 digits; returns the result.
CertifyResult RunChecked(const Formation& f, const CertifyOptions& o = {}) {
  const CertifyResult r = Run(f, o);
  bc_test::CheckCertifyAgainstHp(f, r, bc_test::ComputeHpSpectrumExact(f));
  return r;
}

// A rectangle is its own point reflection through its centroid.
Formation Rectangle() {
  Formation f = bc_test::MakeFormation(2, Stack({{-2, -1}, {2, -1}, {2, 1}, {-2, 1}}), bc_test::CompleteGraph(4));
  bc_test::SetProblem(&f, f.target, 0.2, 5, 5, 4, 0.1);
  return f;
}

}  // namespace

TEST_CASE("cube: Theorem 2 verified for the paper's gains", "[verify][certify]") {
  const Formation f = bc_test::Example("cube.json");
  const CertifyResult r = RunChecked(f);
  CHECK(r.theorem == "2");
  CHECK(r.conclusion == Verdict::kVerified);
  CHECK(r.ExitCode() == 0);
  CHECK(r.check.rigidity.verdict == Verdict::kVerified);
  CHECK(r.check.selftest.ok);
  for (const char* name : {"collision_7", "gain_9", "centroid", "scale", "not_reflected"})
    CHECK(Find(r, name).verdict == Verdict::kVerified);
  // The file's start meets the preconditions exactly (its name says so): no normalisation.
  CHECK_FALSE(r.normalized);
  CHECK_THAT(Find(r, "centroid").note, Contains("exactly"));
  // b = 5 exceeds the certified b_min, and γ = 0.5 is below the certified γ_max.
  CHECK(r.scalars.b_min.upper() < 5);
  CHECK(r.scalars.gamma_max.lower() > 0.5);
  REQUIRE(r.scalars.peak_input_bound);
  CHECK(r.scalars.peak_input_bound->lower() > 0);
  CHECK(RelativeWidth(r.scalars.b_min) <= 1e-8);
}

TEST_CASE("six robots: Theorem 4, the verdict of (20) agrees with 50 digits", "[verify][certify]") {
  const Formation f = bc_test::Example("six_robots.json");
  const CertifyResult r = RunChecked(f);
  CHECK(r.theorem == "4");
  CHECK(r.check.rigidity.verdict == Verdict::kVerified);
  const auto& g = Find(r, "gain_20");
  const bc_test::HpConditions hp = bc_test::HpConditionsFor(f, r, bc_test::ComputeHpSpectrum(f));
  // Decide (20) in 50 digits and demand the same verdict (the paper's gains
  // b = 0.3 are far from the boundary either way).
  const bool holds = hp.lhs20 > hp.rhs20;
  CHECK(g.verdict == (holds ? Verdict::kVerified : Verdict::kRefuted));
  if (!holds) {
    CHECK(r.conclusion == Verdict::kRefuted);
    CHECK(r.ExitCode() == 1);
    // How much is missing: the certified b_min is above the paper's b.
    CHECK(r.scalars.b_min.lower() > 0.3);
  }
  // Leader-follower has no centroid/scale/reflection hypotheses.
  for (const auto& c : r.conditions) CHECK((c.name == "collision_7" || c.name == "gain_20"));
}

TEST_CASE("trap: a formation that is its own point reflection", "[verify][certify][trap]") {
  SECTION("rectangle, p0 = 2p̄* − p*") {
    Formation f = Rectangle();
    f.initial = -f.target;  // p̄* = 0
    const CertifyResult r = RunChecked(f);
    // Centroid and scale hold exactly, the start is a permutation of p*, yet
    // δ(t0) = −2r*: excluded by Theorem 2.
    CHECK(Find(r, "centroid").verdict == Verdict::kVerified);
    CHECK(Find(r, "scale").verdict == Verdict::kVerified);
    CHECK(Find(r, "not_reflected").verdict == Verdict::kRefuted);
    CHECK(r.conclusion == Verdict::kRefuted);
    CHECK(r.ExitCode() == 1);
  }
  SECTION("the bundled cube, with a centroid away from the origin") {
    Formation f = bc_test::Example("cube.json");
    for (int i = 0; i < 8; ++i) f.target.segment(i * 3, 3) += Stack({{0.5, -3, 10}});
    // 2p̄* − p* with p̄* = (0.5, −3, 10): exact in binary.
    VecX p0(24);
    for (int i = 0; i < 8; ++i) p0.segment(i * 3, 3) = 2 * Stack({{0.5, -3, 10}}) - f.target.segment(i * 3, 3);
    f.initial = p0;
    const CertifyResult r = RunChecked(f);
    CHECK(Find(r, "not_reflected").verdict == Verdict::kRefuted);
    CHECK(r.conclusion == Verdict::kRefuted);
  }
  SECTION("one ulp away from the reflection is not the reflection") {
    Formation f = Rectangle();
    VecX p0 = -f.target;
    p0[0] = std::nextafter(p0[0], 10.0);
    f.initial = p0;
    CertifyOptions o;
    o.normalize = false;
    const CertifyResult r = RunChecked(f, o);
    CHECK(Find(r, "not_reflected").verdict != Verdict::kRefuted);
  }
}

TEST_CASE("normalised start: only with --normalize, even one ulp off", "[verify][certify]") {
  const Formation base = bc_test::Example("cube.json");
  SECTION("one ulp off in one coordinate: refuted as written, certified for p0' on request") {
    Formation f = base;
    VecX p0 = *f.initial;
    p0[4] = std::nextafter(p0[4], 10.0);
    f.initial = p0;
    const CertifyResult r = RunChecked(f);
    CHECK_FALSE(r.normalized);
    CHECK(Find(r, "centroid").verdict == Verdict::kRefuted);
    CHECK_THAT(r.normalization_note, Contains("--normalize"));
    CHECK(r.conclusion == Verdict::kRefuted);
    CertifyOptions o;
    o.normalize = true;
    const CertifyResult n = RunChecked(f, o);
    CHECK(n.normalized);
    CHECK(n.normalization_distance.upper() > 0);
    CHECK(n.normalization_distance.upper() <= 16 * std::ldexp(1.0, -52) * 2);
    CHECK_THAT(n.normalization_note, Contains("normalised start"));
    CHECK(Find(n, "centroid").verdict == Verdict::kVerified);
    CHECK(Find(n, "scale").verdict == Verdict::kVerified);
    CHECK(n.conclusion == Verdict::kVerified);
  }
  SECTION("decimal offsets that cancel in decimal but not in binary") {
    Formation f = base;
    VecX p0 = *f.initial;
    p0[0] += 0.1;  // agent 0 x
    p0[3] -= 0.1;  // agent 1 x: centroid unchanged in decimal
    f.initial = p0;
    const CertifyResult r = RunChecked(f);
    // The scale changed by O(0.1): far beyond a few ulps: refuted with a hint.
    CHECK_FALSE(r.normalized);
    CHECK(Find(r, "scale").verdict == Verdict::kRefuted);
    CHECK_THAT(r.normalization_note, Contains("--normalize"));
    CHECK(r.conclusion == Verdict::kRefuted);
    SECTION("--normalize certifies p0' instead") {
      CertifyOptions o;
      o.normalize = true;
      const CertifyResult n = RunChecked(f, o);
      CHECK(n.normalized);
      CHECK_THAT(n.normalization_note, Contains("--normalize"));
      CHECK(Find(n, "centroid").verdict == Verdict::kVerified);
      CHECK(Find(n, "scale").verdict == Verdict::kVerified);
      CHECK(n.normalization_distance.lower() > 1e-6);
    }
  }
}

TEST_CASE("non-rigid target: the conclusion is refuted by the rigidity certificate", "[verify][certify]") {
  const Formation f = bc_test::Example("box_not_rigid.json");
  const CertifyResult r = RunChecked(f);
  CHECK(r.check.rigidity.verdict == Verdict::kRefuted);
  CHECK(r.conclusion == Verdict::kRefuted);
  CHECK(r.ExitCode() == 1);
  // λ_{d+2} = 0: (9) can never be verified.
  CHECK(Find(r, "gain_9").verdict != Verdict::kVerified);
}

TEST_CASE("trap: the flat triangle is rigid but its tiny λ leaves (9) inconclusive", "[verify][certify][trap]") {
  Formation f = bc_test::MakeFormation(2, Stack({{0, 0}, {1, 0}, {0.5, 1e-7}}), bc_test::CompleteGraph(3));
  VecX p0 = f.target + Stack({{0.001, 0.002}, {-0.002, 0.001}, {0.0005, -0.001}});
  bc_test::SetProblem(&f, p0, 0.2, 5, 5, 4, 1e-3);
  CertifyOptions o;
  o.normalize = true;
  const CertifyResult r = RunChecked(f, o);
  CHECK(r.check.rigidity.verdict == Verdict::kVerified);
  // Whatever the enclosure of λ_{d+2} ≈ 1e-14 achieves, the verdict of (9) must
  // match the 50-digit value (b_min is astronomically large: refuted if decided).
  CHECK(Find(r, "gain_9").verdict != Verdict::kVerified);
  CHECK(r.conclusion != Verdict::kVerified);
  CHECK(r.ExitCode() == (r.conclusion == Verdict::kRefuted ? 1 : 3));
}

TEST_CASE("huge and tiny coordinate scales: certificates stay sound", "[verify][certify][scale]") {
  for (double s : {1e6, 1e-6}) {
    for (const char* name : {"cube.json", "six_robots.json"}) {
      Formation f = bc_test::Example(name);
      f.target *= s;
      *f.initial *= s;
      *f.gamma *= s;
      INFO(name << " scaled by " << s);
      CertifyOptions o;
      o.normalize = true;
      const CertifyResult r = RunChecked(f, o);
      CHECK(r.check.rigidity.verdict == Verdict::kVerified);
    }
  }
}

TEST_CASE("(7) with γ ≥ d*_min is refuted with a note", "[verify][certify]") {
  Formation f = bc_test::Example("cube.json");
  f.gamma = 2.5;  // d*_min = 2
  const CertifyResult r = RunChecked(f);
  CHECK(Find(r, "collision_7").verdict == Verdict::kRefuted);
  CHECK_THAT(Find(r, "collision_7").note, Contains("d*_min"));
  CHECK(r.conclusion == Verdict::kRefuted);
}

TEST_CASE("CertifyWith reuses a CheckCertificate; Certify needs gains, gamma, initial", "[verify][certify]") {
  const Formation f = bc_test::Example("cube.json");
  const SpectrumResult s = ComputeSpectrum(f);
  const CheckCertificate check = CertifyCheck(f, s);
  CHECK(check.rigidity.verdict == Verdict::kVerified);
  CHECK(check.dmin.lower() <= 2.0);
  CHECK(check.dmin.upper() >= 2.0);
  const CertifyResult a = CertifyWith(f, check);
  const CertifyResult b = Certify(f, s);
  CHECK(a.conclusion == b.conclusion);
  CHECK(a.scalars.b_min.lower() == b.scalars.b_min.lower());
  CHECK(a.scalars.b_min.upper() == b.scalars.b_min.upper());
  Formation g = f;
  g.gains = {};
  CHECK_THROWS_AS(Certify(g, s), InputError);
  g = f;
  g.initial.reset();
  CHECK_THROWS_WITH(Certify(g, s), Contains("initial"));
  g = f;
  g.gamma.reset();
  CHECK_THROWS_WITH(Certify(g, s), Contains("gamma"));
}

TEST_CASE("ExitCode maps verdicts to 0, 1, 3", "[verify][certify]") {
  CertifyResult r;
  r.conclusion = Verdict::kVerified;
  CHECK(r.ExitCode() == 0);
  r.conclusion = Verdict::kRefuted;
  CHECK(r.ExitCode() == 1);
  r.conclusion = Verdict::kInconclusive;
  CHECK(r.ExitCode() == 3);
}

TEST_CASE("a non-rigid target with an astronomically large gain", "[verify][certify]") {
  // Found by the property test: the float λ_{d+2} of this non-rigid target is
  // 9e-33, so the float b_min is ~5e34; with b = 2.4e34 the lhs of (9) is
  // b·h·λ·sin²·d with λ = 0 exactly. The certificate must enclose 0 there
  // (its enclosure [0, 1e-47] of λ does), and (9) must not be verified.
  Formation f = bc_test::MakeFormation(2, Stack({{6, -5}, {-6, -1}, {-4, 1}, {-6, 3}, {-4, -8}, {-4, -5}}),
                                       bc_test::Edges({{0, 1}, {1, 2}, {2, 3}, {2, 4}, {3, 5}, {2, 5}, {0, 3}}));
  const double unit = std::sqrt(5.0) / 48;  // d*_min = √5 (agents 1 and 2)
  VecX p0 = f.target;
  p0.array() -= unit;  // a pure translation: sin²θ = 1
  bc_test::SetProblem(&f, p0, 0.1, 2.4e34, 1, 1, 1.1);
  REQUIRE(bc_test::ExactBearingRank(f) < 9);
  const CertifyResult r = RunChecked(f);
  CHECK(r.check.rigidity.verdict == Verdict::kRefuted);
  CHECK(Find(r, "gain_9").verdict != Verdict::kVerified);
  CHECK(Find(r, "gain_9").lhs.lower() <= 0.0);
}

namespace {

// Leaders 0 and 1; follower 2 has one edge, (1, 2), with e*_12 = (-2, 2).
// p2 = p*_1 + lambda e*_12 keeps that edge parallel to its target edge:
// lambda = 2 slides the follower away from leader 1, 0.5 towards it, -1 past
// it (the bearing is reversed). Every such start is an equilibrium.
Formation FollowerOnOneEdge(double lambda, std::optional<double> T_bar) {
  Formation f = bc_test::MakeFormation(2, Stack({{0, 0}, {4, 0}, {2, 2}}), bc_test::Edges({{0, 1}, {1, 2}}), {0, 1});
  VecX p0 = f.target;
  p0[4] = 4 - 2 * lambda;
  p0[5] = 2 * lambda;
  bc_test::SetProblem(&f, p0, 0.2, 5, 5, 4, 0.1, T_bar);
  return f;
}

const CertifiedClaim& Claim(const CertifyResult& r, const std::string& name) {
  for (const auto& k : r.claims)
    if (k.name == name) return k;
  FAIL("no claim " << name);
  return r.claims.front();
}

}  // namespace

TEST_CASE("an equilibrium start: u = 0, so a bounded C1 input is verified and p* is never reached",
          "[verify][certify][equilibrium]") {
  // Issue 21, item 1: under (23) the jump argument needs F(delta(t0+T)) != 0,
  // which fails when the start is already an equilibrium with delta(t0) != 0.
  for (const std::optional<double> T_bar : {std::optional<double>(4.4), std::optional<double>()}) {
    INFO("schedule " << (T_bar ? "(23)" : "(3)"));
    std::vector<std::pair<std::string, Formation>> cases;
    Formation refl = Rectangle();
    refl.initial = -refl.target;  // 2 centroid(p*) - p*, every bearing reversed
    refl.gains.T_bar = T_bar;
    cases.push_back({"reflected rectangle", refl});
    Formation cube = bc_test::Example("cube.json");  // K8 cube, reflected through its centroid 0
    cube.initial = -cube.target;
    cube.gains.T_bar = T_bar;
    cases.push_back({"reflected cube", cube});
    for (double lambda : {2.0, 0.5, -1.0})
      cases.push_back({"follower slid, lambda " + std::to_string(lambda), FollowerOnOneEdge(lambda, T_bar)});
    for (const auto& [name, f] : cases) {
      INFO(name);
      const CertifyResult r = RunChecked(f);
      CHECK(r.start_equilibrium.verdict == Verdict::kVerified);
      CHECK(Claim(r, "input_bounded_and_C1").verdict == Verdict::kVerified);
      CHECK_THAT(Claim(r, "input_bounded_and_C1").reason, Contains("equilibrium"));
      CHECK(Claim(r, "convergence_at_t0_plus_T").verdict == Verdict::kRefuted);
      CHECK_THAT(Claim(r, "convergence_at_t0_plus_T").reason, Contains("equilibrium"));
      // Distances keep their start values, all well above gamma.
      CHECK(Claim(r, "distance_above_gamma").verdict == Verdict::kVerified);
    }
  }
  SECTION("the reflection counts its reversed edges") {
    Formation f = Rectangle();
    f.initial = -f.target;
    CHECK(Run(f).start_equilibrium.reversed == 6);
    CHECK(Run(FollowerOnOneEdge(-1.0, 4.4)).start_equilibrium.reversed == 1);
    CHECK(Run(FollowerOnOneEdge(2.0, 4.4)).start_equilibrium.reversed == 0);
  }
  SECTION("an equilibrium start whose distance equals gamma exactly: refuted, for all t") {
    Formation f = FollowerOnOneEdge(0.5, 4.4);  // follower at (3, 1): sqrt(2) from leader 1
    f.gamma = 2.0;                              // the closest pair is leader 1 and the follower, |(-1, 1)| = sqrt 2 < 2
    CHECK(Claim(Run(f), "distance_above_gamma").verdict == Verdict::kRefuted);
    f = FollowerOnOneEdge(0.25, 4.4);  // follower at (3.5, 0.5): |(-0.5, 0.5)| = sqrt(0.5)
    f.gamma = std::sqrt(0.5);          // a double a little off sqrt(0.5): exact comparison decides
    const mpq_class g(*f.gamma);
    const Verdict want = mpq_class(1, 2) > g * g ? Verdict::kVerified : Verdict::kRefuted;
    CHECK(Claim(Run(f), "distance_above_gamma").verdict == want);
  }
}

TEST_CASE("one ulp off an equilibrium is no equilibrium: the (23) jump refutes a C1 input",
          "[verify][certify][equilibrium]") {
  Formation f = FollowerOnOneEdge(2.0, 4.4);
  VecX p0 = *f.initial;
  p0[4] = std::nextafter(p0[4], 10.0);
  f.initial = p0;
  const CertifyResult r = RunChecked(f);
  CHECK(r.start_equilibrium.verdict == Verdict::kRefuted);
  CHECK(r.start_equilibrium.edge == 1);
  CHECK(Claim(r, "input_bounded_and_C1").verdict == Verdict::kRefuted);
  CHECK_THAT(Claim(r, "input_bounded_and_C1").reason, Contains("no equilibrium"));
  CHECK(Claim(r, "convergence_at_t0_plus_T").verdict == Verdict::kRefuted);
  // Under (3) nothing refutes either claim.
  f.gains.T_bar.reset();
  const CertifyResult r3 = RunChecked(f);
  CHECK(Claim(r3, "input_bounded_and_C1").verdict == Verdict::kInconclusive);
  CHECK(Claim(r3, "convergence_at_t0_plus_T").verdict == Verdict::kInconclusive);
}

TEST_CASE("DecideStartEquilibrium: edges between leaders are not looked at, a 0-length edge decides nothing",
          "[verify][certify][equilibrium]") {
  Formation f = FollowerOnOneEdge(2.0, 4.4);
  CHECK(DecideStartEquilibrium(f, f.target).verdict == Verdict::kVerified);
  VecX p0 = f.target;
  p0[4] = p0[2];  // follower on leader 1: edge (1, 2) has length 0
  p0[5] = p0[3];
  CHECK(DecideStartEquilibrium(f, p0).verdict == Verdict::kInconclusive);
  // A leader off its target (not a valid file): a non-parallel edge proves nothing.
  p0 = f.target;
  p0[0] = 1;
  p0[5] = 3;
  CHECK(DecideStartEquilibrium(f, p0).verdict == Verdict::kInconclusive);
  // Leaderless: no edge, no force.
  Formation g = bc_test::MakeFormation(2, Stack({{0, 0}, {1, 0}}), {});
  CHECK(DecideStartEquilibrium(g, Stack({{5, 5}, {7, -1}})).verdict == Verdict::kVerified);
}
