// The incidence matrix, the bearing Laplacian B and its weighted form B_w,
// written once for any scalar type (double, interval, rational, dual).
#pragma once

#include <vector>

#include <Eigen/Sparse>

#include "lib/types.h"

namespace bearing_cert {

/// Which edge weight multiplies P_{g_k} in H̄ᵀ diag(w_k P_{g_k}) H̄.
enum class Weighting {
  kUnit,           ///< B of the paper (§II): w_k = 1
  kInverseLength,  ///< B_w of docs/theory.md §4: w_k = 1/‖e_k‖ (linearisation of F)
  kSquaredLength,  ///< ‖e_k‖² P_{g_k} = ‖e_k‖² I − e_k e_kᵀ: same null space, polynomial entries
};

/// Incidence matrix H ∈ R^{m×n}: row k has −1 at the tail i, +1 at the head j.
Eigen::SparseMatrix<double> IncidenceMatrix(int n, const std::vector<Edge>& edges);

/// Graph Laplacian HᵀH (n×n), whose largest eigenvalue is ‖H‖² = ‖H̄‖².
Eigen::SparseMatrix<double> GraphLaplacian(int n, const std::vector<Edge>& edges);

/// The weighted d×d edge block w·P_e for edge vector e.
/// @note P_x = I − x xᵀ/(xᵀx) (paper §II).
template <typename S>
Mat<S> EdgeBlock(const Vec<S>& e, Weighting w) {
  using std::sqrt;
  const int d = static_cast<int>(e.size());
  const S ee = e.dot(e);
  Mat<S> blk(d, d);
  for (int r = 0; r < d; ++r)
    for (int c = 0; c < d; ++c) {
      const S id = S(r == c ? 1 : 0);
      switch (w) {
        case Weighting::kUnit: blk(r, c) = id - e[r] * e[c] / ee; break;
        case Weighting::kInverseLength: blk(r, c) = (id - e[r] * e[c] / ee) / sqrt(ee); break;
        case Weighting::kSquaredLength: blk(r, c) = id * ee - e[r] * e[c]; break;
      }
    }
  return blk;
}

/// Calls visit(i, j, block) for every edge with its weighted projector block.
template <typename S, typename Visit>
void ForEachEdgeBlock(int d, const Vec<S>& p, const std::vector<Edge>& edges, Weighting w, Visit&& visit) {
  for (const Edge& k : edges) {
    const Vec<S> e = p.segment(k.j * d, d) - p.segment(k.i * d, d);
    visit(k.i, k.j, EdgeBlock<S>(e, w));
  }
}

/// Dense bearing Laplacian B(G, p) ∈ R^{dn×dn} (paper §II, Lemma 1).
/// Block (i,i) = Σ_j w P_{g_ij}, block (i,j) = −w P_{g_ij} for an edge.
template <typename S>
Mat<S> BearingLaplacianDense(int d, const Vec<S>& p, const std::vector<Edge>& edges, Weighting w = Weighting::kUnit) {
  const Eigen::Index dn = p.size();
  Mat<S> B = Mat<S>::Constant(dn, dn, S(0));
  ForEachEdgeBlock<S>(d, p, edges, w, [&](int i, int j, const Mat<S>& P) {
    B.block(i * d, i * d, d, d) += P;
    B.block(j * d, j * d, d, d) += P;
    B.block(i * d, j * d, d, d) -= P;
    B.block(j * d, i * d, d, d) -= P;
  });
  return B;
}

/// Sparse bearing Laplacian, same entries as BearingLaplacianDense.
template <typename S>
Eigen::SparseMatrix<S> BearingLaplacianSparse(int d, const Vec<S>& p, const std::vector<Edge>& edges,
                                              Weighting w = Weighting::kUnit) {
  const Eigen::Index dn = p.size();
  std::vector<Eigen::Triplet<S>> t;
  t.reserve(edges.size() * 4 * d * d);
  ForEachEdgeBlock<S>(d, p, edges, w, [&](int i, int j, const Mat<S>& P) {
    for (int r = 0; r < d; ++r)
      for (int c = 0; c < d; ++c) {
        t.emplace_back(i * d + r, i * d + c, P(r, c));
        t.emplace_back(j * d + r, j * d + c, P(r, c));
        t.emplace_back(i * d + r, j * d + c, -P(r, c));
        t.emplace_back(j * d + r, i * d + c, -P(r, c));
      }
  });
  Eigen::SparseMatrix<S> B(dn, dn);
  B.setFromTriplets(t.begin(), t.end());
  return B;
}

/// Principal submatrix on the given (ascending) coordinate indices, e.g. the
/// follower block B_ff of (1).
template <typename S>
Mat<S> PrincipalSubmatrix(const Mat<S>& B, const std::vector<int>& idx) {
  const Eigen::Index k = static_cast<Eigen::Index>(idx.size());
  Mat<S> out(k, k);
  for (Eigen::Index r = 0; r < k; ++r)
    for (Eigen::Index c = 0; c < k; ++c) out(r, c) = B(idx[r], idx[c]);
  return out;
}

/// Sparse principal submatrix on the given (ascending) coordinate indices.
template <typename S>
Eigen::SparseMatrix<S> PrincipalSubmatrix(const Eigen::SparseMatrix<S>& B, const std::vector<int>& idx) {
  std::vector<int> map(static_cast<size_t>(B.rows()), -1);
  for (size_t k = 0; k < idx.size(); ++k) map[idx[k]] = static_cast<int>(k);
  std::vector<Eigen::Triplet<S>> t;
  for (int c = 0; c < B.outerSize(); ++c) {
    if (map[c] < 0) continue;
    for (typename Eigen::SparseMatrix<S>::InnerIterator it(B, c); it; ++it)
      if (map[it.row()] >= 0) t.emplace_back(map[it.row()], map[c], it.value());
  }
  const int k = static_cast<int>(idx.size());
  Eigen::SparseMatrix<S> out(k, k);
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

}  // namespace bearing_cert
