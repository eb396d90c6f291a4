// The time-varying scaling function μ of (3) and its hardware variant (23).
#pragma once

#include <cmath>
#include <optional>

#include "lib/formation.h"

namespace bearing_cert {

/// μ and μ̇/μ for gains g, starting at t0.
/// (3):  μ = T^h/(t0+T−t)^h on [t0, t0+T), 1 afterwards; μ̇/μ = h/(t0+T−t).
/// (23): μ = T̄^h/(t0+T̄−t)^h on [t0, t0+T), constant afterwards; μ̇/μ = h/(t0+T̄−t).
struct Schedule {
  Gains g;
  double t0 = 0;

  /// Horizon of the singular factor: T for (3), T̄ for (23).
  double horizon() const { return g.T_bar ? *g.T_bar : g.T; }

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
};

}  // namespace bearing_cert
