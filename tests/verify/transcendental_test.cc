// Tests of the rigorous interval exp, log and pow (verify/interval.h) and of
// lib's PeakProfileSup instantiated on them, the form certify uses.
#include <cmath>
#include <limits>
#include <random>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <catch2/catch.hpp>

#include "lib/conditions.h"
#include "lib/gain_schedule.h"
#include "verify/interval.h"

using bearing_cert::Gains;
using bearing_cert::GainScalars;
using bearing_cert::GainScalarsOf;
using bearing_cert::Interval;
using bearing_cert::PeakProfile;
using bearing_cert::PeakProfileSup;
using Big = boost::multiprecision::cpp_bin_float_100;

namespace {

bool Contains(const Interval& x, const Big& v) { return Big(x.lower()) <= v && v <= Big(x.upper()); }

}  // namespace

TEST_CASE("interval exp, log and pow enclose the 100-digit values", "[verify][transcendental]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-30, 30), pos(1e-3, 50);
  for (int k = 0; k < 2000; ++k) {
    const double x = u(rng), y = pos(rng), p = u(rng) / 10;
    INFO("x = " << x << ", y = " << y << ", p = " << p);
    const Interval ex = exp(Interval(x));
    CHECK(Contains(ex, boost::multiprecision::exp(Big(x))));
    CHECK(ex.upper() - ex.lower() <= 8 * std::numeric_limits<double>::epsilon() * ex.upper());
    CHECK(Contains(log(Interval(y)), boost::multiprecision::log(Big(y))));
    CHECK(Contains(pow(Interval(y), Interval(p)), boost::multiprecision::pow(Big(y), Big(p))));
  }
  // Ends: exp(-inf) = 0, log reaches -inf at 0, 0^p = 0 for p > 0.
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(exp(Interval(-inf, 0.0)).lower() == 0.0);
  CHECK(exp(Interval(800.0)).upper() == inf);
  CHECK(log(Interval(0.0, 1.0)).lower() == -inf);
  CHECK(pow(Interval(0.0), Interval(0.5)).upper() == 0.0);
  CHECK(pow(Interval(0.0, 4.0), Interval(0.5)).upper() >= 2.0);
  CHECK(pow(Interval(-1.0, 4.0), Interval(0.5)).upper() == inf);
}

TEST_CASE("PeakProfileSup<Interval> encloses the double supremum and decides only certain cases",
          "[verify][transcendental]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.05, 3.0);
  int bounded = 0;
  for (int k = 0; k < 500; ++k) {
    Gains gains;
    gains.a = u(rng);
    gains.b = u(rng);
    gains.h = 1 + u(rng);
    gains.T = 1 + 10 * u(rng);
    if (k % 2) gains.T_bar = gains.T * (1 + 0.1 * u(rng));
    const double alpha = 0.3 * u(rng), beta = 0.6 * u(rng);
    const std::optional<double> d = PeakProfileSup(GainScalarsOf<double>(gains), alpha, beta);
    const std::optional<Interval> e = PeakProfileSup(GainScalarsOf<Interval>(gains), Interval(alpha), Interval(beta));
    INFO("k = " << k);
    // The interval version never claims a bound the double version lacks.
    if (e) {
      REQUIRE(d);
      ++bounded;
      // The double value is within rounding of the enclosure (the enclosure
      // holds the exact value; the double is off by a few ulps at most).
      CHECK(e->lower() <= *d * (1 + 1e-13));
      CHECK(*d * (1 - 1e-13) <= e->upper());
      CHECK(e->upper() - e->lower() <= 1e-12 * e->upper());
    }
    if (!gains.T_bar && gains.h * beta < 1) CHECK(!e);
  }
  CHECK(bounded > 200);
  // Schedule (3) with hβ̄ ≥ 1: the supremum is f(1) = a + bh/T exactly.
  Gains g3;
  g3.a = 0.12;
  g3.b = 0.3;
  g3.h = 2;
  g3.T = 35;
  const std::optional<Interval> e = PeakProfileSup(GainScalarsOf<Interval>(g3), Interval(0.1), Interval(0.5));
  REQUIRE(e);
  const Big exact = Big(0.12) + Big(0.3) * Big(2) / Big(35);
  CHECK(Contains(*e, exact));
}
