#include "verify/interval_selftest.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include <gmpxx.h>

#include "lib/format.h"
#include "verify/interval.h"

namespace bearing_cert {

std::string FormatDirected(double x, bool up) {
  if (!std::isfinite(x)) return FormatNumber(x);  // the one spelling of NaN and the infinities
  if (x == 0) return "0";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  double printed = std::strtod(buf, nullptr);
  if ((up && printed >= x) || (!up && printed <= x)) return buf;
  // Step the 10th significant digit outward, then check again.
  std::snprintf(buf, sizeof buf, "%.9e", x);
  int e10 = 0;
  std::sscanf(std::strchr(buf, 'e') + 1, "%d", &e10);
  const double step = std::pow(10.0, e10 - 9);
  for (int k = 1; k <= 2; ++k) {
    std::snprintf(buf, sizeof buf, "%.10g", std::strtod(buf, nullptr) + (up ? step : -step));
    printed = std::strtod(buf, nullptr);
    if ((up && printed >= x) || (!up && printed <= x)) return buf;
  }
  // Fallback: the shortest round-trip decimal of x itself, exact.
  for (int prec = 11; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::string FormatInterval(const Interval& x) {
  return "[" + FormatDirected(x.lower(), false) + ", " + FormatDirected(x.upper(), true) + "]";
}

double RelativeWidth(const Interval& x) {
  const double w = x.upper() - x.lower();
  const double m = std::max(std::abs(x.lower()), std::abs(x.upper()));
  if (w == 0) return 0;
  if (x.lower() <= 0 && x.upper() >= 0) return std::numeric_limits<double>::infinity();
  return w / (m - w);
}

namespace {

bool Contains(const Interval& x, const mpq_class& exact) {
  return mpq_class(x.lower()) <= exact && exact <= mpq_class(x.upper());
}

// sqrt(q) ∈ [lo, hi] ⇔ lo ≥ 0 ∧ lo² ≤ q ≤ hi² (for q ≥ 0).
bool ContainsSqrt(const Interval& x, const mpq_class& q) {
  const mpq_class lo(x.lower()), hi(x.upper());
  return (x.lower() <= 0 || lo * lo <= q) && q <= hi * hi;
}

}  // namespace

IntervalSelfTestResult IntervalSelfTest(int samples, unsigned seed) {
  IntervalSelfTestResult r;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-60, 60);
  auto draw = [&] { return std::ldexp(mant(rng), expo(rng)); };
  auto fail = [&](const char* op, double x, double y) {
    ++r.failures;
    if (r.message.empty()) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "interval %s of %.17g and %.17g does not contain the exact result", op, x, y);
      r.message = buf;
    }
  };
  for (int k = 0; k < samples; ++k) {
    const double x = draw(), y = draw();
    const mpq_class qx(x), qy(y);
    const Interval ix(x), iy(y);
    r.checks += 5;
    if (!Contains(ix + iy, qx + qy)) fail("+", x, y);
    if (!Contains(ix - iy, qx - qy)) fail("-", x, y);
    if (!Contains(ix * iy, qx * qy)) fail("*", x, y);
    if (y != 0 && !Contains(ix / iy, qx / qy)) fail("/", x, y);
    const double ax = std::abs(x);
    if (!ContainsSqrt(sqrt(Interval(ax)), mpq_class(ax))) fail("sqrt", ax, 0);
  }
  r.ok = r.failures == 0;
  if (r.ok) r.message = "outward rounding verified on " + std::to_string(r.checks) + " operations";
  return r;
}

const IntervalSelfTestResult& IntervalSelfTestOnce() {
  static const IntervalSelfTestResult r = IntervalSelfTest();
  return r;
}

}  // namespace bearing_cert
