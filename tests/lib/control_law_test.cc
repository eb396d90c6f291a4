// Tests of lib/control_law.h: the one feedback kernel, the formula the
// integrator runs, against hand values, the textbook form, the linearisation
// −B*_w δ, Eigen's AutoDiffScalar (its dual part) and interval arithmetic.
#include "lib/control_law.h"

#include <random>

#include <catch2/catch.hpp>

#include "lib/bearing_laplacian.h"
#include "lib/formation_io.h"
#include "tests/support/fixtures.h"
#include "verify/interval.h"

// After Eigen/Core (pulled in above): the unsupported module needs it first.
#include <unsupported/Eigen/AutoDiff>

using namespace bearing_cert;
using bc_test::Edges;
using bc_test::Stack;

namespace {

Formation Example(const char* name) { return LoadFormation(std::string(BC_SOURCE_DIR) + "/examples/" + name); }

VecX RandomVector(int size, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  VecX v(size);
  for (int q = 0; q < size; ++q) v[q] = normal(rng);
  return v;
}

VecX Feedback(int d, const VecX& target, const VecX& delta, const std::vector<Edge>& edges,
              const std::vector<bool>& leader) {
  return FeedbackKernel(d, target, edges, leader)(delta);
}

}  // namespace

TEST_CASE("F of two agents by hand", "[lib][control_law]") {
  // p* = (0,0), (1,0); agent 1 displaced to (1,1). g = (1,1)/√2, g* = (1,0):
  // P_g g* = g* − g(gᵀg*) = (1/2, −1/2). F_0 = −P_g g* = (−1/2, 1/2), F_1 = (1/2, −1/2).
  const VecX target = Stack({{0, 0}, {1, 0}});
  const auto edges = Edges({{0, 1}});
  const VecX delta = Stack({{0, 0}, {0, 1}});
  const VecX want = Stack({{-0.5, 0.5}, {0.5, -0.5}});
  const std::vector<double> inv = InverseEdgeLengths(2, target, edges);
  REQUIRE(inv == std::vector<double>{1.0});
  const VecX F = Feedback(2, target, delta, edges, {});
  CHECK((F - want).norm() <= 1e-16);
  const VecX Ft = BearingFeedbackTextbook(2, target, VecX(target + delta), edges, {});
  CHECK((Ft - want).norm() <= 1e-15);
  SECTION("the edge orientation does not matter") {
    CHECK((Feedback(2, target, delta, Edges({{1, 0}}), {}) - want).norm() <= 1e-16);
  }
  SECTION("leaders get F = 0, followers keep theirs") {
    const VecX Fl = Feedback(2, target, delta, edges, {true, false});
    CHECK(Fl.head(2).isZero(0));
    CHECK((Fl.tail(2) - want.tail(2)).norm() <= 1e-16);
    const VecX Ftl = BearingFeedbackTextbook(2, target, VecX(target + delta), edges, {true, false});
    CHECK(Ftl.head(2).isZero(0));
  }
  SECTION("the run-time dimension path (D = 0) is the same formula") {
    // d = 1 takes EvalD<S, 0>: two agents on a line, the bearing never changes.
    const VecX t1 = Stack({{0}, {2}});
    CHECK(Feedback(1, t1, Stack({{0.25}, {-0.5}}), edges, {}).isZero(0));
  }
}

TEST_CASE("The kernel rejects a dimension outside [1, 64]", "[lib][control_law]") {
  CHECK_THROWS_AS(FeedbackKernel(0, VecX::Zero(2), Edges({{0, 1}}), {}), std::invalid_argument);
  CHECK_THROWS_AS(FeedbackKernel(65, VecX::Zero(130), Edges({{0, 1}}), {}), std::invalid_argument);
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
  const FeedbackKernel K(3, cube.target, cube.edges, {});
  CHECK(K(VecX(VecX::Zero(24))).isZero(0));
  // p = 2p* + t has the same bearings: δ = p* + t.
  VecX delta = cube.target;
  for (int i = 0; i < 8; ++i) delta.segment(i * 3, 3) += Stack({{0.5, -1, 2}});
  CHECK(K(delta).norm() <= 1e-14);
  CHECK(BearingFeedbackTextbook(3, cube.target, VecX(cube.target + delta), cube.edges, {}).norm() <= 1e-14);
}

TEST_CASE("F is −B*_w δ to first order, with full relative precision for tiny δ", "[lib][control_law]") {
  // The identity of docs/theory.md §4: F = −B*_w δ + O(‖δ‖²).
  const Formation cube = bc_test::CubeK8();
  const FeedbackKernel K(3, cube.target, cube.edges, {});
  const MatX Bw = BearingLaplacianDense<double>(3, cube.target, cube.edges, Weighting::kInverseLength);
  const VecX v = RandomVector(24, 1.0, 3);
  for (double t : {1e-6, 1e-10, 1e-14, 1e-30}) {
    const VecX delta = t * v;
    const VecX lin = -Bw * delta;
    const VecX F = K(delta);
    INFO("t = " << t);
    // Relative error O(t) from the quadratic term plus rounding.
    CHECK((F - lin).norm() <= (10 * t + 1e-13) * lin.norm());
  }
  // The textbook form has an absolute floor near 1e-16: at ‖δ‖ ~ 1e-14 it has
  // lost most digits, which is why the identity is used (docs/theory.md §5.2).
  const VecX delta = 1e-14 * v;
  const VecX lin = -Bw * delta;
  const VecX Ft = BearingFeedbackTextbook(3, cube.target, VecX(cube.target + delta), cube.edges, {});
  CHECK((Ft - lin).norm() > 1e-3 * lin.norm());
}

TEST_CASE("cancellation-free F equals the textbook F for moderate δ", "[lib][control_law]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const Formation cube = bc_test::CubeK8();
  const FeedbackKernel K(3, cube.target, cube.edges, {});
  for (int trial = 0; trial < 50; ++trial) {
    VecX delta(24);
    for (int i = 0; i < 24; ++i) delta[i] = 0.3 * u(rng);
    const VecX F = K(delta);
    const VecX Ft = BearingFeedbackTextbook(3, cube.target, VecX(cube.target + delta), cube.edges, {});
    CHECK((F - Ft).norm() <= 1e-14 * std::max(1.0, Ft.norm()));
  }
}

TEST_CASE("The kernel equals the textbook F and its dual part equals AutoDiff on the examples", "[lib][control_law]") {
  for (const char* name : {"cube.json", "six_robots.json"}) {
    SECTION(name) {
      const Formation f = Example(name);
      const FeedbackKernel K(f);
      const std::vector<bool> mask = f.leader_mask();
      const int dn = f.d * f.n();
      for (unsigned seed = 1; seed <= 5; ++seed) {
        VecX delta = RandomVector(dn, 0.05, seed);
        for (int l : f.leaders) delta.segment(l * f.d, f.d).setZero();
        const VecX v = RandomVector(dn, 1.0, 100 + seed);
        const VecX ref = BearingFeedbackTextbook(f.d, f.target, VecX(f.target + delta), f.edges, mask);
        VecX F(dn);
        K.Eval(delta.data(), F.data());
        REQUIRE((F - ref).norm() <= 1e-14 * (1.0 + ref.norm()));

        using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
        Vec<AD> x(dn);
        for (int q = 0; q < dn; ++q) x[q] = AD(delta[q], Eigen::Matrix<double, 1, 1>(v[q]));
        const Vec<AD> y = K(x);
        VecX JFv_ref(dn);
        for (int q = 0; q < dn; ++q) JFv_ref[q] = y[q].derivatives()[0];
        VecX F2, JFv;
        K.EvalWithDerivative(delta, v, &F2, &JFv);
        // The dual evaluation runs the same operations as the double one.
        REQUIRE((F2 - F).norm() == 0.0);
        REQUIRE((JFv - JFv_ref).norm() <= 1e-13 * (1.0 + JFv_ref.norm()));
        // Leaders never move: their rows of F and J_F are exactly 0.
        for (int l : f.leaders) {
          REQUIRE(F.segment(l * f.d, f.d).isZero(0.0));
          REQUIRE(JFv.segment(l * f.d, f.d).isZero(0.0));
        }
      }
    }
  }
}

TEST_CASE("The kernel in interval arithmetic encloses the double evaluation", "[lib][control_law][interval]") {
  for (const char* name : {"cube.json", "six_robots.json"}) {
    SECTION(name) {
      const Formation f = Example(name);
      const FeedbackKernel K(f);
      const int dn = f.d * f.n();
      for (unsigned seed = 1; seed <= 3; ++seed) {
        VecX delta = RandomVector(dn, 0.05, seed);
        for (int l : f.leaders) delta.segment(l * f.d, f.d).setZero();
        const VecX F = K(delta);
        const IVec FI = K(ToInterval(delta));
        for (int q = 0; q < dn; ++q) {
          INFO(name << " seed " << seed << " q " << q << ": " << F[q] << " vs [" << Lo(FI[q]) << ", " << Hi(FI[q])
                    << "]");
          REQUIRE(Lo(FI[q]) <= F[q]);
          REQUIRE(F[q] <= Hi(FI[q]));
          // A point input gives a tight enclosure (a few ulps of the terms).
          REQUIRE(Hi(FI[q]) - Lo(FI[q]) <= 1e-13 * (1.0 + std::abs(F[q])));
        }
        for (int l : f.leaders)
          for (int c = 0; c < f.d; ++c) REQUIRE((Lo(FI[l * f.d + c]) == 0.0 && Hi(FI[l * f.d + c]) == 0.0));
      }
      // A box of deviations: the enclosure contains F at its corners' midpoint and a vertex.
      const VecX mid = RandomVector(dn, 0.05, 9);
      IVec box(dn);
      for (int q = 0; q < dn; ++q) box[q] = Interval(mid[q] - 1e-9, mid[q] + 1e-9);
      const IVec FB = K(box);
      VecX corner = mid;
      for (int q = 0; q < dn; ++q) corner[q] += (q % 2 ? 1e-9 : -1e-9);
      for (const VecX& p : {mid, corner}) {
        const VecX Fp = K(p);
        for (int q = 0; q < dn; ++q) REQUIRE((Lo(FB[q]) <= Fp[q] && Fp[q] <= Hi(FB[q])));
      }
    }
  }
  SECTION("alpha != 1 needs PowPositive: intervals refuse it") {
    const Formation f = Example("cube.json");
    const FeedbackKernel Ka(f, 0.5);
    CHECK_THROWS_AS(Ka(ToInterval(VecX(VecX::Zero(f.d * f.n())))), std::invalid_argument);
  }
}

TEST_CASE("J_F(0) is -B*_w: F(eps v)/eps -> -B_w v with relative precision at tiny eps", "[lib][control_law]") {
  // docs/theory.md §4: the cancellation-free form keeps full relative precision as δ → 0,
  // so F(εv)/ε equals the linearisation even at ε = 1e-200.
  const Formation f = Example("cube.json");
  const FeedbackKernel K(f);
  const int dn = f.d * f.n();
  const VecX v = RandomVector(dn, 1.0, 7);
  VecX F1, J0v;
  K.EvalWithDerivative(VecX::Zero(dn), v, &F1, &J0v);
  REQUIRE(F1.isZero(0.0));
  const MatX Bw = BearingLaplacianDense<double>(f.d, f.target, f.edges, Weighting::kInverseLength);
  REQUIRE((J0v + Bw * v).norm() <= 1e-13 * J0v.norm());
  for (double eps : {1e-20, 1e-100, 1e-200}) {
    const VecX delta = eps * v;
    VecX F(dn);
    K.Eval(delta.data(), F.data());
    REQUIRE((F / eps - J0v).norm() <= 1e-12 * J0v.norm());
  }
  // J_F(0) is symmetric negative semidefinite (−B_w): vᵀJw = wᵀJv, vᵀJv ≤ 0.
  const VecX w = RandomVector(dn, 1.0, 8);
  VecX F2, J0w;
  K.EvalWithDerivative(VecX::Zero(dn), w, &F2, &J0w);
  REQUIRE(std::abs(v.dot(J0w) - w.dot(J0v)) <= 1e-12 * v.norm() * w.norm());
  REQUIRE(v.dot(J0v) <= 0.0);
}

TEST_CASE("The finite-time kernel is the per-edge vector power of the same terms", "[lib][control_law]") {
  const Formation f = Example("cube.json");
  const double alpha = 0.5;
  const FeedbackKernel Ka(f, alpha);
  const int dn = f.d * f.n();
  const VecX delta = RandomVector(dn, 0.05, 11);
  VecX Fa(dn);
  Ka.Eval(delta.data(), Fa.data());
  // Reference: sum over edges of ‖t_k‖^{α−1} t_k, each t_k from a one-edge formation.
  VecX ref = VecX::Zero(dn);
  for (const Edge& e : f.edges) {
    Formation one = f;
    one.edges = {e};
    const FeedbackKernel Ke(one);
    VecX t(dn);
    Ke.Eval(delta.data(), t.data());
    const double tn = t.segment(e.i * f.d, f.d).norm();
    ref += std::pow(tn, alpha - 1.0) * t;
  }
  REQUIRE((Fa - ref).norm() <= 1e-13 * ref.norm());
  // Antisymmetric edge terms: Σ_i u_i = 0 (centroid kept); each term ⊥ e_ij: pᵀu = 0 (scale kept).
  VecX sum = VecX::Zero(f.d);
  for (int i = 0; i < f.n(); ++i) sum += Fa.segment(i * f.d, f.d);
  REQUIRE(sum.norm() <= 1e-14 * Fa.norm());
  const VecX p = f.target + delta;
  REQUIRE(std::abs(p.dot(Fa)) <= 1e-13 * p.norm() * Fa.norm());
  // Its dual part is the derivative of the power law too (finite difference).
  const VecX v = RandomVector(dn, 1.0, 12);
  VecX F0, JFv;
  Ka.EvalWithDerivative(delta, v, &F0, &JFv);
  const double hstep = 1e-6;
  const VecX fd = (Ka(VecX(delta + hstep * v)) - Ka(VecX(delta - hstep * v))) / (2 * hstep);
  REQUIRE((JFv - fd).norm() <= 1e-6 * (1.0 + JFv.norm()));
}
