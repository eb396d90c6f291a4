// Tests of lib/spectrum.h: hand values, a 50-digit recomputation, residuals,
// dense path against sparse path, the trivial null space.
#include "lib/spectrum.h"

#include <random>

#include <catch2/catch.hpp>

#include "lib/bearing_laplacian.h"
#include "tests/support/fixtures.h"
#include "tests/support/high_precision.h"

using namespace bearing_cert;
using bc_test::Big;
using bc_test::Edges;
using bc_test::RelClose;
using bc_test::Stack;

namespace {

SpectrumResult Spectrum(const Formation& f, SpectrumOptions::Path path = SpectrumOptions::Path::kAuto) {
  SpectrumOptions o;
  o.path = path;
  return ComputeSpectrum(f, o);
}

// Recomputes ‖Av − λv‖ for a returned unit eigenvector.
double Residual(const MatX& A, const EigenEstimate& e) {
  REQUIRE(e.vector.size() == A.rows());
  CHECK(e.vector.norm() == Approx(1.0).epsilon(1e-12));
  return (A * e.vector - e.value * e.vector).norm();
}

// A well-conditioned random formation: integer coordinates in [-20, 20]^d,
// a Hamiltonian path (connected) plus each other pair with probability q.
Formation RandomFormation(int d, int n, double q, unsigned seed, int n_leaders = 0) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> coord(-20, 20);
  std::uniform_real_distribution<double> u(0, 1);
  VecX p(d * n);
  for (int i = 0; i < n; ++i) {
    bool fresh = false;
    while (!fresh) {
      for (int k = 0; k < d; ++k) p[i * d + k] = coord(rng);
      fresh = true;
      for (int j = 0; j < i && fresh; ++j) fresh = p.segment(j * d, d) != p.segment(i * d, d);
    }
  }
  std::vector<Edge> edges;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (j == i + 1 || u(rng) < q) edges.push_back({i, j});
  std::vector<int> leaders;
  for (int l = 0; l < n_leaders; ++l) leaders.push_back(l);
  return bc_test::MakeFormation(d, p, edges, leaders);
}

}  // namespace

TEST_CASE("two agents: λ_{d+2} = ‖B‖ = 2, λ_w = 2/‖e‖, ‖H‖² = 2", "[lib][spectrum]") {
  // B = [[P,-P],[-P,P]] = [[1,-1],[-1,1]] ⊗ P with P a rank-1 projector: the
  // only nonzero eigenvalue is 2·1 = 2, and it is λ_{d+2} = λ_4 (dn = 4).
  const Formation f = bc_test::MakeFormation(2, Stack({{0, 0}, {3, 4}}), Edges({{0, 1}}));
  const SpectrumResult s = Spectrum(f);
  REQUIRE(s.ok);
  CHECK(s.path == "dense");
  CHECK(s.dn == 4);
  CHECK(s.expected_rank == 1);
  CHECK(s.rank == 1);
  CHECK(s.rigid_estimate());
  CHECK(s.lambda_d2.value == Approx(2.0).epsilon(1e-14));
  CHECK(s.lambda_w.value == Approx(0.4).epsilon(1e-14));
  CHECK(s.B_norm.value == Approx(2.0).epsilon(1e-14));
  CHECK(s.H_norm2.value == Approx(2.0).epsilon(1e-14));
  CHECK_FALSE(s.has_ff);
}

TEST_CASE("TrivialNullSpace is an orthonormal basis of span{1⊗I_d, p} in ker B", "[lib][spectrum]") {
  const Formation f = RandomFormation(3, 9, 0.6, 1);
  const MatX Q = TrivialNullSpace(3, f.target);
  REQUIRE(Q.rows() == 27);
  REQUIRE(Q.cols() == 4);
  CHECK((Q.transpose() * Q - MatX::Identity(4, 4)).norm() <= 1e-14);
  const MatX B = BearingLaplacianDense<double>(3, f.target, f.edges);
  CHECK((B * Q).norm() <= 1e-13 * B.norm());
  // p itself lies in span Q.
  const VecX p = f.target;
  CHECK((p - Q * (Q.transpose() * p)).norm() <= 1e-13 * p.norm());
}

TEST_CASE("the cube: every quantity against a 50-digit recomputation", "[lib][spectrum]") {
  const Formation f = bc_test::Example("cube.json");
  const SpectrumResult s = Spectrum(f);
  REQUIRE(s.ok);
  const bc_test::HpSpectrum hp = bc_test::ComputeHpSpectrum(f);
  INFO("lambda_d2 hp = " << bc_test::Str(hp.lambda_d2));
  CHECK(RelClose(s.lambda_d2.value, hp.lambda_d2, 1e-12));
  CHECK(RelClose(s.lambda_w.value, hp.lambda_w, 1e-12));
  CHECK(RelClose(s.B_norm.value, hp.B_norm, 1e-12));
  // K8: graph Laplacian 8I − 11ᵀ, ‖H‖² = 8 exactly.
  CHECK(s.H_norm2.value == Approx(8.0).epsilon(1e-14));
  CHECK(abs(hp.H_norm2 - 8) < Big("1e-40"));
  CHECK(s.rank == 20);
  CHECK(s.expected_rank == 20);
  CHECK(s.rigid_estimate());
  CHECK(s.rank_is_count);
  // Tolerance as documented: dn·ε·‖B*‖.
  CHECK(s.rank_tolerance == Approx(24 * std::numeric_limits<double>::epsilon() * s.B_norm.value));
}

TEST_CASE("every returned eigenpair passes a recomputed residual check", "[lib][spectrum]") {
  for (const char* name : {"cube.json", "six_robots.json"}) {
    const Formation f = bc_test::Example(name);
    const SpectrumResult s = Spectrum(f);
    INFO(name);
    REQUIRE(s.ok);
    const MatX B = BearingLaplacianDense<double>(f.d, f.target, f.edges);
    const MatX Bw = BearingLaplacianDense<double>(f.d, f.target, f.edges, Weighting::kInverseLength);
    const double tol = 1e-12 * B.norm();
    CHECK(Residual(B, s.lambda_d2) <= tol);
    CHECK(Residual(B, s.B_norm) <= tol);
    CHECK(Residual(Bw, s.lambda_w) <= tol);
    CHECK(Residual(MatX(GraphLaplacian(f.n(), f.edges)), s.H_norm2) <= 1e-12 * s.H_norm2.value);
    // The λ_{d+2} eigenvector is orthogonal to the trivial null space.
    const MatX Q = TrivialNullSpace(f.d, f.target);
    CHECK((Q.transpose() * s.lambda_d2.vector).norm() <= 1e-10);
    if (s.has_ff) {
      const auto ff = f.follower_coordinates();
      CHECK(Residual(PrincipalSubmatrix<double>(B, ff), s.lambda_ff) <= tol);
      CHECK(Residual(PrincipalSubmatrix<double>(Bw, ff), s.lambda_w_ff) <= tol);
    }
  }
}

TEST_CASE("the six-robot leader-follower formation against 50 digits", "[lib][spectrum]") {
  const Formation f = bc_test::Example("six_robots.json");
  const SpectrumResult s = Spectrum(f);
  REQUIRE(s.ok);
  REQUIRE(s.has_ff);
  const bc_test::HpSpectrum hp = bc_test::ComputeHpSpectrum(f);
  CHECK(RelClose(s.lambda_d2.value, hp.lambda_d2, 1e-12));
  CHECK(RelClose(s.lambda_ff.value, hp.lambda_ff, 1e-12));
  CHECK(RelClose(s.lambda_w_ff.value, hp.lambda_w_ff, 1e-12));
  CHECK(RelClose(s.lambda_w.value, hp.lambda_w, 1e-12));
  CHECK(RelClose(s.H_norm2.value, hp.H_norm2, 1e-12));
  // B_ff ≻ 0 for a rigid target with at least two leaders.
  CHECK(s.lambda_ff.value > 0);
}

TEST_CASE("the box is not rigid: rank below dn − d − 1", "[lib][spectrum]") {
  const Formation f = bc_test::Example("box_not_rigid.json");
  const SpectrumResult s = Spectrum(f);
  CHECK(s.rank < s.expected_rank);
  CHECK_FALSE(s.rigid_estimate());
  CHECK(std::abs(s.lambda_d2.value) <= 1e-12 * s.B_norm.value);
  // Every edge is axis-parallel, so B v = 0 iff v_j − v_i ∥ e_ij on each edge:
  // the y-velocity is constant on each face y = ±1 (joined by x- and z-edges),
  // likewise x and z. Kernel dimension 3·2 = 6 (translations + three
  // independent axis stretches), so rank = 24 − 6 = 18 < 20.
  CHECK(s.rank == 18);
}

TEST_CASE("dense and sparse paths agree", "[lib][spectrum][sparse]") {
  struct Case {
    int d, n, leaders;
    unsigned seed;
  };
  for (const Case& c : {Case{2, 30, 0, 2}, Case{3, 25, 0, 3}, Case{2, 30, 3, 4}, Case{3, 20, 2, 5}}) {
    const Formation f = RandomFormation(c.d, c.n, 0.3, c.seed, c.leaders);
    const SpectrumResult dn = Spectrum(f, SpectrumOptions::Path::kDense);
    const SpectrumResult sp = Spectrum(f, SpectrumOptions::Path::kSparse);
    INFO("d = " << c.d << ", n = " << c.n << ", leaders = " << c.leaders << ": " << sp.message);
    REQUIRE(dn.ok);
    REQUIRE(sp.ok);
    CHECK(sp.path == "sparse");
    const double scale = dn.B_norm.value;
    CHECK(std::abs(dn.lambda_d2.value - sp.lambda_d2.value) <= 1e-10 * scale);
    CHECK(std::abs(dn.lambda_w.value - sp.lambda_w.value) <= 1e-10 * scale);
    CHECK(std::abs(dn.B_norm.value - sp.B_norm.value) <= 1e-10 * scale);
    CHECK(std::abs(dn.H_norm2.value - sp.H_norm2.value) <= 1e-10 * dn.H_norm2.value);
    CHECK(sp.rank == dn.rank);
    if (c.leaders) {
      CHECK(std::abs(dn.lambda_ff.value - sp.lambda_ff.value) <= 1e-10 * scale);
      CHECK(std::abs(dn.lambda_w_ff.value - sp.lambda_w_ff.value) <= 1e-10 * scale);
    }
    // Sparse residuals, recomputed.
    const MatX B = BearingLaplacianDense<double>(f.d, f.target, f.edges);
    CHECK(Residual(B, sp.lambda_d2) <= 1e-8 * scale);
  }
}

TEST_CASE("kAuto switches to the sparse path above dense_max_dim", "[lib][spectrum][sparse]") {
  const Formation f = RandomFormation(2, 40, 0.2, 9);
  SpectrumOptions o;
  o.dense_max_dim = 60;
  const SpectrumResult s = ComputeSpectrum(f, o);
  CHECK(s.path == "sparse");
  CHECK_FALSE(s.rank_is_count);
  o.dense_max_dim = 80;
  CHECK(ComputeSpectrum(f, o).path == "dense");
}

TEST_CASE("ComputeLambdaD2 equals ComputeSpectrum's λ_{d+2} on both paths", "[lib][spectrum][sparse]") {
  for (unsigned seed : {21u, 22u}) {
    const Formation f = RandomFormation(2 + seed % 2, 30, 0.3, seed);
    for (auto path : {SpectrumOptions::Path::kDense, SpectrumOptions::Path::kSparse}) {
      SpectrumOptions o;
      o.path = path;
      const EigenEstimate e = ComputeLambdaD2(f, o);
      const SpectrumResult s = ComputeSpectrum(f, o);
      INFO("seed " << seed << (path == SpectrumOptions::Path::kDense ? " dense" : " sparse"));
      REQUIRE(e.ok);
      CHECK(std::abs(e.value - s.lambda_d2.value) <= 1e-10 * s.B_norm.value);
      const MatX B = BearingLaplacianDense<double>(f.d, f.target, f.edges);
      CHECK(Residual(B, e) <= 1e-8 * s.B_norm.value);
      const bc_test::HpSpectrum hp = bc_test::ComputeHpSpectrum(f);
      CHECK(std::abs(e.value - bc_test::ToDouble(hp.lambda_d2)) <= 1e-10 * s.B_norm.value);
    }
  }
  // A non-rigid target: λ_{d+2} = 0 on both paths.
  const Formation box = bc_test::Example("box_not_rigid.json");
  SpectrumOptions o;
  o.path = SpectrumOptions::Path::kSparse;
  CHECK(std::abs(ComputeLambdaD2(box, o).value) <= 1e-9);
  CHECK(std::abs(ComputeLambdaD2(box).value) <= 1e-12);
}
