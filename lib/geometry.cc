#include "lib/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace bearing_cert {

double ScaledDistance(int d, const double* a, const double* b) {
  double m = 0;
  for (int c = 0; c < d; ++c) m = std::max(m, std::abs(b[c] - a[c]));
  if (m == 0 || !std::isfinite(m)) return m;
  // Scale the largest difference into [1, 2): the squares can neither
  // underflow (the largest is ≥ 1) nor overflow (each is < 4).
  const int k = -std::ilogb(m);
  double s = 0;
  for (int c = 0; c < d; ++c) {
    const double x = std::ldexp(b[c] - a[c], k);
    s += x * x;
  }
  return std::ldexp(std::sqrt(s), -k);
}

int SweepAxis(int d, const VecX& p) {
  const Eigen::Index n = p.size() / d;
  int best = 0;
  double best_spread = -1;
  for (int c = 0; c < d; ++c) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Eigen::Index i = 0; i < n; ++i) {
      lo = std::min(lo, p[i * d + c]);
      hi = std::max(hi, p[i * d + c]);
    }
    // Compare spreads as hi/2 − lo/2: no overflow for |x| near DBL_MAX.
    const double spread = hi / 2 - lo / 2;
    if (spread > best_spread) {
      best_spread = spread;
      best = c;
    }
  }
  return best;
}

std::vector<int> OrderAlong(int d, const VecX& p, int axis) {
  const int n = static_cast<int>(p.size() / d);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return p[a * d + axis] < p[b * d + axis]; });
  return order;
}

ClosestPair MinDistance(int d, const VecX& p) {
  const int n = static_cast<int>(p.size() / d);
  const int axis = SweepAxis(d, p);
  const std::vector<int> order = OrderAlong(d, p, axis);
  ClosestPair best{std::numeric_limits<double>::infinity(), 0, 1};
  auto consider = [&](int i, int j) {
    const double dist = ScaledDistance(d, &p[i * d], &p[j * d]);
    if (dist < best.distance) best = {dist, std::min(i, j), std::max(i, j)};
  };
  // Neighbours along the axis give a good first radius for the sweep.
  for (int a = 0; a + 1 < n; ++a) consider(order[a], order[a + 1]);
  for (int a = 0; a < n; ++a) {
    const int i = order[a];
    for (int b = a + 2; b < n; ++b) {
      const int j = order[b];
      if (p[j * d + axis] - p[i * d + axis] > best.distance) break;
      consider(i, j);
    }
  }
  return best;
}

std::vector<std::pair<int, int>> PairsWithin(int d, const VecX& p, double radius) {
  const int n = static_cast<int>(p.size() / d);
  const int axis = SweepAxis(d, p);
  const std::vector<int> order = OrderAlong(d, p, axis);
  std::vector<std::pair<int, int>> out;
  for (int a = 0; a < n; ++a) {
    const int i = order[a];
    for (int b = a + 1; b < n; ++b) {
      const int j = order[b];
      if (p[j * d + axis] - p[i * d + axis] > radius) break;
      if (ScaledDistance(d, &p[i * d], &p[j * d]) <= radius) out.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  return out;
}

}  // namespace bearing_cert
