// Tests of lib/conditions.h: the formulas (7), (9), (20), the rates, the peak
// profile and the sharp thresholds against hand arithmetic, in double and in
// intervals (the same template).
#include "lib/conditions.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "verify/interval.h"

using namespace bearing_cert;

namespace {

// n = 4, d*_min = 2, s* = 1.5, λ = 0.5, λ_w = 0.25, sin²θ = 0.64, ‖δ0‖ = 0.1,
// ‖H‖² = 4, ‖B*‖ = 3; a = 0.2, b = 5, h = 5, T = 4 (schedule (3)); γ = 0.5.
template <typename S>
ConditionScalars<S> Scalars() {
  ConditionScalars<S> c;
  c.n = S(4.0);
  c.dmin = S(2.0);
  c.s_star = S(1.5);
  c.lambda = S(0.5);
  c.lambda_w = S(0.25);
  c.sin2 = S(0.64);
  c.delta0 = S(0.1);
  c.H2 = S(4.0);
  c.B_norm = S(3.0);
  return c;
}
template <typename S>
GainScalars<S> Gains3() {
  GainScalars<S> g;
  g.a = S(0.2);
  g.b = S(5.0);
  g.h = S(5.0);
  g.T = S(4.0);
  g.horizon = S(4.0);
  g.y_min = S(0.0);
  return g;
}

bool Contains(const Interval& x, double v) { return x.lower() <= v && v <= x.upper(); }

}  // namespace

TEST_CASE("(7) and the largest γ it allows", "[lib][conditions]") {
  const auto c = Scalars<double>();
  // (d*_min − γ)/√n = (2 − 0.5)/2 = 0.75; γ_max = d*_min − √n‖δ0‖ = 2 − 0.2 = 1.8.
  CHECK(CollisionBound7(c, 0.5) == 0.75);
  CHECK(GammaMax(c) == Approx(1.8).epsilon(1e-15));
  // At γ = γ_max, (7) holds with equality: ‖δ0‖ = (d*_min − γ_max)/√n.
  CHECK(CollisionBound7(c, GammaMax(c)) == Approx(c.delta0).epsilon(1e-14));
}

TEST_CASE("(9): sides, b_min and the rate K1", "[lib][conditions]") {
  const auto c = Scalars<double>();
  const auto g = Gains3<double>();
  // lhs = b h λ sin² d = 5·5·0.5·0.64·2 = 16; rhs = 8(n−1)s*² = 8·3·2.25 = 54.
  CHECK(Gain9Lhs(c, g) == Approx(16.0).epsilon(1e-15));
  CHECK(Gain9Rhs(c) == 54.0);
  // b_min = 54/(5·0.5·0.64·2) = 54/3.2 = 16.875.
  CHECK(BMin9(c, g.h) == Approx(16.875).epsilon(1e-15));
  // K1 = λ sin² d/(4(n−1)s*²) = 0.64/27.
  CHECK(RateK1(c) == Approx(0.64 / 27).epsilon(1e-15));
  // (9) ⇔ β̄1 = bK1 > 2/h, and b = b_min is exactly the boundary.
  CHECK(g.b * RateK1(c) == Approx(2 / g.h * Gain9Lhs(c, g) / Gain9Rhs(c)).epsilon(1e-14));
  auto gb = g;
  gb.b = BMin9(c, g.h);
  CHECK(Gain9Lhs(c, gb) == Approx(Gain9Rhs(c)).epsilon(1e-14));
  CHECK(gb.b * RateK1(c) == Approx(2 / g.h).epsilon(1e-14));
}

TEST_CASE("(20): sides, b_min and the rate K2", "[lib][conditions]") {
  const auto c = Scalars<double>();
  const auto g = Gains3<double>();
  // lhs = b h λ d = 25; q = ‖δ0‖ + √n s* = 3.1; rhs = 2·4·3.1² = 76.88.
  CHECK(Gain20Lhs(c, g) == Approx(25.0).epsilon(1e-15));
  CHECK(Gain20Rhs(c) == Approx(76.88).epsilon(1e-14));
  CHECK(BMin20(c, g.h) == Approx(76.88 / 5).epsilon(1e-14));
  CHECK(RateK2(c) == Approx(1.0 / 38.44).epsilon(1e-14));
  // (20) ⇔ β̄2 > 2/h.
  auto gb = g;
  gb.b = BMin20(c, g.h);
  CHECK(gb.b * RateK2(c) == Approx(2 / g.h).epsilon(1e-14));
}

TEST_CASE("peak profile of (12)–(14) and its constant factor", "[lib][conditions]") {
  const auto c = Scalars<double>();
  const auto g = Gains3<double>();
  // f(1) = a + bh/T = 0.2 + 25/4 = 6.45, for any ᾱ, β̄.
  CHECK(PeakProfile(g, 0.3, 0.7, 1.0) == Approx(6.45).epsilon(1e-15));
  // f(0.5) = (0.2 + 25/2)·0.5^{5β̄}·e^{−4ᾱ·0.5}.
  const double alpha = 0.1, beta = 0.4;
  CHECK(PeakProfile(g, alpha, beta, 0.5) == Approx(12.7 * std::pow(0.5, 2.0) * std::exp(-0.2)).epsilon(1e-14));
  // ‖H‖ ‖B*‖^{1/2} ‖δ0‖/γ = 2·√3·0.1/0.5.
  CHECK(PeakFactor(c, 0.5) == Approx(0.4 * std::sqrt(3.0)).epsilon(1e-15));
}

TEST_CASE("sharp thresholds 1/(hλ_w) and 2/(hλ_w)", "[lib][conditions]") {
  const auto c = Scalars<double>();
  CHECK(BSharpBounded(c, 5.0) == 0.8);
  CHECK(BSharpC1(c, 5.0) == 1.6);
}

TEST_CASE("the interval instantiation encloses the double results", "[lib][conditions][interval]") {
  const auto c = Scalars<Interval>();
  const auto g = Gains3<Interval>();
  const auto cd = Scalars<double>();
  const auto gd = Gains3<double>();
  CHECK(Contains(CollisionBound7(c, Interval(0.5)), 0.75));
  CHECK(Contains(GammaMax(c), GammaMax(cd)));
  CHECK(Contains(Gain9Lhs(c, g), Gain9Lhs(cd, gd)));
  CHECK(Contains(BMin9(c, g.h), BMin9(cd, gd.h)));
  CHECK(Contains(Gain20Rhs(c), Gain20Rhs(cd)));
  CHECK(Contains(BMin20(c, g.h), BMin20(cd, gd.h)));
  CHECK(Contains(RateK1(c), RateK1(cd)));
  CHECK(Contains(RateK2(c), RateK2(cd)));
  CHECK(Contains(PeakFactor(c, Interval(0.5)), PeakFactor(cd, 0.5)));
  CHECK(Contains(BSharpC1(c, g.h), 1.6));
  // Products of these doubles round, so the enclosure may have positive
  // width, but only a few ulps of the value 16.
  const Interval lhs = Gain9Lhs(c, g);
  CHECK(lhs.upper() - lhs.lower() <= 8 * std::numeric_limits<double>::epsilon() * 16);
}
