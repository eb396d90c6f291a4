// The paper's sufficient conditions (7), (9), (20), the rates ᾱ, β̄, the peak
// input bound (12)–(14) and the sharp thresholds of docs/theory.md §4, written once
// for any scalar type (double here, intervals in verify/).
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace bearing_cert {

/// The scalars every condition is built from.
template <typename S>
struct ConditionScalars {
  S n;         ///< number of agents
  S dmin;      ///< d*_min over all pairs of p*
  S s_star;    ///< s*, the scale of p*
  S lambda;    ///< λ_{d+2}(B*) leaderless, λ_min(B*_ff) with leaders
  S lambda_w;  ///< λ_{d+2}(B*_w) leaderless, λ_min((B*_w)_ff) with leaders
  S sin2;      ///< sin²θ(t0), angle between δ(t0) and −r* (leaderless)
  S delta0;    ///< ‖δ(t0)‖
  S H2;        ///< ‖H‖²
  S B_norm;    ///< ‖B*‖
};

/// Gains in the scalar type.
template <typename S>
struct GainScalars {
  S a, b, h, T;
  S horizon;  ///< T for (3), T̄ for (23)
  S y_min;    ///< 0 for (3), 1 − T/T̄ for (23)
};

/// The hypotheses of Theorems 2 and 4 besides rigidity (Assumption 1).
enum class Hypothesis { kCollision7, kGain9, kGain20, kCentroid, kScale, kNotReflected };

/// A hypothesis as data: `lhs relation rhs`, with the JSON name and labels.
struct HypothesisSpec {
  Hypothesis id;
  const char* name;  ///< JSON name, e.g. "gain_9"
  const char* lhs;   ///< what the left side is, e.g. "||delta(t0)||"
  const char* rhs;
  const char* relation;  ///< "<", ">", "=", "!="
  const char* title;     ///< the paper's name, for reports, e.g. "(7) collision avoidance"
};

/// The hypotheses of Theorem 2 (leaderless) or 4 (leader-follower), in the
/// order every stage reports them. The one list design and certify share.
inline const std::vector<HypothesisSpec>& TheoremHypotheses(bool leader_follower) {
  static const HypothesisSpec k7{Hypothesis::kCollision7,    "collision_7", "||delta(t0)||",
                                 "(d*_min - gamma)/sqrt(n)", "<",           "(7) collision avoidance"};
  static const std::vector<HypothesisSpec> theorem2{
      k7,
      {Hypothesis::kGain9, "gain_9", "b h lambda_d2(B*) sin^2(theta0) d*_min", "8 (n-1) s*^2", ">",
       "(9) gain condition"},
      {Hypothesis::kCentroid, "centroid", "||centroid(p(t0)) - centroid(p*)||", "0", "=", "centroid p̄(t0) = p̄*"},
      {Hypothesis::kScale, "scale", "s(t0)", "s*", "=", "scale s(t0) = s*"},
      {Hypothesis::kNotReflected, "not_reflected", "||delta(t0) + 2 r*||", "0", "!=", "δ(t0) ≠ −2r*"}};
  static const std::vector<HypothesisSpec> theorem4{
      k7,
      {Hypothesis::kGain20, "gain_20", "b h lambda_min(B*_ff) d*_min", "2 ||H||^2 (||delta(t0)|| + sqrt(n) s*)^2", ">",
       "(20) gain condition"}};
  return leader_follower ? theorem4 : theorem2;
}

/// The hypothesis with this JSON name, or nullptr.
inline const HypothesisSpec* FindHypothesis(const std::string& name) {
  for (bool lf : {false, true})
    for (const HypothesisSpec& s : TheoremHypotheses(lf))
      if (name == s.name) return &s;
  return nullptr;
}

/// The JSON name of a hypothesis.
inline const char* ToString(Hypothesis h) {
  for (bool lf : {false, true})
    for (const HypothesisSpec& s : TheoremHypotheses(lf))
      if (s.id == h) return s.name;
  return "unknown";
}

template <typename S>
struct Sides {
  S lhs, rhs;
};

/// (7) right side: ‖δ(t0)‖ must be below (d*_min − γ)/√n.
template <typename S>
S CollisionBound7(const ConditionScalars<S>& c, const S& gamma) {
  using std::sqrt;
  return (c.dmin - gamma) / sqrt(c.n);
}

/// Largest γ that (7) allows: γ < d*_min − √n‖δ(t0)‖.
template <typename S>
S GammaMax(const ConditionScalars<S>& c) {
  using std::sqrt;
  return c.dmin - sqrt(c.n) * c.delta0;
}

/// (9) left side b h λ_{d+2}(B*) sin²θ(t0) d*_min.
template <typename S>
S Gain9Lhs(const ConditionScalars<S>& c, const GainScalars<S>& g) {
  return g.b * g.h * c.lambda * c.sin2 * c.dmin;
}
/// (9) right side 8(n−1)(s*)².
template <typename S>
S Gain9Rhs(const ConditionScalars<S>& c) {
  return S(8) * (c.n - S(1)) * c.s_star * c.s_star;
}
/// b_min of (9): 8(n−1)s*² / (h λ sin²θ d*_min).
template <typename S>
S BMin9(const ConditionScalars<S>& c, const S& h) {
  return Gain9Rhs(c) / (h * c.lambda * c.sin2 * c.dmin);
}

/// (20) left side b h λ_min(B*_ff) d*_min.
template <typename S>
S Gain20Lhs(const ConditionScalars<S>& c, const GainScalars<S>& g) {
  return g.b * g.h * c.lambda * c.dmin;
}
/// (20) right side 2‖H‖²(‖δ(t0)‖ + √n s*)².
template <typename S>
S Gain20Rhs(const ConditionScalars<S>& c) {
  using std::sqrt;
  const S q = c.delta0 + sqrt(c.n) * c.s_star;
  return S(2) * c.H2 * q * q;
}
/// b_min of (20).
template <typename S>
S BMin20(const ConditionScalars<S>& c, const S& h) {
  return Gain20Rhs(c) / (h * c.lambda * c.dmin);
}

/// Both sides of a hypothesis that is a formula of the scalars: (7), (9) or
/// (20). The others (centroid, scale, not_reflected) are about p0 itself.
template <typename S>
Sides<S> FormulaSides(Hypothesis h, const ConditionScalars<S>& c, const GainScalars<S>& g, const S& gamma) {
  switch (h) {
    case Hypothesis::kCollision7: return {c.delta0, CollisionBound7(c, gamma)};
    case Hypothesis::kGain9: return {Gain9Lhs(c, g), Gain9Rhs(c)};
    case Hypothesis::kGain20: return {Gain20Lhs(c, g), Gain20Rhs(c)};
    default: return {S(0), S(0)};
  }
}

/// K1 = λ sin²θ d*_min / (4(n−1)s*²) (Theorem 2); ᾱ1 = aK1, β̄1 = bK1.
template <typename S>
S RateK1(const ConditionScalars<S>& c) {
  return c.lambda * c.sin2 * c.dmin / (S(4) * (c.n - S(1)) * c.s_star * c.s_star);
}
/// K2 = λ_min(B*_ff) d*_min / (‖H‖²(‖δ0‖ + √n s*)²) (Theorem 4).
template <typename S>
S RateK2(const ConditionScalars<S>& c) {
  using std::sqrt;
  const S q = c.delta0 + sqrt(c.n) * c.s_star;
  return c.lambda * c.dmin / (c.H2 * q * q);
}

/// The envelope (11): ‖δ(t)‖ ≤ μ(t)^{−β̄} e^{−ᾱ(t−t0)} ‖δ(t0)‖ on [t0, t0+T),
/// written in s = ln μ and τ = t − t0 (docs/theory.md §3).
template <typename S>
S Envelope11(const S& delta0, const S& alpha, const S& beta, const S& s, const S& tau) {
  using std::exp;
  return delta0 * exp(-beta * s - alpha * tau);
}
/// ln of Envelope11, for states far below the smallest double.
template <typename S>
S LogEnvelope11(const S& log_delta0, const S& alpha, const S& beta, const S& s, const S& tau) {
  return log_delta0 - beta * s - alpha * tau;
}

/// The time profile of the input bound (12)–(14) in y = (t0+H−t)/H:
/// f(y) = (a + bh/(H y)) y^{hβ̄} e^{−ᾱH(1−y)}, H the horizon (T or T̄).
template <typename S>
S PeakProfile(const GainScalars<S>& g, const S& alpha, const S& beta, const S& y) {
  using std::exp;
  using std::pow;
  return (g.a + g.b * g.h / (g.horizon * y)) * pow(y, g.h * beta) * exp(-alpha * g.horizon * (S(1) - y));
}

/// Predicates and max for double; verify/interval.h gives the same names for
/// Interval, so the templates below decide "certainly" in either type.
inline bool CertainlyPositive(double x) { return x > 0; }
inline bool CertainlyAtLeast(double x, double y) { return x >= y; }
inline double Larger(double x, double y) { return x < y ? y : x; }

/// sup over y ∈ [y_min, 1] of PeakProfile. f is increasing when hβ̄ ≥ 1 and
/// decreasing-then-increasing otherwise, so the supremum is at an end point:
/// max(f(1), f(y_min)) when y_min > 0; f(1) when hβ̄ ≥ 1 (the limit at 0 is
/// smaller); no finite bound (nullopt) when y_min = 0 and hβ̄ < 1. In Interval
/// arithmetic each case is taken only when it is certain.
template <typename S>
std::optional<S> PeakProfileSup(const GainScalars<S>& g, const S& alpha, const S& beta) {
  const S at_one = PeakProfile(g, alpha, beta, S(1));
  if (CertainlyPositive(g.y_min)) return Larger(at_one, PeakProfile(g, alpha, beta, g.y_min));
  if (!CertainlyAtLeast(g.h * beta, S(1))) return std::nullopt;
  return at_one;
}

/// Constant factor of (12)–(14): ‖H‖ ‖B*‖^{1/2} ‖δ(t0)‖ / γ.
template <typename S>
S PeakFactor(const ConditionScalars<S>& c, const S& gamma) {
  using std::sqrt;
  return sqrt(c.H2) * sqrt(c.B_norm) * c.delta0 / gamma;
}

/// In the tail (s → ∞ under (3)) ‖δ‖ ~ μ^{−bλ_w}, ‖u‖ ~ μ^{1/h − bλ_w} and
/// ‖du/dt‖ ~ μ^{2/h − bλ_w} (docs/theory.md §4): the exponent of ‖u‖ (order 0) or of
/// ‖du/dt‖ (order 1) per unit s = ln μ.
template <typename S>
S TailSlope(int order, const S& b, const S& h, const S& lambda_w) {
  return S(order + 1) / h - b * lambda_w;
}
/// The b where TailSlope(order) changes sign: bounded u needs b > 1/(hλ_w),
/// C¹ u needs b > 2/(hλ_w) (docs/theory.md §4).
template <typename S>
S BSharp(int order, const S& h, const S& lambda_w) {
  return S(order + 1) / (h * lambda_w);
}
/// Sharp asymptotic threshold for a bounded input: b > 1/(hλ_w) (docs/theory.md §4).
template <typename S>
S BSharpBounded(const ConditionScalars<S>& c, const S& h) {
  return BSharp(0, h, c.lambda_w);
}
/// Sharp asymptotic threshold for a C¹ input: b > 2/(hλ_w) (docs/theory.md §4).
template <typename S>
S BSharpC1(const ConditionScalars<S>& c, const S& h) {
  return BSharp(1, h, c.lambda_w);
}

}  // namespace bearing_cert
