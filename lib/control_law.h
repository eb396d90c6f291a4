// The bearing-only feedback F of (2)/(18), in the cancellation-free form of math.md §4.
#pragma once

#include <vector>

#include "lib/types.h"

namespace bearing_cert {

/// F_i = −Σ_{j∈N_i} P_{g_ij} g*_ij evaluated from the deviation δ = p − p* as
/// F_i = Σ_j P_{e_ij}(δ_j − δ_i)/‖e*_ij‖, e_ij = e*_ij + δ_j − δ_i (math.md §4).
/// Exact identity; a tiny δ keeps full relative precision. Leaders (mask true)
/// get F_i = 0. `inv_len[k]` = 1/‖e*_k‖. Templated so dual numbers give J_F.
template <typename S>
Vec<S> BearingFeedback(int d, const VecX& target, const Vec<S>& delta, const std::vector<Edge>& edges,
                       const std::vector<double>& inv_len, const std::vector<bool>& leader) {
  Vec<S> F = Vec<S>::Constant(delta.size(), S(0));
  for (size_t k = 0; k < edges.size(); ++k) {
    const int i = edges[k].i, j = edges[k].j;
    const Vec<S> diff = delta.segment(j * d, d) - delta.segment(i * d, d);
    Vec<S> e(d);
    for (int c = 0; c < d; ++c) e[c] = S(target[j * d + c] - target[i * d + c]) + diff[c];
    const S ee = e.dot(e);
    const S coef = e.dot(diff) / ee;
    const Vec<S> proj = (diff - e * coef) * S(inv_len[k]);  // P_e Δ /‖e*‖
    // Edge (i,j) contributes +proj to i (g_ij direction) and −proj to j.
    if (!leader.empty() ? !leader[i] : true) F.segment(i * d, d) += proj;
    if (!leader.empty() ? !leader[j] : true) F.segment(j * d, d) -= proj;
  }
  return F;
}

/// The textbook form F_i = −Σ_j (g*_ij − g_ij (g_ijᵀ g*_ij)) from positions p.
/// Loses relative precision as p → p* (absolute floor near 1e-16); kept as a
/// reference for tests and to show why the identity above is used.
VecX BearingFeedbackTextbook(int d, const VecX& target, const VecX& p, const std::vector<Edge>& edges,
                             const std::vector<bool>& leader);

/// 1/‖e*_k‖ for every edge of the target.
std::vector<double> InverseEdgeLengths(int d, const VecX& target, const std::vector<Edge>& edges);

}  // namespace bearing_cert
