// Certified eigenvalue bounds for large sparse symmetric matrices from one
// floating-point LDLᵀ factorisation: Sylvester's law of inertia plus Weyl's
// inequality with an a-priori bound on the factorisation's backward error
// (docs/theory.md §6.5).
#pragma once

#include <string>

#include <Eigen/Sparse>

#include "lib/bearing_laplacian.h"
#include "verify/interval.h"

namespace bearing_cert {

using SparseIMat = Eigen::SparseMatrix<Interval>;

/// The sparse bearing Laplacian (weighted by w) enclosed entrywise, for the
/// exact doubles p: BearingLaplacianSparse<Interval> computed in FastInterval
/// inside one IntervalRoundingScope (bit-identical, without a rounding-mode
/// switch per operation).
SparseIMat BearingLaplacianEnclosure(int d, const VecX& p, const std::vector<Edge>& edges, Weighting w);

/// What one inertia test proved.
struct InertiaCertificate {
  /// True: every symmetric X in the enclosure has at most `allowed` eigenvalues
  /// below `bound`, i.e. λ_{allowed+1}(X) ≥ bound.
  bool proven = false;
  double sigma = 0;    ///< the shift of the factorised matrix mid(A) − σI
  double epsilon = 0;  ///< certified ‖(X − σI) − L̃D̃L̃ᵀ‖₂ ≤ epsilon for every X in the enclosure
  double bound = 0;    ///< σ − epsilon, rounded down (meaningful when proven)
  int allowed = 0;     ///< the eigenvalues allowed below the bound (the known null space)
  int negative = -1;   ///< entries of D̃ that are ≤ 0 (−1: the factorisation failed)
  double min_abs_pivot = 0;
  long long nnz_factor = 0;  ///< nonzeros of L̃ (strictly lower)
  int max_row_count = 0;     ///< the longest row of L̃: the c of γ_{c+2}
  double seconds = 0;
  std::string reason;  ///< why not proven (empty when proven)
};

/// Proves λ_{allowed+1}(X) ≥ σ − ε for every symmetric X whose entries lie in
/// the (symmetric, lower triangle read) interval matrix A. A floating LDLᵀ of
/// P(mid(A) − σI)Pᵀ (AMD order, 1×1 pivots, round to nearest) has as many
/// negative eigenvalues as D̃ has negative entries (Sylvester); Weyl moves each
/// eigenvalue by at most ε = ‖rad‖∞ + γ_{c+2}‖|L̃||D̃||L̃ᵀ|‖∞ + (underflow), so if
/// D̃ has at least N − allowed positive entries the claim holds. False means
/// "not proven", never the opposite claim.
InertiaCertificate ProveEigenvaluesAbove(const SparseIMat& A, double sigma, int allowed);

/// The same for λ_max: proves λ_max(X) ≤ bound = σ + ε (by ProveEigenvaluesAbove(−A, −σ, 0)).
InertiaCertificate ProveLargestBelow(const SparseIMat& A, double sigma);

}  // namespace bearing_cert
