#include "lib/format.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace bearing_cert {
namespace {

std::string General(double x, int precision) {
  char buf[80];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, precision);
  return std::string(buf, r.ptr);
}

}  // namespace

std::string FormatNumber(double x, int significant_digits, NaNAs nan) {
  if (std::isnan(x)) return nan == NaNAs::kInputValue ? "NaN" : kUndefinedNumber;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (significant_digits > 0) return General(x, std::min(significant_digits, 40));
  for (int precision = 6; precision < 17; ++precision) {
    const std::string s = General(x, precision);
    double back = 0;
    std::from_chars(s.data(), s.data() + s.size(), back);
    if (back == x) return s;
  }
  return General(x, 17);  // 17 significant digits always round-trip a double
}

}  // namespace bearing_cert
