#include "verify/min_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/geometry.h"

namespace bearing_cert {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// x·2^k rounded down (up = false) or up: ldexp is exact unless the result is
// subnormal; a result rounded the wrong way is detected by scaling back
// (exact) and stepped outward.
double ScaleDirected(double x, int k, bool up) {
  double y = std::ldexp(x, k);
  if (k < 0) {
    const double back = std::ldexp(y, -k);  // exact: scaling up cannot overflow here
    if (up ? back < x : back > x) y = std::nextafter(y, up ? kInf : -kInf);
  }
  return y;
}

}  // namespace

Interval EnclosePairDistance(int d, const double* a, const double* b) {
  // Differences of doubles: enclosed (exact when they are close, Sterbenz).
  double m = 0;
  for (int c = 0; c < d; ++c) {
    const Interval diff = Interval(b[c]) - Interval(a[c]);
    m = std::max(m, std::max(std::abs(diff.lower()), std::abs(diff.upper())));
  }
  if (m == 0) return Interval(0.0);
  const int k = -std::ilogb(m);
  Interval s(0.0);
  for (int c = 0; c < d; ++c) {
    const Interval diff = Interval(b[c]) - Interval(a[c]);
    const Interval scaled(ScaleDirected(diff.lower(), k, false), ScaleDirected(diff.upper(), k, true));
    s += boost::numeric::square(scaled);
  }
  const Interval root = sqrt(s);
  return Interval(std::max(0.0, ScaleDirected(root.lower(), -k, false)), ScaleDirected(root.upper(), -k, true));
}

Interval EncloseMinDistance(int d, const VecX& p) {
  const int n = static_cast<int>(p.size() / d);
  if (n < 2) return Interval(kInf);
  const int axis = SweepAxis(d, p);
  const std::vector<int> order = OrderAlong(d, p, axis);
  double upper = kInf, lower = kInf;
  auto consider = [&](int i, int j) {
    const Interval dist = EnclosePairDistance(d, &p[i * d], &p[j * d]);
    lower = std::min(lower, dist.lower());
    upper = std::min(upper, dist.upper());
  };
  for (int a = 0; a + 1 < n; ++a) consider(order[a], order[a + 1]);
  for (int a = 0; a < n; ++a) {
    const int i = order[a];
    for (int b = a + 2; b < n; ++b) {
      const int j = order[b];
      const Interval gap = Interval(p[j * d + axis]) - Interval(p[i * d + axis]);
      if (gap.lower() > upper) break;  // this and every later j: certainly farther than the minimum
      consider(i, j);
    }
  }
  return Interval(lower, upper);
}

}  // namespace bearing_cert
