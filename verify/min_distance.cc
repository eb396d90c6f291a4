#include "verify/min_distance.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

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

namespace {

// The least lower end and the least upper end of the enclosed distances of the
// pairs evaluated so far (FastInterval: called inside an IntervalRoundingScope).
struct LeastDistance {
  int d;
  const VecX& p;
  double lower = kInf, upper = kInf;
  void Add(int i, int j) {
    const FastInterval dist = PairDistanceIn<FastInterval>(d, &p[i * d], &p[j * d]);
    lower = std::min(lower, dist.lower());
    upper = std::min(upper, dist.upper());
  }
};

// The sweep of the header comment, continuing `least` (whose upper end is
// that of some pair's enclosed distance).
Interval SweepMinDistance(const std::vector<int>& order, int axis, LeastDistance least) {
  const int d = least.d, n = static_cast<int>(least.p.size() / d);
  const VecX& p = least.p;
  IntervalRoundingScope rounding;  // FastInterval below: the mode set once
  for (int a = 0; a < n; ++a) {
    const int i = order[a];
    for (int b = a + 2; b < n; ++b) {
      const int j = order[b];
      const FastInterval gap = FastInterval(p[j * d + axis]) - FastInterval(p[i * d + axis]);
      if (gap.lower() > least.upper) break;  // this and every later j: certainly farther than the minimum
      least.Add(i, j);
    }
  }
  return Interval(least.lower, least.upper);
}

// Exact integer cell coordinates floor(x / 2^e) of every agent, or false when
// some coordinate cannot be scaled exactly (a nonzero x/2^e below the normal
// range) or its cell index would leave ±2^62.
bool ExactCells(const VecX& p, int e, std::vector<long long>* cells) {
  cells->resize(p.size());
  for (Eigen::Index q = 0; q < p.size(); ++q) {
    const double y = std::ldexp(p[q], -e);
    if (p[q] != 0 && std::abs(y) < std::numeric_limits<double>::min()) return false;  // underflow: inexact
    if (!(std::abs(y) < 0x1p62)) return false;
    (*cells)[q] = static_cast<long long>(std::floor(y));
    if (std::ldexp(static_cast<double>((*cells)[q]), e) > p[q]) return false;  // not exact after all: refuse
  }
  return true;
}

}  // namespace

Interval EncloseMinDistance(int d, const VecX& p) {
  const int n = static_cast<int>(p.size() / d);
  if (n < 2) return Interval(kInf);
  const int axis = SweepAxis(d, p);
  const std::vector<int> order = OrderAlong(d, p, axis);
  LeastDistance least{d, p};
  {
    IntervalRoundingScope rounding;
    for (int a = 0; a + 1 < n; ++a) least.Add(order[a], order[a + 1]);
  }
  const double upper = least.upper;
  if (upper == 0) return Interval(0.0);  // two agents coincide exactly (every distance is >= 0)
  // A uniform grid of cells of side h = 2^e > upper (d <= 3): any pair closer
  // than upper lies in the same or adjacent cells (see the header).
  std::vector<long long> cells;
  const int e = std::isfinite(upper) ? std::ilogb(upper) + 1 : 0;
  if (d > 3 || !std::isfinite(upper) || !ExactCells(p, e, &cells)) return SweepMinDistance(order, axis, least);
  struct Key {
    long long c[3];
    bool operator==(const Key& o) const { return c[0] == o.c[0] && c[1] == o.c[1] && c[2] == o.c[2]; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (long long v : k.c) h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
      return static_cast<size_t>(h ^ (h >> 29));
    }
  };
  auto key_of = [&](int i) {
    Key k{{0, 0, 0}};
    for (int c = 0; c < d; ++c) k.c[c] = cells[static_cast<size_t>(i) * d + c];
    return k;
  };
  std::unordered_map<Key, std::vector<int>, KeyHash> grid;
  grid.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) grid[key_of(i)].push_back(i);
  // Every neighbouring cell (offsets in {-1, 0, 1}^d); each pair once (j > i).
  const int reach = d == 3 ? 27 : d == 2 ? 9 : 3;
  IntervalRoundingScope rounding;
  for (int i = 0; i < n; ++i) {
    const Key k = key_of(i);
    for (int o = 0; o < reach; ++o) {
      Key nk = k;
      int r = o;
      for (int c = 0; c < d; ++c, r /= 3) nk.c[c] += r % 3 - 1;
      const auto it = grid.find(nk);
      if (it == grid.end()) continue;
      for (int j : it->second)
        if (j > i) least.Add(i, j);
    }
  }
  return Interval(least.lower, least.upper);
}

}  // namespace bearing_cert
