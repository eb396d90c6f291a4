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
/// A sort-and-sweep along the first coordinate; O(n log n) for spread-out points.
struct ClosestPair {
  double distance = 0;
  int i = 0, j = 0;
};
ClosestPair MinDistance(int d, const VecX& p);

/// All pairs whose distance is at most `radius` (same sweep); for certificates.
std::vector<std::pair<int, int>> PairsWithin(int d, const VecX& p, double radius);

}  // namespace bearing_cert
