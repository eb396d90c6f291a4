// Certified enclosures [lower, upper] of the spectral quantities.
#pragma once

#include <string>

#include "lib/formation.h"
#include "lib/spectrum.h"
#include "verify/interval.h"

namespace bearing_cert {

/// Limits of the enclosure computation.
struct EnclosureOptions {
  /// Largest dn for the verified dense Cholesky (O(dn³)); above it the lower
  /// bounds of λ_{d+2} and λ_min(B_ff) fall back to the trivial 0.
  int max_dense_dim = 1800;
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

/// Lower bounds by verified positive definiteness of the exactly deflated
/// matrix B* + cN − σI (docs/theory.md §6.2, Rump's bound), upper bounds by Rayleigh
/// quotients in interval arithmetic. `estimate` supplies the floating-point
/// eigenpairs the bounds start from; it need not be accurate for soundness.
SpectralEnclosures EncloseSpectrum(const Formation& f, const SpectrumResult& estimate,
                                   const EnclosureOptions& options = {});

}  // namespace bearing_cert
