// Tests of lib/geometry.h: centroid, scale, the angle of (9), d*_min over all pairs.
#include "lib/geometry.h"

#include <random>

#include <catch2/catch.hpp>

#include "tests/support/fixtures.h"

using namespace bearing_cert;
using bc_test::Stack;

namespace {

double BruteMinDistance(int d, const VecX& p) {
  const int n = static_cast<int>(p.size()) / d;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) best = std::min(best, (p.segment(j * d, d) - p.segment(i * d, d)).norm());
  return best;
}

}  // namespace

TEST_CASE("centroid, centred positions and scale of a square", "[lib][geometry]") {
  // Square (0,0), (2,0), (0,2), (2,2): centroid (1,1), every agent at distance
  // √2 from it, so s² = (1/4)·4·2 = 2.
  const VecX p = Stack({{0, 0}, {2, 0}, {0, 2}, {2, 2}});
  const VecX c = Centroid<double>(2, p);
  CHECK(c == Stack({{1, 1}}));
  CHECK(Centered<double>(2, p) == Stack({{-1, -1}, {1, -1}, {-1, 1}, {1, 1}}));
  CHECK(ScaleSquared<double>(2, p) == 2.0);
  CHECK(Scale<double>(2, p) == std::sqrt(2.0));
}

TEST_CASE("scale in R³ and its behaviour under translation and scaling", "[lib][geometry]") {
  // (0,0,0) and (0,0,4): centroid (0,0,2), s² = (4 + 4)/2 = 4.
  const VecX p = Stack({{0, 0, 0}, {0, 0, 4}});
  CHECK(Centroid<double>(3, p) == Stack({{0, 0, 2}}));
  CHECK(Scale<double>(3, p) == 2.0);
  VecX q = p;
  for (int i = 0; i < 2; ++i) q.segment(i * 3, 3) += Stack({{5, -7, 1}});
  CHECK(Scale<double>(3, q) == 2.0);
  CHECK(Scale<double>(3, VecX(8.0 * p)) == 16.0);
  // ‖r*‖ = √n s*.
  const VecX cube = bc_test::CubeK8().target;
  CHECK(Centered<double>(3, cube).norm() == Approx(std::sqrt(8.0) * Scale<double>(3, cube)).epsilon(1e-15));
  CHECK(Scale<double>(3, cube) == Approx(std::sqrt(3.0)).epsilon(1e-15));
}

TEST_CASE("sin²θ between δ and −r", "[lib][geometry]") {
  const VecX r = Stack({{1, 0}, {-1, 0}});
  CHECK(SinSquaredTheta<double>(VecX(-r), r) == 0.0);                 // along −r
  CHECK(SinSquaredTheta<double>(VecX(3.0 * r), r) == 0.0);            // along +r: sin² = 0 too
  CHECK(SinSquaredTheta<double>(Stack({{0, 1}, {0, 1}}), r) == 1.0);  // orthogonal
  CHECK(SinSquaredTheta<double>(Stack({{1, 1}, {-1, -1}}), r) == Approx(0.5).epsilon(1e-15));  // 45°
  CHECK(SinSquaredTheta<double>(VecX::Zero(4), r) == 1.0);                                     // δ = 0: convention 1
  SECTION("a tiny angle keeps its relative precision") {
    // δ = −r + ε u with u ⊥ r, ‖u‖ = ‖r‖: sin²θ = ε²/(1 + ε²); 1 − cos²θ would give 0.
    const double eps = 1e-10;
    const VecX delta = -r + eps * Stack({{0, 1}, {0, -1}});
    const double want = eps * eps / (1 + eps * eps);
    CHECK(SinSquaredTheta<double>(delta, r) == Approx(want).epsilon(1e-12));
  }
}

TEST_CASE("MinDistance is over all pairs, not only edges", "[lib][geometry]") {
  // Closest pair is (1, 2) at 0.5, whatever the graph is.
  const VecX p = Stack({{0, 0}, {10, 0}, {10.5, 0}, {5, 5}});
  const ClosestPair c = MinDistance(2, p);
  CHECK(c.distance == 0.5);
  CHECK(c.i == 1);
  CHECK(c.j == 2);
  SECTION("the closest pair far apart in the sweep order") {
    // Sorted by x: 0, 1, 2, 3; pair (0, 3) is the closest (0.3, 0.04 → 0.3027).
    const VecX q = Stack({{0, 0}, {0.1, 5}, {0.2, -5}, {0.3, 0.04}});
    CHECK(MinDistance(2, q).distance == Approx(std::hypot(0.3, 0.04)).epsilon(1e-15));
    CHECK(MinDistance(2, q).i == 0);
    CHECK(MinDistance(2, q).j == 3);
  }
  SECTION("agrees with brute force on random point sets") {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
      const int d = 2 + trial % 2;
      const int n = 2 + trial % 37;
      std::uniform_real_distribution<double> u(-1, 1);
      VecX pts(n * d);
      for (int i = 0; i < n * d; ++i) pts[i] = u(rng) * (trial % 3 == 0 ? 1e6 : 1.0);
      INFO("trial " << trial);
      CHECK(MinDistance(d, pts).distance == BruteMinDistance(d, pts));
    }
  }
}

TEST_CASE("PairsWithin lists every pair at distance ≤ radius", "[lib][geometry]") {
  const VecX p = Stack({{0, 0}, {3, 4}, {6, 8}, {0, 0.5}});
  auto pairs = PairsWithin(2, p, 5.0);  // |(3,4)| = 5 exactly: included
  std::sort(pairs.begin(), pairs.end());
  const std::vector<std::pair<int, int>> want = {{0, 1}, {0, 3}, {1, 2}, {1, 3}};
  // (1,3): |(3, 3.5)| = 4.61 ≤ 5; (2,3): |(6, 7.5)| = 9.6 > 5.
  CHECK(pairs == want);
  CHECK(PairsWithin(2, p, 0.49).empty());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  VecX q(3 * 40);
  for (int i = 0; i < q.size(); ++i) q[i] = u(rng);
  auto got = PairsWithin(3, q, 0.4);
  std::sort(got.begin(), got.end());
  std::vector<std::pair<int, int>> brute;
  for (int i = 0; i < 40; ++i)
    for (int j = i + 1; j < 40; ++j)
      if ((q.segment(j * 3, 3) - q.segment(i * 3, 3)).norm() <= 0.4) brute.emplace_back(i, j);
  CHECK(got == brute);
}
