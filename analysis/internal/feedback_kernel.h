// Allocation-free evaluation of the cancellation-free feedback F(δ) of
// lib/control_law.h (math.md §4), for the integrator's inner loop, plus a
// small forward-mode dual number for J_F·v. Same formula as
// BearingFeedback<S>; tests/analysis/feedback_kernel_test.cc checks that the
// two agree (double and dual) on every bundled formation.
#pragma once

#include <cmath>
#include <vector>

#include "lib/control_law.h"
#include "lib/formation.h"
#include "lib/types.h"

namespace bearing_cert::analysis::internal {

/// A forward-mode dual number v + e·ε, ε² = 0: enough arithmetic for the kernel.
struct Dual {
  double v = 0, e = 0;
  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: implicit like a scalar
  Dual(double value, double eps) : v(value), e(eps) {}
  Dual& operator+=(const Dual& o) { v += o.v; e += o.e; return *this; }
  Dual& operator-=(const Dual& o) { v -= o.v; e -= o.e; return *this; }
};
inline Dual operator+(Dual x, const Dual& y) { return x += y; }
inline Dual operator-(Dual x, const Dual& y) { return x -= y; }
inline Dual operator*(const Dual& x, const Dual& y) { return {x.v * y.v, x.e * y.v + x.v * y.e}; }
inline Dual operator/(const Dual& x, const Dual& y) {
  return {x.v / y.v, (x.e * y.v - x.v * y.e) / (y.v * y.v)};
}
/// x^p for x > 0.
inline Dual PowPositive(const Dual& x, double p) {
  const double xp = std::pow(x.v, p);
  return {xp, p * xp / x.v * x.e};
}
inline double PowPositive(double x, double p) { return std::pow(x, p); }
inline double Value(double x) { return x; }
inline double Value(const Dual& x) { return x.v; }

/// What the kernel needs, prepared once per formation: the target edge
/// vectors e*_k, 1/‖e*_k‖, endpoints and the leader mask.
struct FeedbackKernel {
  int d = 0;
  int n = 0;
  std::vector<int> ei, ej;
  std::vector<double> estar;    ///< m × d, row-major
  std::vector<double> inv_len;  ///< 1/‖e*_k‖
  std::vector<char> moves;      ///< 1 for followers (every agent when leaderless)
  /// Exponent of the per-edge power law: 1 is the paper's F; α < 1 gives
  /// the finite-time baseline Σ ‖t_k‖^{α−1} t_k (analysis/baselines.h).
  double alpha = 1.0;

  explicit FeedbackKernel(const Formation& f, double edge_alpha = 1.0) : d(f.d), n(f.n()), alpha(edge_alpha) {
    const int m = f.m();
    ei.resize(m);
    ej.resize(m);
    estar.resize(static_cast<size_t>(m) * d);
    inv_len = InverseEdgeLengths(f.d, f.target, f.edges);
    for (int k = 0; k < m; ++k) {
      ei[k] = f.edges[k].i;
      ej[k] = f.edges[k].j;
      for (int c = 0; c < d; ++c) estar[k * d + c] = f.target[ej[k] * d + c] - f.target[ei[k] * d + c];
    }
    const std::vector<bool> mask = f.leader_mask();
    moves.assign(n, 1);
    for (int i = 0; i < n; ++i) moves[i] = mask[i] ? 0 : 1;
  }

  /// F(δ) into out (size dn). F_i = Σ_j P_{e_ij}(δ_j − δ_i)/‖e*_ij‖; leaders 0.
  template <typename S>
  void Eval(const S* delta, S* out) const {
    if (d == 2) return EvalD<S, 2>(delta, out);
    if (d == 3) return EvalD<S, 3>(delta, out);
    return EvalD<S, 0>(delta, out);
  }

  /// The kernel with the dimension fixed at compile time (D = 0: run time).
  template <typename S, int D>
  void EvalD(const S* delta, S* out) const {
    const int dd = D > 0 ? D : d;
    const int dn = n * dd;
    for (int q = 0; q < dn; ++q) out[q] = S(0.0);
    S diff[D > 0 ? D : 64], e[D > 0 ? D : 64];
    const int m = static_cast<int>(ei.size());
    for (int k = 0; k < m; ++k) {
      const S* di = delta + ei[k] * dd;
      const S* dj = delta + ej[k] * dd;
      const double* es = &estar[static_cast<size_t>(k) * dd];
      S ee(0.0), ed(0.0);
      for (int c = 0; c < dd; ++c) {
        diff[c] = dj[c] - di[c];
        e[c] = diff[c] + S(es[c]);
        ee += e[c] * e[c];
        ed += e[c] * diff[c];
      }
      const S coef = ed / ee;
      S scale(inv_len[k]);
      if (alpha != 1.0) {
        // ‖t_k‖^{α−1} with t_k = P_e Δ/‖e*‖; t_k = 0 contributes nothing.
        S tt(0.0);
        for (int c = 0; c < dd; ++c) {
          const S t = (diff[c] - e[c] * coef) * scale;
          tt += t * t;
        }
        if (Value(tt) == 0.0) continue;
        scale = scale * PowPositive(tt, 0.5 * (alpha - 1.0));
      }
      S* Fi = out + ei[k] * dd;
      S* Fj = out + ej[k] * dd;
      const bool mi = moves[ei[k]] != 0, mj = moves[ej[k]] != 0;
      for (int c = 0; c < dd; ++c) {
        const S proj = (diff[c] - e[c] * coef) * scale;
        if (mi) Fi[c] += proj;
        if (mj) Fj[c] -= proj;
      }
    }
  }

  /// F(δ) and the directional derivative J_F(δ)·v by one dual evaluation.
  void EvalWithDerivative(const VecX& delta, const VecX& v, VecX* F, VecX* JFv) const {
    const int dn = n * d;
    thread_local std::vector<Dual> x, y;
    x.resize(dn);
    y.resize(dn);
    for (int q = 0; q < dn; ++q) x[q] = Dual(delta[q], v[q]);
    Eval(x.data(), y.data());
    F->resize(dn);
    JFv->resize(dn);
    for (int q = 0; q < dn; ++q) {
      (*F)[q] = y[q].v;
      (*JFv)[q] = y[q].e;
    }
  }
};

}  // namespace bearing_cert::analysis::internal
