#include "lib/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace bearing_cert {
namespace {

std::vector<int> OrderByFirstCoordinate(int d, const VecX& p) {
  const int n = static_cast<int>(p.size() / d);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return p[a * d] < p[b * d]; });
  return order;
}

}  // namespace

ClosestPair MinDistance(int d, const VecX& p) {
  const int n = static_cast<int>(p.size() / d);
  std::vector<int> order = OrderByFirstCoordinate(d, p);
  ClosestPair best{std::numeric_limits<double>::infinity(), 0, 1};
  for (int a = 0; a < n; ++a) {
    const int i = order[a];
    for (int b = a + 1; b < n; ++b) {
      const int j = order[b];
      if (p[j * d] - p[i * d] > best.distance) break;
      const double dist = (p.segment(j * d, d) - p.segment(i * d, d)).norm();
      if (dist < best.distance) best = {dist, std::min(i, j), std::max(i, j)};
    }
  }
  return best;
}

std::vector<std::pair<int, int>> PairsWithin(int d, const VecX& p, double radius) {
  const int n = static_cast<int>(p.size() / d);
  std::vector<int> order = OrderByFirstCoordinate(d, p);
  std::vector<std::pair<int, int>> out;
  for (int a = 0; a < n; ++a) {
    const int i = order[a];
    for (int b = a + 1; b < n; ++b) {
      const int j = order[b];
      if (p[j * d] - p[i * d] > radius) break;
      if ((p.segment(j * d, d) - p.segment(i * d, d)).norm() <= radius)
        out.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  return out;
}

}  // namespace bearing_cert
