// Tests of verify/interval.h and verify/interval_selftest.h: outward rounding
// checked against exact rationals in this translation unit too (templates are
// instantiated here, under the test's own compile flags).
#include "verify/interval.h"

#include <random>

#include <catch2/catch.hpp>
#include <gmpxx.h>

#include "verify/interval_selftest.h"

using namespace bearing_cert;

namespace {

bool Contains(const Interval& x, const mpq_class& q) { return mpq_class(x.lower()) <= q && q <= mpq_class(x.upper()); }

}  // namespace

TEST_CASE("the interval self-test passes under the project's flags", "[verify][interval][selftest]") {
  const IntervalSelfTestResult r = IntervalSelfTest(20000, 987654321u);
  INFO(r.message);
  CHECK(r.ok);
  CHECK(r.failures == 0);
  CHECK(r.checks == 5 * 20000);
  const IntervalSelfTestResult& once = IntervalSelfTestOnce();
  CHECK(once.ok);
  CHECK(&once == &IntervalSelfTestOnce());  // cached
}

TEST_CASE("0.1 + 0.2 and 1/3 are enclosed, with positive width where inexact", "[verify][interval]") {
  // The doubles 0.1, 0.2 are dyadic; their exact sum is not a double.
  const Interval s = Interval(0.1) + Interval(0.2);
  CHECK(Contains(s, mpq_class(0.1) + mpq_class(0.2)));
  CHECK(s.lower() < s.upper());
  // The real 0.3 is not in the double's world: the double 0.3 differs from the exact sum.
  CHECK(mpq_class(0.3) != mpq_class(0.1) + mpq_class(0.2));
  const Interval third = Interval(1.0) / Interval(3.0);
  CHECK(Contains(third, mpq_class(1, 3)));
  CHECK(third.lower() < third.upper());
  // Regression: with the stock policy, GCC merged sqrt_down and sqrt_up of a
  // point interval of a constant and sqrt(Interval(2.0)) was [s, s] with s
  // rounded down: sqrt(2) was not enclosed (see verify/interval.h).
  for (double x : {2.0, 3.0, 8.0, 0.1, 1e-300, 6.0}) {
    const Interval r = sqrt(Interval(x));
    INFO("sqrt(" << x << ") = [" << r.lower() << ", " << r.upper() << "]");
    CHECK(mpq_class(r.lower()) * mpq_class(r.lower()) <= mpq_class(x));
    CHECK(mpq_class(r.upper()) * mpq_class(r.upper()) >= mpq_class(x));
    CHECK(r.lower() >= 0);
  }
  const Interval four = sqrt(Interval(4.0));  // exact root: still enclosed
  CHECK(four.lower() <= 2.0);
  CHECK(four.upper() >= 2.0);
  CHECK(sqrt(Interval(0.0)).lower() == 0.0);
  // Exact operations give point intervals.
  const Interval e = Interval(0.5) * Interval(8.0) + Interval(1.0);
  CHECK(e.lower() == 5.0);
  CHECK(e.upper() == 5.0);
}

TEST_CASE("Eigen expressions on intervals round outward", "[verify][interval]") {
  // A dot product of non-dyadic decimals; exact value from the rationals of the doubles.
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    VecX x(7), y(7);
    mpq_class exact = 0;
    for (int i = 0; i < 7; ++i) {
      x[i] = u(rng) * std::ldexp(1.0, trial % 40 - 20);
      y[i] = u(rng);
      exact += mpq_class(x[i]) * mpq_class(y[i]);
    }
    const Interval dot = ToInterval(x).dot(ToInterval(y));
    CHECK(Contains(dot, exact));
    const IVec z = ToInterval(x) - ToInterval(y) * Interval(0.7);
    for (int i = 0; i < 7; ++i) CHECK(Contains(z[i], mpq_class(x[i]) - mpq_class(y[i]) * mpq_class(0.7)));
  }
}

TEST_CASE("certainly/possibly comparisons and relative width", "[verify][interval]") {
  const Interval a(1.0, 2.0), b(2.0, 3.0), c(2.5, 4.0);
  CHECK(CertLessEq(a, b));
  CHECK_FALSE(CertLess(a, b));  // they touch at 2
  CHECK(CertLess(a, c));
  CHECK_FALSE(CertLess(b, c));
  CHECK(PossLess(b, c));
  CHECK(PossLess(c, b));  // 2.5 < 3 is possible
  CHECK_FALSE(PossLess(c, a));
  CHECK(Lo(b) == 2.0);
  CHECK(Hi(b) == 3.0);
  // Relative width (hi − lo)/min|x| for intervals away from 0.
  CHECK(RelativeWidth(Interval(1.0)) == 0.0);
  CHECK(RelativeWidth(Interval(1.0, 1.5)) == Approx(0.5));
  CHECK(RelativeWidth(Interval(-1.5, -1.0)) == Approx(0.5));
  CHECK(std::isinf(RelativeWidth(Interval(-1.0, 1.0))));
  CHECK(RelativeWidth(Interval(0.0)) == 0.0);
  const VecX m = Mid(ToInterval(VecX::Constant(3, 0.1)));
  CHECK(m == VecX::Constant(3, 0.1));
}
