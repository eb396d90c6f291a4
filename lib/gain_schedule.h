// The time-varying scaling function μ of (3) and its hardware variant (23),
// in t and in the coordinate s = ln μ that removes the singularity at t0+T
// (docs/theory.md §5). The one place that chooses the horizon T or T̄.
#pragma once

#include <cmath>
#include <limits>
#include <optional>

#include "lib/conditions.h"
#include "lib/formation.h"

namespace bearing_cert {

/// μ, μ̇/μ and the gain k = a + b μ̇/μ for gains g, starting at t0.
/// (3):  μ = T^h/(t0+T−t)^h on [t0, t0+T), 1 afterwards; μ̇/μ = h/(t0+T−t).
/// (23): μ = T̄^h/(t0+T̄−t)^h on [t0, t0+T), constant afterwards; μ̇/μ = h/(t0+T̄−t).
/// With H the horizon (T or T̄) and τ = t − t0, s = ln μ = −h ln(1 − τ/H) on
/// [t0, t0+T): s runs over [0, ∞) for (3) and [0, s_T] for (23).
struct Schedule {
  Gains g;
  double t0 = 0;

  Schedule() = default;
  explicit Schedule(const Gains& gains, double start = 0) : g(gains), t0(start) {}

  /// True for the hardware schedule (23) (T̄ given).
  bool hardware() const { return g.T_bar.has_value(); }

  /// Horizon of the singular factor: T for (3), T̄ for (23).
  double horizon() const { return g.T_bar ? *g.T_bar : g.T; }
  /// The horizon in the scalar type S (exact: a double converts exactly).
  template <typename S>
  S horizon_as() const {
    return S(horizon());
  }
  /// y = (t0+H−t)/H at t0+T: 0 for (3), 1 − T/T̄ for (23), in the scalar type S.
  template <typename S>
  S y_min() const {
    return g.T_bar ? S(1) - S(g.T) / S(*g.T_bar) : S(0);
  }
  /// The largest gain: a + bh/(T̄ − T) for (23) (reached just before t0+T), +inf for (3).
  template <typename S>
  S max_gain() const {
    if (!g.T_bar) return S(std::numeric_limits<double>::infinity());
    return S(g.a) + S(g.b) * S(g.h) / (S(*g.T_bar) - S(g.T));
  }
  /// The gain a + bh/T_start at t0 (its smallest value before t0+T).
  template <typename S>
  S initial_gain() const {
    return S(g.a) + S(g.b) * S(g.h) / S(horizon());
  }

  /// μ(t). @note Eq. (3) / (23). For (3), μ → ∞ as t → t0+T.
  template <typename S>
  S mu(const S& t) const {
    using std::pow;
    const S tau = t - S(t0);
    if (tau < S(0)) return S(1);
    if (g.T_bar) {
      const S te = tau < S(g.T) ? tau : S(g.T);
      return pow(S(*g.T_bar) / (S(*g.T_bar) - te), S(g.h));
    }
    if (!(tau < S(g.T))) return S(1);
    return pow(S(g.T) / (S(g.T) - tau), S(g.h));
  }

  /// μ̇/μ(t): h/(t0+H−t) on [t0, t0+T), 0 afterwards (H = T or T̄).
  template <typename S>
  S mu_dot_over_mu(const S& t) const {
    const S tau = t - S(t0);
    if (tau < S(0) || !(tau < S(g.T))) return S(0);
    return S(g.h) / (S(horizon()) - tau);
  }

  /// The gain k(t) = a + b μ̇/μ of (2)/(18).
  template <typename S>
  S gain(const S& t) const {
    return S(g.a) + S(g.b) * mu_dot_over_mu<S>(t);
  }

  // --- the s = ln μ form of [t0, t0+T) -------------------------------------
  /// τ = t − t0 at s: H(1 − e^{−s/h}), written with expm1 so small s keeps precision.
  double tau_of_s(double s) const { return -horizon() * std::expm1(-s / g.h); }
  /// s at τ = t − t0 ∈ [0, T): −h ln(1 − τ/H).
  double s_of_tau(double tau) const { return -g.h * std::log1p(-tau / horizon()); }
  /// t0+T − t at s, kept exactly near t0+T: H e^{−s/h} − (H − T).
  double t_remaining_of_s(double s) const { return horizon() * std::exp(-s / g.h) - (horizon() - g.T); }
  /// ln(μ̇/μ) at s: ln(h/H) + s/h.
  double log_mu_dot_over_mu_of_s(double s) const { return std::log(g.h / horizon()) + s / g.h; }
  /// dt/ds·k = a/(μ̇/μ) + b: the factor c(s) of dδ/ds = c(s) F(δ).
  double c_of_s(double s) const { return g.a * horizon() * std::exp(-s / g.h) / g.h + g.b; }
  /// ln k at s: ln(μ̇/μ) + ln c(s).
  double log_gain_of_s(double s) const { return log_mu_dot_over_mu_of_s(s) + std::log(c_of_s(s)); }
  /// s at t0+T: +inf for (3), −h ln(1 − T/T̄) for (23).
  double s_at_T() const { return g.T_bar ? s_of_tau(g.T) : std::numeric_limits<double>::infinity(); }
};

/// Gains as scalars of type S, with the horizon and y_min of the schedule.
template <typename S>
GainScalars<S> GainScalarsOf(const Gains& gains) {
  const Schedule sch(gains);
  GainScalars<S> s{};
  s.a = S(gains.a);
  s.b = S(gains.b);
  s.h = S(gains.h);
  s.T = S(gains.T);
  s.horizon = sch.horizon_as<S>();
  s.y_min = sch.y_min<S>();
  return s;
}

}  // namespace bearing_cert
