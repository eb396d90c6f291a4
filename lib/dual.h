// A forward-mode dual number v + e·ε, ε² = 0: the arithmetic the feedback
// kernel of lib/control_law.h needs to give J_F·v in one evaluation.
#pragma once

#include <cmath>

namespace bearing_cert {

/// v + e·ε with ε² = 0.
struct Dual {
  double v = 0, e = 0;
  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: implicit like a scalar
  Dual(double value, double eps) : v(value), e(eps) {}
  Dual& operator+=(const Dual& o) {
    v += o.v;
    e += o.e;
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    v -= o.v;
    e -= o.e;
    return *this;
  }
};
inline Dual operator+(Dual x, const Dual& y) { return x += y; }
inline Dual operator-(Dual x, const Dual& y) { return x -= y; }
inline Dual operator*(const Dual& x, const Dual& y) { return {x.v * y.v, x.e * y.v + x.v * y.e}; }
inline Dual operator/(const Dual& x, const Dual& y) { return {x.v / y.v, (x.e * y.v - x.v * y.e) / (y.v * y.v)}; }

/// x^p for x > 0.
inline Dual PowPositive(const Dual& x, double p) {
  const double xp = std::pow(x.v, p);
  return {xp, p * xp / x.v * x.e};
}
inline double PowPositive(double x, double p) { return std::pow(x, p); }

/// The real part.
inline double Value(double x) { return x; }
inline double Value(const Dual& x) { return x.v; }

}  // namespace bearing_cert
