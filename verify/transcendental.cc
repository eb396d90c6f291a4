// Rigorous interval exp, log and pow (declared in verify/interval.h).
#include <cmath>
#include <limits>

#include <boost/multiprecision/cpp_bin_float.hpp>

#include "verify/interval.h"

namespace bearing_cert::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A 50-digit value is far more accurate than one ulp of a double; converting
// it rounds to nearest, and two ulps outward then bound the exact value.
using Big = boost::multiprecision::cpp_bin_float_50;
double Down(const Big& x) { return std::nextafter(std::nextafter(static_cast<double>(x), -kInf), -kInf); }
double Up(const Big& x) { return std::nextafter(std::nextafter(static_cast<double>(x), kInf), kInf); }

}  // namespace

Interval exp(const Interval& x) {
  // exp is increasing; the ends overflow to +inf or underflow to 0 correctly.
  const double lo = x.lower() == -kInf ? 0.0 : std::max(0.0, Down(boost::multiprecision::exp(Big(x.lower()))));
  const double hi = x.upper() == kInf ? kInf : Up(boost::multiprecision::exp(Big(x.upper())));
  return Interval(lo, hi);
}

Interval log(const Interval& x) {
  if (!(x.upper() > 0)) return Interval(-kInf, kInf);
  const double lo = x.lower() > 0 ? Down(boost::multiprecision::log(Big(x.lower()))) : -kInf;
  const double hi = x.upper() == kInf ? kInf : Up(boost::multiprecision::log(Big(x.upper())));
  return Interval(lo, hi);
}

Interval pow(const Interval& x, const Interval& p) {
  if (x.lower() > 0) return exp(p * log(x));
  if (x.lower() < 0 || !(p.lower() > 0)) return Interval(0.0, kInf);
  // X = [0, u], P > 0: x^p ∈ [0, max over P of u^p].
  if (x.upper() == 0) return Interval(0.0);
  return Interval(0.0, exp(p * log(Interval(x.upper()))).upper());
}

}  // namespace bearing_cert::internal
