// Centroid, scale, minimum distance and the angle of (9), for any scalar type.
#pragma once

#include <utility>
#include <vector>

#include "lib/types.h"

namespace bearing_cert {

/// Centroid p̄ = (1/n) Σ p_i.
template <typename S>
Vec<S> Centroid(int d, const Vec<S>& p) {
  const Eigen::Index n = p.size() / d;
  Vec<S> c = Vec<S>::Constant(d, S(0));
  for (Eigen::Index i = 0; i < n; ++i) c += p.segment(i * d, d);
  return c / S(static_cast<double>(n));
}

/// r = p − 1⊗p̄, the positions relative to the centroid.
template <typename S>
Vec<S> Centered(int d, const Vec<S>& p) {
  const Vec<S> c = Centroid<S>(d, p);
  Vec<S> r = p;
  for (Eigen::Index i = 0; i < p.size() / d; ++i) r.segment(i * d, d) -= c;
  return r;
}

/// Squared scale s² = (1/n) Σ ‖p_i − p̄‖² (paper §III).
template <typename S>
S ScaleSquared(int d, const Vec<S>& p) {
  const Vec<S> r = Centered<S>(d, p);
  return r.squaredNorm() / S(static_cast<double>(p.size() / d));
}

/// Scale s = sqrt((1/n) Σ ‖p_i − p̄‖²).
template <typename S>
S Scale(int d, const Vec<S>& p) {
  using std::sqrt;
  return sqrt(ScaleSquared<S>(d, p));
}

/// The normalised start p0' = p̄* + (s*/s0)(p0 − p̄0) (docs/theory.md §6.4): the
/// point with the target's centroid and scale nearest in shape to p0.
/// Precondition s0 = s(p0) > 0 (not every agent at one point).
template <typename S>
Vec<S> NormalizedStart(int d, const Vec<S>& p0, const Vec<S>& p_star) {
  const Vec<S> c0 = Centroid<S>(d, p0), cs = Centroid<S>(d, p_star);
  const S ratio = Scale<S>(d, p_star) / Scale<S>(d, p0);
  Vec<S> out(p0.size());
  for (Eigen::Index i = 0; i < p0.size(); ++i) out[i] = cs[i % d] + ratio * (p0[i] - c0[i % d]);
  return out;
}

/// The retargeted target p*′ = p̄0 + (s0/s*)(p* − p̄*) (docs/theory.md §6.4):
/// p* moved to the start's centroid and scale, with the same bearings (a
/// translation and a positive scaling). Precondition s* > 0, s0 > 0.
template <typename S>
Vec<S> RetargetedTarget(int d, const Vec<S>& p_star, const Vec<S>& p0) {
  return NormalizedStart<S>(d, p_star, p0);  // the same map with the roles of p0 and p* exchanged
}

/// sin²θ where θ is the angle between δ and −r (Theorem 2, (9)), computed from
/// the rejection of δ from r so a small angle keeps its relative precision.
/// Returns 1 for δ = 0 (no direction).
template <typename S>
S SinSquaredTheta(const Vec<S>& delta, const Vec<S>& r) {
  const S dd = delta.squaredNorm();
  if (dd == S(0)) return S(1);
  const Vec<S> rej = delta - r * (delta.dot(r) / r.squaredNorm());
  return rej.squaredNorm() / dd;
}

/// The closest pair over ALL pairs i ≠ j (not only edges): d_min and (i, j).
/// A sort-and-sweep along the coordinate axis of largest spread; O(n log n)
/// for spread-out points. Distances are evaluated scaled by a power of two
/// (ScaledDistance), so two agents 1e-300 apart are not taken for coincident.
struct ClosestPair {
  double distance = 0;
  int i = 0, j = 0;
};
ClosestPair MinDistance(int d, const VecX& p);

/// All pairs whose distance is at most `radius` (same sweep); a floating-point
/// filter, not a certificate (verify/min_distance.h encloses d_min).
std::vector<std::pair<int, int>> PairsWithin(int d, const VecX& p, double radius);

/// ‖b − a‖ for points a, b ∈ R^d, computed on the differences scaled by a
/// power of two so that neither underflow nor overflow can occur in between:
/// relative error a few ulps for every pair of finite doubles.
double ScaledDistance(int d, const double* a, const double* b);

/// The coordinate axis along which the points spread most (the sweep axis).
int SweepAxis(int d, const VecX& p);

/// Agent indices sorted by their coordinate `axis` (ties by index).
std::vector<int> OrderAlong(int d, const VecX& p, int axis);

}  // namespace bearing_cert
