// The allocation-free kernel of analysis/ must be the formula of
// lib/control_law.h: same F, and a dual-number J_F·v equal to Eigen's
// AutoDiffScalar through BearingFeedback<S>.
#include <random>

#include <catch2/catch.hpp>

#include "analysis/internal/feedback_kernel.h"
#include "lib/control_law.h"
#include "lib/formation_io.h"

// After Eigen/Core (pulled in above): the unsupported module needs it first.
#include <unsupported/Eigen/AutoDiff>

namespace bc = bearing_cert;
namespace ai = bearing_cert::analysis::internal;

namespace {

bc::Formation Example(const char* name) { return bc::LoadFormation(std::string(BC_SOURCE_DIR) + "/examples/" + name); }

bc::VecX RandomVector(int size, double scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, scale);
  bc::VecX v(size);
  for (int q = 0; q < size; ++q) v[q] = normal(rng);
  return v;
}

}  // namespace

TEST_CASE("FeedbackKernel equals BearingFeedback and its dual part equals AutoDiff", "[analysis][kernel]") {
  for (const char* name : {"cube.json", "six_robots.json"}) {
    SECTION(name) {
      const bc::Formation f = Example(name);
      const ai::FeedbackKernel K(f);
      const std::vector<double> inv = bc::InverseEdgeLengths(f.d, f.target, f.edges);
      const std::vector<bool> mask = f.leader_mask();
      const int dn = f.d * f.n();
      for (unsigned seed = 1; seed <= 5; ++seed) {
        bc::VecX delta = RandomVector(dn, 0.05, seed);
        for (int l : f.leaders) delta.segment(l * f.d, f.d).setZero();
        const bc::VecX v = RandomVector(dn, 1.0, 100 + seed);
        const bc::VecX ref = bc::BearingFeedback<double>(f.d, f.target, delta, f.edges, inv, mask);
        bc::VecX F(dn);
        K.Eval(delta.data(), F.data());
        // Same operations in the same order: equal to rounding.
        REQUIRE((F - ref).norm() <= 1e-15 * (1.0 + ref.norm()));

        using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
        bc::Vec<AD> x(dn);
        for (int q = 0; q < dn; ++q) x[q] = AD(delta[q], Eigen::Matrix<double, 1, 1>(v[q]));
        const bc::Vec<AD> y = bc::BearingFeedback<AD>(f.d, f.target, x, f.edges, inv, mask);
        bc::VecX JFv_ref(dn);
        for (int q = 0; q < dn; ++q) JFv_ref[q] = y[q].derivatives()[0];
        bc::VecX F2, JFv;
        K.EvalWithDerivative(delta, v, &F2, &JFv);
        REQUIRE((F2 - ref).norm() <= 1e-15 * (1.0 + ref.norm()));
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

TEST_CASE("J_F(0) is -B*_w: F(eps v)/eps -> -B_w v with relative precision at tiny eps", "[analysis][kernel]") {
  // math.md §4: the cancellation-free form keeps full relative precision as δ → 0,
  // so F(εv)/ε equals the linearisation even at ε = 1e-200.
  const bc::Formation f = Example("cube.json");
  const ai::FeedbackKernel K(f);
  const int dn = f.d * f.n();
  const bc::VecX v = RandomVector(dn, 1.0, 7);
  bc::VecX F1, J0v;
  K.EvalWithDerivative(bc::VecX::Zero(dn), v, &F1, &J0v);
  REQUIRE(F1.isZero(0.0));
  for (double eps : {1e-20, 1e-100, 1e-200}) {
    const bc::VecX delta = eps * v;
    bc::VecX F(dn);
    K.Eval(delta.data(), F.data());
    REQUIRE((F / eps - J0v).norm() <= 1e-12 * J0v.norm());
  }
  // J_F(0) is symmetric negative semidefinite (−B_w): vᵀJw = wᵀJv, vᵀJv ≤ 0.
  const bc::VecX w = RandomVector(dn, 1.0, 8);
  bc::VecX F2, J0w;
  K.EvalWithDerivative(bc::VecX::Zero(dn), w, &F2, &J0w);
  REQUIRE(std::abs(v.dot(J0w) - w.dot(J0v)) <= 1e-12 * v.norm() * w.norm());
  REQUIRE(v.dot(J0v) <= 0.0);
}

TEST_CASE("The finite-time kernel is the per-edge vector power of the same terms", "[analysis][kernel]") {
  const bc::Formation f = Example("cube.json");
  const double alpha = 0.5;
  const ai::FeedbackKernel K1(f), Ka(f, alpha);
  const int dn = f.d * f.n();
  const bc::VecX delta = RandomVector(dn, 0.05, 11);
  bc::VecX Fa(dn);
  Ka.Eval(delta.data(), Fa.data());
  // Reference: sum over edges of ‖t_k‖^{α−1} t_k, each t_k from a one-edge formation.
  bc::VecX ref = bc::VecX::Zero(dn);
  for (const bc::Edge& e : f.edges) {
    bc::Formation one = f;
    one.edges = {e};
    const ai::FeedbackKernel Ke(one);
    bc::VecX t(dn);
    Ke.Eval(delta.data(), t.data());
    const double tn = t.segment(e.i * f.d, f.d).norm();
    ref += std::pow(tn, alpha - 1.0) * t;
  }
  REQUIRE((Fa - ref).norm() <= 1e-13 * ref.norm());
  // Antisymmetric edge terms: Σ_i u_i = 0 (centroid kept); each term ⊥ e_ij: pᵀu = 0 (scale kept).
  bc::VecX sum = bc::VecX::Zero(f.d);
  for (int i = 0; i < f.n(); ++i) sum += Fa.segment(i * f.d, f.d);
  REQUIRE(sum.norm() <= 1e-14 * Fa.norm());
  const bc::VecX p = f.target + delta;
  REQUIRE(std::abs(p.dot(Fa)) <= 1e-13 * p.norm() * Fa.norm());
}
