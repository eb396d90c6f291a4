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
  // covering both the enclosure's width and the midpoint rounding.
  MatX M(N, N);
  Interval r(0.0);
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = 0; j < N; ++j) {
      Interval a = A(i, j);
      if (i == j) a -= Interval(sigma);
      const double m = boost::numeric::median(a);
      M(i, j) = m;
      // Rounded up: m − lo in round-to-nearest can fall below the true radius
      // (e.g. [−1e-20, 1] with m = 0.5).
      const double rad =
          std::max((Interval(m) - Interval(a.lower())).upper(), (Interval(a.upper()) - Interval(m)).upper());
      r = Interval(std::max(r.upper(), rad));
    }
  // Symmetrise: the enclosure must contain X for the exact symmetric matrix;
  // using (M_ij + M_ji)/2 would need its own error term, so take the mean and
  // widen r by the half difference.
  double extra = 0;
  for (Eigen::Index i = 0; i < N; ++i)
    for (Eigen::Index j = i + 1; j < N; ++j) {
      if (M(i, j) == M(j, i)) continue;
      const Interval mean = (Interval(M(i, j)) + Interval(M(j, i))) / Interval(2.0);
      const double m = boost::numeric::median(mean);
      const Interval d1 = Interval(m) - Interval(M(i, j)), d2 = Interval(m) - Interval(M(j, i));
      const double rad = std::max(boost::numeric::norm(d1), boost::numeric::norm(d2));
      extra = std::max(extra, rad);
      M(i, j) = M(j, i) = m;
    }
  r = r + Interval(extra);
  cert.radius = r.upper();
  Interval trace(0.0);
  double max_diag = 0;
  for (Eigen::Index i = 0; i < N; ++i) {
    if (M(i, i) < 0) return cert;  // a_ii ≥ 0 is a hypothesis of the bound
    trace += Interval(M(i, i));
    max_diag = std::max(max_diag, M(i, i));
  }
  const Interval IN(static_cast<double>(N));
  const Interval k2 = Interval(2.0) * (IN + Interval(1.0));
  const Interval gamma = k2 * Interval(u) / (Interval(1.0) - k2 * Interval(u));
  const Interval c =
      Interval(0.5) * gamma * trace + Interval(4.0) * Interval(eta) * IN * (k2 + Interval(max_diag)) + IN * r;
  cert.rump_c = c.upper();
  for (Eigen::Index i = 0; i < N; ++i) {
    Interval shifted = Interval(M(i, i)) - Interval(cert.rump_c);
    M(i, i) = shifted.lower();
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
