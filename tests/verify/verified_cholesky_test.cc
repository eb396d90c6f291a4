// Tests of verify/verified_cholesky.h: Rump's bound proves λ_min > σ exactly
// when it should, and never when λ_min ≤ σ for some matrix in the enclosure.
#include "verify/verified_cholesky.h"

#include <random>

#include <catch2/catch.hpp>
#include <gmpxx.h>

#include "tests/support/high_precision.h"

using namespace bearing_cert;
using bc_test::Big;

namespace {

IMat Point(const MatX& A) { return A.cast<Interval>(); }

double HpLambdaMin(const MatX& A) {
  bc_test::BigMatrix M(static_cast<int>(A.rows()));
  for (int i = 0; i < M.n; ++i)
    for (int j = 0; j < M.n; ++j) M(i, j) = Big(A(i, j));
  return bc_test::ToDouble(bc_test::HpSymmetricEigen(M).Eigenvalue(0));
}

}  // namespace

TEST_CASE("identity and a 2×2 with eigenvalues 1 and 3", "[verify][cholesky]") {
  const MatX I = MatX::Identity(5, 5);
  CHECK(ProveMinEigenvalueAbove(Point(I), 0.5).proven);
  CHECK(ProveMinEigenvalueAbove(Point(I), 1.0 - 1e-12).proven);
  // λ_min = 1 exactly: "λ_min > 1" is false and must not be proven.
  CHECK_FALSE(ProveMinEigenvalueAbove(Point(I), 1.0).proven);
  MatX A(2, 2);
  A << 2, 1, 1, 2;  // eigenvalues 1, 3
  CHECK(ProveMinEigenvalueAbove(Point(A), 0.999).proven);
  const PdCertificate no = ProveMinEigenvalueAbove(Point(A), 1.001);
  CHECK_FALSE(no.proven);
  CHECK(no.failed_pivot >= 0);
  CHECK(no.rump_c > 0);
  // Negative and indefinite matrices are never proven.
  CHECK(ProveMinEigenvalueAbove(Point(MatX(-I)), -2.0).proven);        // λ_min(−I) = −1 > −2
  CHECK_FALSE(ProveMinEigenvalueAbove(Point(MatX(-I)), -0.5).proven);  // −1 > −0.5 is false
  MatX indef(2, 2);
  indef << 1, 2, 2, 1;  // eigenvalues −1, 3
  CHECK_FALSE(ProveMinEigenvalueAbove(Point(indef), 0.0).proven);
  CHECK(ProveMinEigenvalueAbove(Point(indef), -1.001).proven);
  CHECK_FALSE(ProveMinEigenvalueAbove(Point(indef), -0.999).proven);
  CHECK(ProveMinEigenvalueAbove(IMat(0, 0), 0).proven);  // empty: vacuous
}

TEST_CASE("the enclosure's radius is honoured", "[verify][cholesky]") {
  // A = [[1 ± 0.1, 0], [0, 1]]: some X in the enclosure has λ_min = 0.9.
  // Rump's bound charges N·r = 0.2 for the radius, so σ = 0.75 is provable.
  IMat A(2, 2);
  A(0, 0) = Interval(0.9, 1.1);
  A(0, 1) = A(1, 0) = Interval(0.0);
  A(1, 1) = Interval(1.0);
  CHECK_FALSE(ProveMinEigenvalueAbove(A, 0.95).proven);  // false for X = diag(0.9, 1)
  CHECK_FALSE(ProveMinEigenvalueAbove(A, 0.9).proven);
  const PdCertificate c = ProveMinEigenvalueAbove(A, 0.75);
  CHECK(c.proven);
  CHECK(c.radius >= 0.1);
  // Off-diagonal uncertainty: [[1, ±0.9], [±0.9, 1]] contains λ_min = 0.1.
  IMat B(2, 2);
  B(0, 0) = B(1, 1) = Interval(1.0);
  B(0, 1) = B(1, 0) = Interval(-0.9, 0.9);
  CHECK_FALSE(ProveMinEigenvalueAbove(B, 0.2).proven);
  CHECK(ProveMinEigenvalueAbove(B, -1.0).proven);
}

TEST_CASE("regression: the reported radius bounds the true radius (rounded up)", "[verify][cholesky]") {
  // [−1e-20, 1] has midpoint 0.5 and true radius 0.5 + 1e-20; round-to-nearest
  // m − lo gives exactly 0.5, which is too small.
  IMat A(1, 1);
  A(0, 0) = Interval(-1e-20, 1.0);
  const double m = boost::numeric::median(A(0, 0));
  const PdCertificate c = ProveMinEigenvalueAbove(A, 0.0);
  CHECK_FALSE(c.proven);  // X = −1e-20 is in the enclosure
  CHECK(mpq_class(c.radius) >= mpq_class(m) - mpq_class(-1e-20));
  CHECK(mpq_class(c.radius) >= mpq_class(1.0) - mpq_class(m));
}

TEST_CASE("Hilbert matrix: proven just below λ_min, not just above", "[verify][cholesky]") {
  // H_8 has λ_min ≈ 1.11e-10 and ‖H_8‖ ≈ 1.7: a hard but feasible case.
  MatX H(8, 8);
  IMat IH(8, 8);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      IH(i, j) = Interval(1.0) / Interval(i + j + 1.0);  // encloses the exact 1/(i+j+1)
      H(i, j) = 1.0 / (i + j + 1);
    }
  // λ_min of the exact Hilbert matrix, in 50 digits: 1.111538966638...e-10.
  bc_test::BigMatrix M(8);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) M(i, j) = Big(1) / (i + j + 1);
  const double lam = bc_test::ToDouble(bc_test::HpSymmetricEigen(M).Eigenvalue(0));
  CHECK(lam == Approx(1.111538966638e-10).epsilon(1e-9));
  CHECK(ProveMinEigenvalueAbove(IH, 0.9 * lam).proven);
  CHECK_FALSE(ProveMinEigenvalueAbove(IH, 1.0001 * lam).proven);
  // The double matrix has a slightly different λ_min; the point enclosure of it too.
  const double lam_d = HpLambdaMin(H);
  CHECK(ProveMinEigenvalueAbove(Point(H), 0.9 * lam_d).proven);
  CHECK_FALSE(ProveMinEigenvalueAbove(Point(H), 1.0001 * lam_d).proven);
}

TEST_CASE("sound on random symmetric matrices at σ near λ_min", "[verify][cholesky]") {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> nd;
  int proven_count = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int N = 2 + trial % 12;
    MatX A(N, N);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j <= i; ++j) A(i, j) = A(j, i) = nd(rng);
    A += (N + 1.0) * MatX::Identity(N, N);
    const double lam = HpLambdaMin(A);
    for (double rel : {-1e-3, -1e-9, 1e-12, 1e-3}) {
      const double sigma = lam - rel * std::abs(lam);
      const bool proven = ProveMinEigenvalueAbove(Point(A), sigma).proven;
      INFO("N = " << N << " lambda_min = " << lam << " sigma = " << sigma);
      if (sigma >= lam) CHECK_FALSE(proven);  // soundness: never a false claim
      proven_count += proven;
    }
    // Well separated σ is always proven (completeness where it is cheap).
    CHECK(ProveMinEigenvalueAbove(Point(A), lam - 1e-6 * std::abs(lam) - 1e-9).proven);
  }
  CHECK(proven_count > 0);
}
