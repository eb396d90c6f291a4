// Tests of lib/format.h: the one number formatter and its one spelling of
// NaN and the infinities.
#include "lib/format.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include <catch2/catch.hpp>

#include "lib/internal/format.h"

using bearing_cert::FormatNumber;

namespace {

std::string Printf(double x, int prec) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.*g", prec, x);
  return buf;
}

}  // namespace

TEST_CASE("FormatNumber with given digits is printf's %.*g", "[lib][format]") {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> mantissa(-10, 10);
  std::uniform_int_distribution<int> exponent(-320, 300);
  for (int k = 0; k < 2000; ++k) {
    const double x = mantissa(rng) * std::pow(10.0, exponent(rng));
    for (int prec : {1, 4, 6, 10, 17}) {
      INFO(Printf(x, 17) << " with " << prec << " digits");
      CHECK(FormatNumber(x, prec) == Printf(x, prec));
    }
  }
  CHECK(FormatNumber(0.25) == "0.25");
  CHECK(FormatNumber(1.0 / 3, 4) == "0.3333");
  CHECK(FormatNumber(1e-7) == "1e-07");
  CHECK(FormatNumber(1.5e20) == "1.5e+20");
  CHECK(FormatNumber(-0.0) == "-0");
  CHECK(FormatNumber(4.0, 10) == "4");
}

TEST_CASE("FormatNumber(x, 0) is the shortest %g decimal that reads back exactly", "[lib][format]") {
  CHECK(FormatNumber(0.1, 0) == "0.1");
  CHECK(FormatNumber(100000, 0) == "100000");  // at least six digits' precision: not 1e+05
  CHECK(FormatNumber(1234567, 0) == "1234567");
  CHECK(FormatNumber(1.0 / 3, 0) == "0.3333333333333333");
  CHECK(FormatNumber(0.1 + 0.2, 0) == "0.30000000000000004");
  CHECK(FormatNumber(std::numeric_limits<double>::denorm_min(), 0) == "4.94066e-324");
  CHECK(FormatNumber(std::numeric_limits<double>::max(), 0) == "1.7976931348623157e+308");
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::uint64_t> bits;
  for (int k = 0; k < 5000; ++k) {
    const std::uint64_t b = bits(rng);
    double x;
    std::memcpy(&x, &b, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::string s = FormatNumber(x, 0);
    INFO(s);
    CHECK(std::strtod(s.c_str(), nullptr) == x);
    // Nothing shorter (from six digits up) reads back.
    for (int prec = 6; prec < 17 && Printf(x, prec) != s; ++prec)
      CHECK(std::strtod(Printf(x, prec).c_str(), nullptr) != x);
  }
}

TEST_CASE("NaN and the infinities are spelled one way, at every precision", "[lib][format]") {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int prec : {0, 4, 6, 10, 17}) {
    CHECK(FormatNumber(nan, prec) == "n/a");
    CHECK(FormatNumber(-nan, prec) == "n/a");
    CHECK(FormatNumber(inf, prec) == "inf");
    CHECK(FormatNumber(-inf, prec) == "-inf");
  }
  CHECK(std::string(bearing_cert::kUndefinedNumber) == "n/a");
  // An error message echoes the value the user gave: NaN as the user writes it.
  CHECK(FormatNumber(nan, 0, bearing_cert::NaNAs::kInputValue) == "NaN");
  CHECK(FormatNumber(inf, 0, bearing_cert::NaNAs::kInputValue) == "inf");
  // The messages' formatter is the same one.
  CHECK(bearing_cert::internal::Num(nan) == "NaN");
  CHECK(bearing_cert::internal::Num(inf) == "inf");
  CHECK(bearing_cert::internal::Num(-inf) == "-inf");
  CHECK(bearing_cert::internal::Num(0.1) == "0.1");
}
