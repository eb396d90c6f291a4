#include "verify/interval_selftest.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include <gmpxx.h>

#include "lib/format.h"
#include "verify/interval.h"

namespace bearing_cert {

namespace {

// The exact rational value of a decimal printed by printf ("%g"/"%e":
// [-]digits[.digits][e[+-]digits]). Comparing it with the exact double decides
// whether a printed bound is a bound; strtod would round the decimal back to
// the double (0.1 reads as the double above 1/10, 4.940656458e-324 as 5e-324)
// and accept a printed upper bound below the value.
mpq_class ExactDecimal(const char* s) {
  bool negative = false;
  if (*s == '-' || *s == '+') negative = *s++ == '-';
  std::string digits;
  long exponent = 0;
  for (; std::isdigit(static_cast<unsigned char>(*s)); ++s) digits += *s;
  if (*s == '.') {
    for (++s; std::isdigit(static_cast<unsigned char>(*s)); ++s) {
      digits += *s;
      --exponent;
    }
  }
  if (*s == 'e' || *s == 'E') exponent += std::strtol(s + 1, nullptr, 10);
  mpz_class m(digits.empty() ? "0" : digits, 10), p10;
  mpz_ui_pow_ui(p10.get_mpz_t(), 10, static_cast<unsigned long>(std::labs(exponent)));
  mpq_class q = exponent >= 0 ? mpq_class(m * p10) : mpq_class(m, p10);
  q.canonicalize();
  return negative ? mpq_class(-q) : q;
}

// 10 significant digits d0.d1...d9 × 10^e as printf's %g would spell them:
// fixed notation for -4 <= e < 10, else d.ddde±XX; trailing zeros dropped.
std::string GFormat(const std::string& digits, int e) {
  std::string d = digits;
  while (d.size() > 1 && d.back() == '0') d.pop_back();
  if (e >= -4 && e < 10) {
    if (e < 0) return "0." + std::string(static_cast<size_t>(-e - 1), '0') + d;
    if (static_cast<int>(d.size()) <= e + 1) return d + std::string(static_cast<size_t>(e + 1 - d.size()), '0');
    return d.substr(0, static_cast<size_t>(e + 1)) + "." + d.substr(static_cast<size_t>(e + 1));
  }
  char ex[16];
  std::snprintf(ex, sizeof ex, "e%c%02d", e < 0 ? '-' : '+', std::abs(e));
  return d.substr(0, 1) + (d.size() > 1 ? "." + d.substr(1) : "") + ex;
}

// The decimal in buf is an upper (up) or lower bound of x, exactly.
bool Bounds(const char* buf, double x, bool up) {
  const mpq_class d = ExactDecimal(buf), v(x);
  return up ? d >= v : d <= v;
}

}  // namespace

std::string FormatDirected(double x, bool up) {
  if (!std::isfinite(x)) return FormatNumber(x);  // the one spelling of NaN and the infinities
  if (x == 0) return "0";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  if (Bounds(buf, x, up)) return buf;
  // Step the 10th significant digit outward in decimal (a double step would
  // underflow for subnormals), then check again.
  std::snprintf(buf, sizeof buf, "%.9e", std::fabs(x));
  int e10 = 0;
  std::sscanf(std::strchr(buf, 'e') + 1, "%d", &e10);
  std::string digits = std::string(1, buf[0]) + std::string(buf + 2, 9);  // 10 significant digits
  const bool away = up == (x > 0);  // outward = away from zero for an upper bound of a positive x
  for (int k = 1; k <= 2; ++k) {
    long long m = std::stoll(digits) + (away ? 1 : -1);
    int e = e10;
    if (m >= 10000000000LL) {
      m /= 10;
      ++e;
    } else if (m < 1000000000LL) {
      m = m * 10;  // the same value with 10 digits
      --e;
    }
    const std::string candidate = (x < 0 ? "-" : "") + GFormat(std::to_string(m), e);
    if (Bounds(candidate.c_str(), x, up)) return candidate;
    digits = std::to_string(m);
    e10 = e;
  }
  // Fallback: the exact decimal of x (a double is a dyadic rational, so at most
  // 767 significant digits; %.*e with that many digits is exact).
  static char exact[1100];
  std::snprintf(exact, sizeof exact, "%.767e", x);
  // Trim trailing zeros of the mantissa (the value stays exact).
  std::string e = exact;
  const size_t epos = e.find('e');
  std::string mant = e.substr(0, epos), ex = e.substr(epos);
  while (!mant.empty() && mant.back() == '0') mant.pop_back();
  if (!mant.empty() && mant.back() == '.') mant.pop_back();
  return mant + ex;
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
