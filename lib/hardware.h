// The formulas of a hardware deployment (docs/theory.md §7), written once for
// any scalar type: double for the gain search (analysis/hardware.h), Interval
// for the certificate (verify/hardware.h).
#pragma once

#include <cmath>
#include <utility>

#include "lib/robot_profile.h"

namespace bearing_cert::hardware {

/// The hand-point linearisation of a unicycle at heading φ with look-ahead ℓ:
/// the (v, ω) that make the hand point move with velocity u exactly,
/// v = uᵀ(cos φ, sin φ), ω = uᵀ(−sin φ, cos φ)/ℓ.
template <typename S>
std::pair<S, S> HandPointToUnicycle(const S& ux, const S& uy, const S& phi, const S& look_ahead) {
  using std::cos;
  using std::sin;
  const S c = cos(phi), s = sin(phi);
  return {c * ux + s * uy, (-s * ux + c * uy) / look_ahead};
}

/// Wheel speeds (v − ωW/2, v + ωW/2) of a differential drive with track W.
template <typename S>
std::pair<S, S> WheelSpeeds(const S& v, const S& omega, const S& wheel_track) {
  const S half = omega * wheel_track / S(2);
  return {v - half, v + half};
}

/// sup over headings of max(|v − ωW/2|, |v + ωW/2|) per unit ‖u_i‖:
/// sqrt(1 + (W/2ℓ)²) for a unicycle (the two wheel directions (cos φ, sin φ) ±
/// (W/2ℓ)(−sin φ, cos φ) are orthogonal-sum vectors of that length, and some
/// heading aligns one with u), 1 for a single integrator.
template <typename S>
S WheelFactor(const RobotProfile& p) {
  using std::sqrt;
  if (!p.unicycle()) return S(1);
  const S r = S(p.wheel_track) / (S(2) * S(p.look_ahead));
  return sqrt(S(1) + r * r);
}

/// The sampled-data limit q̄ of docs/theory.md §7: with a zero-order hold of
/// period Δt and a delay of D samples, each mode of the linearisation obeys
/// x_{k+1} = x_k − q_k x_{k−D} with 0 < q_k = Δt k(t_k) λ ≤ Δt k_max λ_max.
/// The recursion contracts (in the max norm over the last 2D+1 samples, for
/// any time-varying q_k in (0, q̄]) when q̄ < 2 for D = 0 and q̄ < 1/D for
/// D ≥ 1. Sufficient; for constant q the exact limit is LevinMayLimit(D).
template <typename S>
S SampledGainLimit(int delay_samples) {
  if (delay_samples <= 0) return S(2);
  return S(1) / S(delay_samples);
}

/// The exact stability limit of x_{k+1} = x_k − q x_{k−D} with a constant q
/// (Levin and May, 1976): stable iff 0 < q < 2 cos(Dπ/(2D+1)). Double only:
/// a reference for tests and for the note beside the sufficient limit.
inline double LevinMayLimit(int delay_samples) {
  const double D = delay_samples;
  return 2.0 * std::cos(D * M_PI / (2.0 * D + 1.0));
}

/// Upper bound of ‖P_ĝ g* − P_g g*‖ summed over an agent's neighbours when
/// every measured bearing ĝ is within angle η of the true g: each term is at
/// most sin η ≤ η (‖P_ĝ − P_g‖₂ = sin∠(ĝ, g)), so deg · η.
template <typename S>
S NoiseFeedbackBound(int degree, const S& eta) {
  return S(degree) * eta;
}

/// Lower bound of the worst case over bearing errors within η at the target:
/// one neighbour's bearing off by η, the others exact, gives ‖P_ĝ g*‖ = sin η
/// ≥ η − η³/6.
template <typename S>
S NoiseFeedbackWorstLower(const S& eta) {
  return eta - eta * eta * eta / S(6);
}

/// The final-error bound: the envelope (11) at t0+T under (23),
/// ‖δ(t0+T)‖ ≤ e^{−β̄ s_T − ᾱ T} ‖δ(t0)‖ with s_T = h ln(T̄/(T̄ − T)).
template <typename S>
S FinalErrorBound(const S& delta0, const S& alpha, const S& beta, const S& h, const S& T, const S& T_bar) {
  using std::exp;
  using std::log;
  const S s_T = h * log(T_bar / (T_bar - T));
  return delta0 * exp(-beta * s_T - alpha * T);
}

}  // namespace bearing_cert::hardware
