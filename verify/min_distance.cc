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

namespace {

// EnclosePairDistance in the interval type I (FastInterval inside an
// IntervalRoundingScope, or Interval).
template <typename I>
I PairDistanceIn(int d, const double* a, const double* b) {
  // Differences of doubles: enclosed (exact when they are close, Sterbenz).
  double m = 0;
  for (int c = 0; c < d; ++c) {
    const I diff = I(b[c]) - I(a[c]);
    m = std::max(m, std::max(std::abs(diff.lower()), std::abs(diff.upper())));
  }
  if (m == 0) return I(0.0);
  const int k = -std::ilogb(m);
  I s(0.0);
  for (int c = 0; c < d; ++c) {
    const I diff = I(b[c]) - I(a[c]);
    const I scaled(ScaleDirected(diff.lower(), k, false), ScaleDirected(diff.upper(), k, true));
    s += boost::numeric::square(scaled);
  }
  const I root = sqrt(s);
  return I(std::max(0.0, ScaleDirected(root.lower(), -k, false)), ScaleDirected(root.upper(), -k, true));
}

}  // namespace

Interval EnclosePairDistance(int d, const double* a, const double* b) {
  IntervalRoundingScope rounding;
  return Protect(PairDistanceIn<FastInterval>(d, a, b));
}

Interval EncloseMinDistance(int d, const VecX& p) {
  const int n = static_cast<int>(p.size() / d);
  if (n < 2) return Interval(kInf);
  const int axis = SweepAxis(d, p);
  const std::vector<int> order = OrderAlong(d, p, axis);
  double upper = kInf, lower = kInf;
  IntervalRoundingScope rounding;  // FastInterval below: the mode set once
  auto consider = [&](int i, int j) {
    const FastInterval dist = PairDistanceIn<FastInterval>(d, &p[i * d], &p[j * d]);
    lower = std::min(lower, dist.lower());
    upper = std::min(upper, dist.upper());
  };
  for (int a = 0; a + 1 < n; ++a) consider(order[a], order[a + 1]);
  for (int a = 0; a < n; ++a) {
    const int i = order[a];
    for (int b = a + 2; b < n; ++b) {
      const int j = order[b];
      const FastInterval gap = FastInterval(p[j * d + axis]) - FastInterval(p[i * d + axis]);
      if (gap.lower() > upper) break;  // this and every later j: certainly farther than the minimum
      consider(i, j);
    }
  }
  return Interval(lower, upper);
}

}  // namespace bearing_cert
