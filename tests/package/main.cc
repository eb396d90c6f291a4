// A downstream project using the installed library. It is built in Release with
// the compiler's default flags: whatever honest rounding it gets comes from the
// exported targets (bearing_cert::verify's INTERFACE compile options). It checks
// enclosures against exact values with GMP rationals, so an unsound export
// (e.g. without -frounding-math, where GCC folds Interval(1) / Interval(3) to a
// point) makes it fail.
#include <cstdio>
#include <string>

#include <gmpxx.h>

#include "lib/formation.h"
#include "lib/spectrum.h"
#include "verify/enclosures.h"
#include "verify/exact_rigidity.h"
#include "verify/interval.h"

namespace bc = bearing_cert;

namespace {

int failures = 0;

void Expect(bool ok, const std::string& what, const bc::Interval& x) {
  std::printf("%s %s: [%.17g, %.17g]\n", ok ? "ok  " : "FAIL", what.c_str(), x.lower(), x.upper());
  if (!ok) ++failures;
}

// The doubles are converted exactly (mpq_set_d); every comparison below is exact.
mpq_class Q(double x) { return mpq_class(x); }

// lo < 2 - sqrt(2) < hi, exactly: 2 - sqrt(2) > lo <=> 2 - lo > sqrt(2) <=> (2 - lo)^2 > 2
// (2 - lo > 0), and 2 - sqrt(2) < hi <=> hi >= 2 or (2 - hi)^2 < 2.
bool ContainsTwoMinusSqrt2(const bc::Interval& x) {
  const mpq_class a = 2 - Q(x.lower()), b = 2 - Q(x.upper());
  return a > 0 && a * a > 2 && (b <= 0 || b * b < 2);
}

bc::Formation Planar(const std::vector<double>& xy, const std::vector<bc::Edge>& edges) {
  bc::Formation f;
  f.d = 2;
  f.target.resize(static_cast<Eigen::Index>(xy.size()));
  for (size_t k = 0; k < xy.size(); ++k) f.target[static_cast<Eigen::Index>(k)] = xy[k];
  f.edges = edges;
  return f;
}

}  // namespace

int main() {
  // 1/3 is not a double: a sound enclosure has lower < 1/3 < upper, i.e. 3·lower < 1 < 3·upper.
  // The operands are compile-time constants on purpose: without -frounding-math
  // GCC folds both ends to the nearest double.
  const bc::Interval third = bc::Interval(1.0) / bc::Interval(3.0);
  Expect(3 * Q(third.lower()) < 1 && 1 < 3 * Q(third.upper()), "1/3", third);

  // sqrt(2) is irrational: lower² < 2 < upper².
  const bc::Interval root2 = sqrt(bc::Interval(2.0));
  Expect(Q(root2.lower()) * Q(root2.lower()) < 2 && 2 < Q(root2.upper()) * Q(root2.upper()), "sqrt(2)", root2);

  // 0.1 + 0.2 in intervals must contain the exact sum of the two doubles.
  const bc::Interval sum = bc::Interval(0.1) + bc::Interval(0.2);
  const mpq_class exact_sum = Q(0.1) + Q(0.2);
  Expect(Q(sum.lower()) <= exact_sum && exact_sum <= Q(sum.upper()) && sum.lower() < sum.upper(), "0.1 + 0.2", sum);

  // The right triangle (0,0), (1,0), (0,1): B* has eigenvalues 0, 0, 0, 1, 2, 3, so λ_4(B*) = 1.
  const bc::Formation tri = Planar({0, 0, 1, 0, 0, 1}, {{0, 1}, {1, 2}, {0, 2}});
  if (bc::CertifyRigidity(tri).verdict != bc::Verdict::kVerified) {
    std::printf("FAIL triangle: rigidity not verified\n");
    ++failures;
  }
  const bc::Enclosure tri_l = bc::EncloseSpectrum(tri, bc::ComputeSpectrum(tri)).lambda_d2;
  Expect(tri_l.tight && tri_l.upper() - tri_l.lower() < 1e-6 && Q(tri_l.lower()) <= 1 && 1 <= Q(tri_l.upper()),
         "triangle lambda_4 = 1 (" + tri_l.method + ")", tri_l.range);

  // The unit square with one diagonal: charpoly x³(x − 2)³(x² − 4x + 2), so λ_4(B*) = 2 − √2.
  const bc::Formation sq = Planar({0, 0, 1, 0, 1, 1, 0, 1}, {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}});
  const bc::Enclosure sq_l = bc::EncloseSpectrum(sq, bc::ComputeSpectrum(sq)).lambda_d2;
  Expect(sq_l.tight && sq_l.upper() - sq_l.lower() < 1e-6 && ContainsTwoMinusSqrt2(sq_l.range),
         "square+diagonal lambda_4 = 2 - sqrt(2) (" + sq_l.method + ")", sq_l.range);

  if (failures) std::printf("%d enclosure(s) unsound or missing\n", failures);
  return failures ? 1 : 0;
}
