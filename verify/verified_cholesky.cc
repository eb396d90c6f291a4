#include "verify/verified_cholesky.h"

#include <cmath>
#include <limits>

namespace bearing_cert {

PdCertificate ProveMinEigenvalueAbove(const IMat& A, double sigma) {
  PdCertificate cert;
  const Eigen::Index N = A.rows();
  if (N == 0) {
    cert.proven = true;
    return cert;
  }
  const double u = std::ldexp(1.0, -53), eta = std::ldexp(1.0, -1075);
  if (!(4.0 * (N + 1) * u < 1)) return cert;
  // Midpoint with sigma subtracted (diagonal rounded down), and the radius r
  // covering both the enclosure's width and the midpoint rounding; all of it
  // in one upward rounding scope (one mode switch, not several per entry),
  // which ends before the Cholesky: Rump's bound is for round to nearest.
  MatX M(N, N);
  {
    using FI = FastInterval;
    IntervalRoundingScope scope;
    double r = 0;
    for (Eigen::Index i = 0; i < N; ++i)
      for (Eigen::Index j = 0; j < N; ++j) {
        FI a = Unprotect(A(i, j));
        if (i == j) a -= FI(sigma);
        // Any float works as the midpoint (the radius is taken from it); not
        // Boost's median, which switches the mode to nearest and back.
        const double m = 0.5 * a.lower() + 0.5 * a.upper();
        M(i, j) = m;
        r = std::max(r, RadiusAbout(a, m));  // e.g. [−1e-20, 1] with m = 0.5
      }
    // Symmetrise: the enclosure must contain X for the exact symmetric matrix;
    // using (M_ij + M_ji)/2 would need its own error term, so take the mean and
    // widen r by the half difference.
    double extra = 0;
    for (Eigen::Index i = 0; i < N; ++i)
      for (Eigen::Index j = i + 1; j < N; ++j) {
        if (M(i, j) == M(j, i)) continue;
        const FI mean = (FI(M(i, j)) + FI(M(j, i))) / FI(2.0);
        const double m = 0.5 * mean.lower() + 0.5 * mean.upper();
        const FI d1 = FI(m) - FI(M(i, j)), d2 = FI(m) - FI(M(j, i));
        extra = std::max(extra, std::max(boost::numeric::norm(d1), boost::numeric::norm(d2)));
        M(i, j) = M(j, i) = m;
      }
    r = (FI(r) + FI(extra)).upper();
    cert.radius = r;
    FI trace(0.0);
    double max_diag = 0;
    for (Eigen::Index i = 0; i < N; ++i) {
      if (M(i, i) < 0) return cert;  // a_ii ≥ 0 is a hypothesis of the bound
      trace += FI(M(i, i));
      max_diag = std::max(max_diag, M(i, i));
    }
    const FI IN(static_cast<double>(N));
    const FI k2 = FI(2.0) * (IN + FI(1.0));
    const FI gamma = k2 * FI(u) / (FI(1.0) - k2 * FI(u));
    const FI c = FI(0.5) * gamma * trace + FI(4.0) * FI(eta) * IN * (k2 + FI(max_diag)) + IN * FI(r);
    cert.rump_c = c.upper();
    for (Eigen::Index i = 0; i < N; ++i) M(i, i) = (FI(M(i, i)) - FI(cert.rump_c)).lower();
  }
  // Plain right-looking Cholesky, round to nearest, no contraction
  // (-ffp-contract=off is set project-wide).
  for (Eigen::Index k = 0; k < N; ++k) {
    double piv = M(k, k);
    for (Eigen::Index s = 0; s < k; ++s) piv -= M(k, s) * M(k, s);
    if (!(piv > 0) || !std::isfinite(piv)) {
      cert.failed_pivot = static_cast<int>(k);
      return cert;
    }
    const double lkk = std::sqrt(piv);
    M(k, k) = lkk;
    for (Eigen::Index i = k + 1; i < N; ++i) {
      double v = M(i, k);
      for (Eigen::Index s = 0; s < k; ++s) v -= M(i, s) * M(k, s);
      M(i, k) = v / lkk;
    }
  }
  cert.proven = true;
  return cert;
}

}  // namespace bearing_cert
