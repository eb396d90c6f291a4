// The leaderless invariants (centroid and scale) enforced in deviation
// coordinates without cancellation (docs/theory.md §5.3).
#pragma once

#include <algorithm>
#include <cmath>

#include "analysis/internal/numeric.h"
#include "lib/geometry.h"
#include "lib/types.h"

namespace bearing_cert::analysis::internal {

/// The leaderless invariants p̄ and ‖r‖, enforced in deviation coordinates
/// without cancellation: δ = 1⊗m + δc, ‖r* + δc‖² = ‖r*‖² + E with
/// E = (2r* + δc)ᵀδc; the target invariants are (m_t, E_t).
struct Invariants {
  int d = 0, n = 0;
  VecX rstar;
  double R2 = 0;
  VecX m_target;
  double E_target = 0;
  VecX centroid_acc;
  double scale_acc = 0;

  /// The invariants of the target for deviations from it, and the start's own
  /// (m, E) measured at delta. The start counts as normalised when ‖m‖ ≤ tol·s*
  /// and |E| ≤ tol·‖r*‖²: the invariants enforced are then the target's (0, 0),
  /// else the start's. Returns whether it is normalised.
  bool Setup(int dim, const VecX& target, const VecX& delta, double tol, VecX* m, double* E) {
    d = dim;
    n = static_cast<int>(target.size()) / dim;
    rstar = Centered<double>(d, target);
    R2 = rstar.squaredNorm();
    centroid_acc = VecX::Zero(d);
    Measure(delta, m, E);
    const bool normalized = m->norm() <= tol * std::sqrt(R2 / n) && std::abs(*E) <= tol * R2;
    m_target = normalized ? VecX::Zero(d) : *m;
    E_target = normalized ? 0.0 : *E;
    return normalized;
  }

  void Measure(const VecX& delta, VecX* m, double* E) const {
    m->setZero(d);
    for (int i = 0; i < n; ++i) *m += delta.segment(i * d, d);
    *m /= n;
    double e = 0;
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < d; ++c) {
        const double dc = delta[i * d + c] - (*m)[c];
        e += (2.0 * rstar[i * d + c] + dc) * dc;
      }
    *E = e;
  }

  /// Projects when the defect exceeds thr·‖δ‖ (always when force).
  bool Project(VecX* delta, double thr, bool force) {
    VecX m;
    double E;
    Measure(*delta, &m, &E);
    const VecX dm = m - m_target;
    const double defect_c = dm.norm() * std::sqrt(static_cast<double>(n));
    const double defect_s = std::abs(E - E_target) / (2.0 * std::sqrt(R2));
    const double dnorm = std::exp(LogNorm(*delta));
    if (!force && std::max(defect_c, defect_s) <= thr * dnorm) return false;
    const double rho_m1 = std::expm1(0.5 * (std::log1p(E_target / R2) - std::log1p(E / R2)));
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < d; ++c) {
        const int q = i * d + c;
        const double dc = (*delta)[q] - m[c];
        (*delta)[q] = m_target[c] + dc + rho_m1 * (dc + rstar[q]);
      }
    centroid_acc += dm;
    scale_acc += (E - E_target) / ((std::sqrt(R2 + E) + std::sqrt(R2 + E_target)) * std::sqrt(static_cast<double>(n)));
    return true;
  }

  /// The same for the target invariants (m = 0, E = 0) on a polar state
  /// δ = e^z y, without ever forming δ (e^z may be far below DBL_MIN):
  /// y ← y_c + (ρ−1) y_c + [(ρ−1)e^{−z}] r*, then ‖y‖ is folded into z.
  bool ProjectPolar(VecX* y, double* z, double thr, bool force) {
    VecX m;
    double Ey;  // E/e^z = (2r* + e^z y_c)ᵀ y_c
    m.setZero(d);
    for (int i = 0; i < n; ++i) m += y->segment(i * d, d);
    m /= n;
    const double ez = std::exp(*z);
    Ey = 0;
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < d; ++c) {
        const double yc = (*y)[i * d + c] - m[c];
        Ey += (2.0 * rstar[i * d + c] + ez * yc) * yc;
      }
    const double ynorm = std::exp(LogNorm(*y));
    const double defect_c = m.norm() * std::sqrt(static_cast<double>(n));
    const double defect_s = std::abs(Ey) / (2.0 * std::sqrt(R2));
    if (!force && std::max(defect_c, defect_s) <= thr * ynorm) return false;
    const double t = ez * Ey / R2;
    const double phi = t != 0.0 ? std::expm1(-0.5 * std::log1p(t)) / t : -0.5;  // (ρ−1)/t
    const double rho_m1 = phi * t;
    const double coef_r = phi * Ey / R2;  // (ρ−1) e^{−z}
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < d; ++c) {
        const int q = i * d + c;
        const double yc = (*y)[q] - m[c];
        (*y)[q] = yc + rho_m1 * yc + coef_r * rstar[q];
      }
    centroid_acc += ez * m;
    scale_acc += ez * Ey / ((std::sqrt(R2 + ez * Ey) + std::sqrt(R2)) * std::sqrt(static_cast<double>(n)));
    const double ln_y = LogNorm(*y);
    *y /= std::exp(ln_y);
    *z += ln_y;
    return true;
  }
};

}  // namespace bearing_cert::analysis::internal
