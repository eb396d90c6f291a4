// Tests of lib/control_law.h: the cancellation-free F of math.md §4 against
// hand values and against the textbook form.
#include "lib/control_law.h"

#include <random>

#include <catch2/catch.hpp>

#include "lib/bearing_laplacian.h"
#include "tests/support/fixtures.h"

using namespace bearing_cert;
using bc_test::Edges;
using bc_test::Stack;

TEST_CASE("F of two agents by hand", "[lib][control_law]") {
  // p* = (0,0), (1,0); agent 1 displaced to (1,1). g = (1,1)/√2, g* = (1,0):
  // P_g g* = g* − g(gᵀg*) = (1/2, −1/2). F_0 = −P_g g* = (−1/2, 1/2), F_1 = (1/2, −1/2).
  const VecX target = Stack({{0, 0}, {1, 0}});
  const auto edges = Edges({{0, 1}});
  const VecX delta = Stack({{0, 0}, {0, 1}});
  const VecX want = Stack({{-0.5, 0.5}, {0.5, -0.5}});
  const std::vector<double> inv = InverseEdgeLengths(2, target, edges);
  REQUIRE(inv == std::vector<double>{1.0});
  const VecX F = BearingFeedback<double>(2, target, delta, edges, inv, {});
  CHECK((F - want).norm() <= 1e-16);
  const VecX Ft = BearingFeedbackTextbook(2, target, VecX(target + delta), edges, {});
  CHECK((Ft - want).norm() <= 1e-15);
  SECTION("the edge orientation does not matter") {
    const auto rev = Edges({{1, 0}});
    CHECK((BearingFeedback<double>(2, target, delta, rev, InverseEdgeLengths(2, target, rev), {}) - want).norm() <=
          1e-16);
  }
  SECTION("leaders get F = 0, followers keep theirs") {
    const VecX Fl = BearingFeedback<double>(2, target, delta, edges, inv, {true, false});
    CHECK(Fl.head(2).isZero(0));
    CHECK((Fl.tail(2) - want.tail(2)).norm() <= 1e-16);
    const VecX Ftl = BearingFeedbackTextbook(2, target, VecX(target + delta), edges, {true, false});
    CHECK(Ftl.head(2).isZero(0));
  }
}

TEST_CASE("InverseEdgeLengths is 1/‖e*_k‖", "[lib][control_law]") {
  const VecX target = Stack({{0, 0, 0}, {3, 4, 0}, {3, 4, 12}});
  const auto inv = InverseEdgeLengths(3, target, Edges({{0, 1}, {1, 2}, {0, 2}}));
  REQUIRE(inv.size() == 3);
  CHECK(inv[0] == 1.0 / 5);
  CHECK(inv[1] == 1.0 / 12);
  CHECK(inv[2] == 1.0 / 13);
}

TEST_CASE("F vanishes at the target and at any translate/scaling of it", "[lib][control_law]") {
  const Formation cube = bc_test::CubeK8();
  const auto inv = InverseEdgeLengths(3, cube.target, cube.edges);
  CHECK(BearingFeedback<double>(3, cube.target, VecX::Zero(24), cube.edges, inv, {}).isZero(0));
  // p = 2p* + t has the same bearings: δ = p* + t.
  VecX delta = cube.target;
  for (int i = 0; i < 8; ++i) delta.segment(i * 3, 3) += Stack({{0.5, -1, 2}});
  CHECK(BearingFeedback<double>(3, cube.target, delta, cube.edges, inv, {}).norm() <= 1e-14);
  CHECK(BearingFeedbackTextbook(3, cube.target, VecX(cube.target + delta), cube.edges, {}).norm() <= 1e-14);
}

TEST_CASE("F is −B*_w δ to first order, with full relative precision for tiny δ", "[lib][control_law]") {
  // The identity of math.md §4: F = −B*_w δ + O(‖δ‖²).
  const Formation cube = bc_test::CubeK8();
  const auto inv = InverseEdgeLengths(3, cube.target, cube.edges);
  const MatX Bw = BearingLaplacianDense<double>(3, cube.target, cube.edges, Weighting::kInverseLength);
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  VecX v(24);
  for (int i = 0; i < 24; ++i) v[i] = nd(rng);
  for (double t : {1e-6, 1e-10, 1e-14, 1e-30}) {
    const VecX delta = t * v;
    const VecX lin = -Bw * delta;
    const VecX F = BearingFeedback<double>(3, cube.target, delta, cube.edges, inv, {});
    INFO("t = " << t);
    // Relative error O(t) from the quadratic term plus rounding.
    CHECK((F - lin).norm() <= (10 * t + 1e-13) * lin.norm());
  }
  // The textbook form has an absolute floor near 1e-16: at ‖δ‖ ~ 1e-14 it has
  // lost most digits, which is why the identity is used (math.md §5.2).
  const VecX delta = 1e-14 * v;
  const VecX lin = -Bw * delta;
  const VecX Ft = BearingFeedbackTextbook(3, cube.target, VecX(cube.target + delta), cube.edges, {});
  CHECK((Ft - lin).norm() > 1e-3 * lin.norm());
}

TEST_CASE("cancellation-free F equals the textbook F for moderate δ", "[lib][control_law]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const Formation cube = bc_test::CubeK8();
  const auto inv = InverseEdgeLengths(3, cube.target, cube.edges);
  for (int trial = 0; trial < 50; ++trial) {
    VecX delta(24);
    for (int i = 0; i < 24; ++i) delta[i] = 0.3 * u(rng);
    const VecX F = BearingFeedback<double>(3, cube.target, delta, cube.edges, inv, {});
    const VecX Ft = BearingFeedbackTextbook(3, cube.target, VecX(cube.target + delta), cube.edges, {});
    CHECK((F - Ft).norm() <= 1e-14 * std::max(1.0, Ft.norm()));
  }
}
