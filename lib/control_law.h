// The bearing-only feedback F of (2)/(18), in the cancellation-free form of
// docs/theory.md §4: the one implementation, for any scalar type (double in
// the integrator, the dual number of lib/dual.h for J_F·v, intervals for
// enclosures, Eigen's AutoDiffScalar in the tests).
#pragma once

#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "lib/dual.h"
#include "lib/formation.h"
#include "lib/types.h"

namespace bearing_cert {

namespace internal {
/// True when PowPositive(S, double) exists (double, Dual): the per-edge power
/// α ≠ 1 of the finite-time baseline needs it; other scalar types evaluate α = 1 only.
template <typename S, typename = void>
struct HasPowPositive : std::false_type {};
template <typename S>
struct HasPowPositive<S, std::void_t<decltype(PowPositive(std::declval<const S&>(), 0.0))>> : std::true_type {};
}  // namespace internal

/// F_i = −Σ_{j∈N_i} P_{g_ij} g*_ij evaluated from the deviation δ = p − p* as
/// F_i = Σ_j P_{e_ij}(δ_j − δ_i)/‖e*_ij‖, e_ij = e*_ij + δ_j − δ_i (docs/theory.md §4).
/// Exact identity; a tiny δ keeps full relative precision. Leaders get F_i = 0.
/// Allocation-free: what the formula needs of the target (e*_k, 1/‖e*_k‖,
/// endpoints, leader mask) is prepared once per formation.
struct FeedbackKernel {
  int d = 0;
  int n = 0;
  std::vector<int> ei, ej;
  std::vector<double> estar;    ///< m × d, row-major
  std::vector<double> inv_len;  ///< 1/‖e*_k‖
  std::vector<char> moves;      ///< 1 for followers (every agent when leaderless)
  /// Exponent of the per-edge power law: 1 is the paper's F; α < 1 gives
  /// the finite-time baseline Σ ‖t_k‖^{α−1} t_k (analysis/baselines.h).
  /// α ≠ 1 needs PowPositive(S, double) (double, Dual).
  double alpha = 1.0;

  /// `leader` empty: leaderless. @throws std::invalid_argument for d outside [1, 64].
  FeedbackKernel(int d, const VecX& target, const std::vector<Edge>& edges, const std::vector<bool>& leader,
                 double edge_alpha = 1.0);
  explicit FeedbackKernel(const Formation& f, double edge_alpha = 1.0);

  /// F(δ) into out (size dn). F_i = Σ_j P_{e_ij}(δ_j − δ_i)/‖e*_ij‖; leaders 0.
  template <typename S>
  void Eval(const S* delta, S* out) const {
    if (d == 2) return EvalD<S, 2>(delta, out);
    if (d == 3) return EvalD<S, 3>(delta, out);
    return EvalD<S, 0>(delta, out);
  }

  /// F(δ) of an Eigen vector.
  template <typename S>
  Vec<S> operator()(const Vec<S>& delta) const {
    Vec<S> F(delta.size());
    Eval(delta.data(), F.data());
    return F;
  }

  /// The kernel with the dimension fixed at compile time (D = 0: run time).
  template <typename S, int D>
  void EvalD(const S* delta, S* out) const {
    EvalWith<S, D>(delta, out, StoredTarget<S>{this});
  }

  /// The target as this kernel stores it: e*_k and 1/‖e*_k‖ rounded to double.
  template <typename S>
  struct StoredTarget {
    const FeedbackKernel* k;
    S estar(int edge, int c) const { return S(k->estar[static_cast<size_t>(edge) * k->d + c]); }
    S inv_len(int edge) const { return S(k->inv_len[edge]); }
  };

  /// The one formula, with the target's e*_k and 1/‖e*_k‖ supplied by `ref`
  /// (ref.estar(k, c), ref.inv_len(k), of any type R with S + R and S * R):
  /// doubles for simulation (StoredTarget), enclosures of the exact values for
  /// certificates (verify/trajectory.cc), where the rounded doubles would be
  /// a slightly different target.
  template <typename S, int D, typename Ref>
  void EvalWith(const S* delta, S* out, const Ref& ref) const {
    const int dd = D > 0 ? D : d;
    const int dn = n * dd;
    for (int q = 0; q < dn; ++q) out[q] = S(0.0);
    S diff[D > 0 ? D : 64], e[D > 0 ? D : 64];
    const int m = static_cast<int>(ei.size());
    if constexpr (!internal::HasPowPositive<S>::value) {
      if (alpha != 1.0)
        throw std::invalid_argument("FeedbackKernel: alpha != 1 needs PowPositive for this scalar type");
    }
    for (int k = 0; k < m; ++k) {
      const S* di = delta + ei[k] * dd;
      const S* dj = delta + ej[k] * dd;
      S ee(0.0), ed(0.0);
      for (int c = 0; c < dd; ++c) {
        diff[c] = dj[c] - di[c];
        e[c] = diff[c] + ref.estar(k, c);
        ee += e[c] * e[c];
        ed += e[c] * diff[c];
      }
      const S coef = ed / ee;
      S scale = S(0.0) + ref.inv_len(k);
      if constexpr (internal::HasPowPositive<S>::value) {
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
  void EvalWithDerivative(const VecX& delta, const VecX& v, VecX* F, VecX* JFv) const;
};

/// The textbook form F_i = −Σ_j (g*_ij − g_ij (g_ijᵀ g*_ij)) from positions p.
/// Loses relative precision as p → p* (absolute floor near 1e-16); kept as the
/// independent reference of the tests and to show why the kernel's identity is used.
VecX BearingFeedbackTextbook(int d, const VecX& target, const VecX& p, const std::vector<Edge>& edges,
                             const std::vector<bool>& leader);

/// 1/‖e*_k‖ for every edge of the target.
std::vector<double> InverseEdgeLengths(int d, const VecX& target, const std::vector<Edge>& edges);

}  // namespace bearing_cert
