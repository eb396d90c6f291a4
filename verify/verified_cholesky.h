// Verified positive definiteness in plain floating point (Rump 2006).
#pragma once

#include "lib/types.h"
#include "verify/interval.h"

namespace bearing_cert {

/// Outcome of a verified positive-definiteness test.
struct PdCertificate {
  bool proven = false;    ///< true: every symmetric X in the enclosure has λ_min(X) > sigma
  double rump_c = 0;      ///< the diagonal shift of Rump's bound that was subtracted
  double radius = 0;      ///< the entrywise radius of the enclosure
  int failed_pivot = -1;  ///< first non-positive pivot when !proven
};

/// Proves λ_min(X) > sigma for every symmetric X in the interval matrix A,
/// via Rump's bound (libraries.md): subtract sigma and
/// c ≥ ½γ_{2(N+1)}tr(A) + 4ηN(2(N+1) + max a_ii) + N·r from the diagonal of
/// mid(A), rounding down, and run a round-to-nearest Cholesky; every pivot > 0
/// proves the claim. False means "not proven", never "not positive definite".
PdCertificate ProveMinEigenvalueAbove(const IMat& A, double sigma);

}  // namespace bearing_cert
