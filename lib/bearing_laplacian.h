// The incidence matrix, the bearing Laplacian B and its weighted form B_w,
// written once for any scalar type (double, interval, rational, dual).
#pragma once

#include <algorithm>
#include <utility>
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

/// Sparse bearing Laplacian, same entries as BearingLaplacianDense, assembled
/// column by column in O(m d²) (no triplet sort): each edge's block is computed
/// once; block (i,i) sums the blocks of i's edges, block (j,i) is minus the sum
/// over the edges between i and j, in the order the edges are listed.
template <typename S>
Eigen::SparseMatrix<S> BearingLaplacianSparse(int d, const Vec<S>& p, const std::vector<Edge>& edges,
                                              Weighting w = Weighting::kUnit) {
  const Eigen::Index dn = p.size();
  const int n = d > 0 ? static_cast<int>(dn / d) : 0;
  std::vector<Mat<S>> blocks;
  blocks.reserve(edges.size());
  ForEachEdgeBlock<S>(d, p, edges, w, [&](int, int, const Mat<S>& P) { blocks.push_back(P); });
  // For each agent: (neighbour, edge index), sorted by neighbour then edge.
  // and each agent's incident edges (no self-loops) in the order of the list.
  std::vector<std::vector<std::pair<int, int>>> around(static_cast<size_t>(n));
  std::vector<std::vector<int>> incident(static_cast<size_t>(n));
  for (size_t k = 0; k < edges.size(); ++k) {
    const int i = edges[k].i, j = edges[k].j, kk = static_cast<int>(k);
    around[static_cast<size_t>(i)].emplace_back(j, kk);
    around[static_cast<size_t>(j)].emplace_back(i, kk);
    if (i != j) {
      incident[static_cast<size_t>(i)].push_back(kk);
      incident[static_cast<size_t>(j)].push_back(kk);
    }
  }
  Eigen::VectorXi per_column(dn);
  for (int i = 0; i < n; ++i) {
    auto& a = around[static_cast<size_t>(i)];
    std::sort(a.begin(), a.end());
    int distinct = 0;
    bool self = false;
    for (size_t t = 0; t < a.size(); ++t) {
      if (t == 0 || a[t].first != a[t - 1].first) ++distinct;
      self = self || a[t].first == i;
    }
    for (int c = 0; c < d; ++c) per_column[i * d + c] = (distinct + (self ? 0 : 1)) * d;
  }
  Eigen::SparseMatrix<S> B(dn, dn);
  B.reserve(per_column);
  std::vector<S> diag(static_cast<size_t>(d), S(0)), off(static_cast<size_t>(d), S(0));
  for (int i = 0; i < n; ++i) {
    const auto& a = around[static_cast<size_t>(i)];
    for (int c = 0; c < d; ++c) {
      // Block (i,i), column c: Σ over i's edges (a self-loop's ±P cancel).
      std::fill(diag.begin(), diag.end(), S(0));
      for (int k : incident[static_cast<size_t>(i)])  // in the order of the edge list
        for (int r = 0; r < d; ++r) diag[static_cast<size_t>(r)] += blocks[static_cast<size_t>(k)](r, c);
      bool diag_done = false;
      auto emit_diag = [&] {
        for (int r = 0; r < d; ++r) B.insert(i * d + r, i * d + c) = diag[static_cast<size_t>(r)];
        diag_done = true;
      };
      // Row blocks in increasing agent order: each neighbour's group of edges.
      for (size_t t = 0; t < a.size();) {
        const int j = a[t].first;
        size_t end = t;
        while (end < a.size() && a[end].first == j) ++end;
        if (!diag_done && j >= i) emit_diag();
        if (j != i) {
          std::fill(off.begin(), off.end(), S(0));
          for (size_t q = t; q < end; ++q)
            for (int r = 0; r < d; ++r) off[static_cast<size_t>(r)] -= blocks[static_cast<size_t>(a[q].second)](r, c);
          for (int r = 0; r < d; ++r) B.insert(j * d + r, i * d + c) = off[static_cast<size_t>(r)];
        }
        t = end;
      }
      if (!diag_done) emit_diag();
    }
  }
  B.makeCompressed();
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
