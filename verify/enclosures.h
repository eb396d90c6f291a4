// Certified enclosures [lower, upper] of the spectral quantities.
#pragma once

#include <string>

#include "lib/formation.h"
#include "lib/spectrum.h"
#include "verify/interval.h"

namespace bearing_cert {

/// Limits of the enclosure computation.
struct EnclosureOptions {
  using Path = SolverPath;
  /// kDense: verified dense Cholesky (Rump's bound, O(dn³)); kSparse: sparse
  /// LDLᵀ inertia (verify/inertia.h, O(nnz(L))); kAuto: dense up to
  /// max_dense_dim, sparse above.
  Path path = Path::kAuto;
  /// Measured on random 3D formations: the two take the same time at dn = 24
  /// (2 ms), and sparse is faster above (2.5x at dn = 48, 24x at dn = 600).
  int max_dense_dim = 24;
  /// Also bound ‖B*‖ from above by an inertia test of σI − B* (one more
  /// factorisation); otherwise by min(Gershgorin, ‖H‖²), since B* ⪯ HᵀH ⊗ I_d.
  bool tight_norm = true;
  /// Sparse path: λ_{d+2}(B*_w) and λ_min((B*_w)_ff) by their own LDLᵀ
  /// inertia test; otherwise (and always when the estimate was not solved
  /// for, SpectrumResult::weighted_from_unweighted) by B*_w ⪰ B*/max‖e*_k‖
  /// below and a Rayleigh quotient above: certified, but wider.
  bool tight_weighted = true;
};

/// A certified enclosure: the exact value lies in [lower, upper].
struct Enclosure {
  Interval range{0.0};
  bool tight = false;  ///< both bounds come from a proof, not a trivial fallback
  std::string method;  ///< how each end was proven
  double lower() const { return range.lower(); }
  double upper() const { return range.upper(); }
};

/// Enclosures of λ_{d+2}(B*), λ_{d+2}(B*_w), λ_min(B*_ff), λ_min((B*_w)_ff), ‖H‖², ‖B*‖.
struct SpectralEnclosures {
  Enclosure lambda_d2, lambda_w, lambda_ff, lambda_w_ff, H_norm2, B_norm;
  bool has_ff = false;
};

/// Dense path: lower bounds by verified positive definiteness of the exactly
/// deflated matrix B* + cN − σI (docs/theory.md §6.2, Rump's bound). Sparse
/// path: lower bounds by the inertia of one LDLᵀ of B* − σI (§6.5), with the
/// d+1 trivial zero eigenvalues allowed below σ. Upper bounds by Rayleigh
/// quotients in interval arithmetic (λ_max: by inertia). `estimate` supplies the floating-point
/// eigenpairs the bounds start from; it need not be accurate for soundness.
SpectralEnclosures EncloseSpectrum(const Formation& f, const SpectrumResult& estimate,
                                   const EnclosureOptions& options = {});

}  // namespace bearing_cert
