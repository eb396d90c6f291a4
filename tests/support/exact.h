// Exact rational recomputations (GMP) for tests: the rank of B* for the exact
// input doubles by plain Gaussian elimination over Q, and exact null vectors.
#pragma once

#include <vector>

#include <gmpxx.h>

#include "lib/formation.h"
#include "tests/support/high_precision.h"

namespace bc_test {

using QMatrix = std::vector<std::vector<mpq_class>>;

/// The edge-scaled bearing Laplacian Σ_k H̄ᵀ((e_kᵀe_k)I − e_k e_kᵀ)H̄ over Q,
/// which has the same null space as B* (every edge term is multiplied by the
/// positive ‖e_k‖²), built from the exact doubles.
inline QMatrix ExactScaledLaplacian(const bearing_cert::Formation& f) {
  const int d = f.d, dn = d * f.n();
  QMatrix K(dn, std::vector<mpq_class>(dn, 0));
  std::vector<mpq_class> e(d);
  for (const auto& k : f.edges) {
    mpq_class ee = 0;
    for (int c = 0; c < d; ++c) {
      e[c] = mpq_class(f.target[k.j * d + c]) - mpq_class(f.target[k.i * d + c]);
      ee += e[c] * e[c];
    }
    for (int r = 0; r < d; ++r)
      for (int c = 0; c < d; ++c) {
        const mpq_class v = (r == c ? ee : mpq_class(0)) - e[r] * e[c];
        K[k.i * d + r][k.i * d + c] += v;
        K[k.j * d + r][k.j * d + c] += v;
        K[k.i * d + r][k.j * d + c] -= v;
        K[k.j * d + r][k.i * d + c] -= v;
      }
  }
  return K;
}

/// Rank over Q by Gaussian elimination with exact rationals.
inline int ExactRank(QMatrix a) {
  const int rows = static_cast<int>(a.size());
  if (rows == 0) return 0;
  const int cols = static_cast<int>(a[0].size());
  int rank = 0;
  for (int c = 0; c < cols && rank < rows; ++c) {
    int piv = -1;
    for (int r = rank; r < rows; ++r)
      if (a[r][c] != 0) {
        piv = r;
        break;
      }
    if (piv < 0) continue;
    std::swap(a[piv], a[rank]);
    for (int r = rank + 1; r < rows; ++r) {
      if (a[r][c] == 0) continue;
      const mpq_class fct = a[r][c] / a[rank][c];
      for (int k = c; k < cols; ++k) a[r][k] -= fct * a[rank][k];
    }
    ++rank;
  }
  return rank;
}

/// rank B* over Q for the exact input doubles.
inline int ExactBearingRank(const bearing_cert::Formation& f) { return ExactRank(ExactScaledLaplacian(f)); }

/// True when B* v = 0 exactly, for v given as decimal rational strings.
inline bool ExactlyInKernel(const bearing_cert::Formation& f, const std::vector<std::string>& v_str) {
  const int dn = f.d * f.n();
  if (static_cast<int>(v_str.size()) != dn) return false;
  std::vector<mpq_class> v(dn);
  for (int i = 0; i < dn; ++i) {
    v[i] = mpq_class(v_str[i]);
    v[i].canonicalize();
  }
  const QMatrix K = ExactScaledLaplacian(f);
  for (int r = 0; r < dn; ++r) {
    mpq_class s = 0;
    for (int c = 0; c < dn; ++c) s += K[r][c] * v[c];
    if (s != 0) return false;
  }
  return true;
}

/// True when v ∉ span{1⊗I_d, p*} (exact).
inline bool OutsideTrivialSpan(const bearing_cert::Formation& f, const std::vector<std::string>& v_str) {
  const int d = f.d, n = f.n(), dn = d * n;
  QMatrix rows(d + 1, std::vector<mpq_class>(dn, 0));
  for (int c = 0; c < d; ++c)
    for (int i = 0; i < n; ++i) rows[c][i * d + c] = 1;
  for (int i = 0; i < dn; ++i) rows[d][i] = mpq_class(f.target[i]);
  const int base = ExactRank(rows);
  std::vector<mpq_class> v(dn);
  for (int i = 0; i < dn; ++i) {
    v[i] = mpq_class(v_str[i]);
    v[i].canonicalize();
  }
  rows.push_back(v);
  return ExactRank(rows) == base + 1;
}

/// rank of the follower block of B* over Q (same null space as the follower
/// block of the edge-scaled matrix: xᵀB_ff x = Σ_k ‖P_k(x_j − x_i)‖² with x = 0
/// at the leaders, and each term is scaled by a positive ‖e_k‖²).
inline int ExactFollowerRank(const bearing_cert::Formation& f) {
  const QMatrix K = ExactScaledLaplacian(f);
  const std::vector<int> ff = f.follower_coordinates();
  QMatrix sub(ff.size(), std::vector<mpq_class>(ff.size(), 0));
  for (size_t r = 0; r < ff.size(); ++r)
    for (size_t c = 0; c < ff.size(); ++c) sub[r][c] = K[ff[r]][ff[c]];
  return ExactRank(sub);
}

/// The 50-digit spectrum with exact zeros: where exact elimination proves
/// λ_{d+2} = 0 (rank deficient) or λ_min(B_ff) = 0 (singular follower block),
/// the value is set to exactly 0 instead of the recomputation's ±1e-46·‖B‖,
/// which a huge gain would otherwise amplify past the certificate's (correct)
/// enclosure.
inline HpSpectrum ComputeHpSpectrumExact(const bearing_cert::Formation& f) {
  HpSpectrum s = ComputeHpSpectrum(f);
  if (ExactBearingRank(f) < f.d * f.n() - f.d - 1) s.lambda_d2 = s.lambda_w = 0;
  if (f.leader_follower() && ExactFollowerRank(f) < static_cast<int>(f.follower_coordinates().size()))
    s.lambda_ff = s.lambda_w_ff = 0;
  return s;
}

}  // namespace bc_test
