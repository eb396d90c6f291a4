// Tests of lib/bearing_laplacian.h against matrices derived by hand.
#include "lib/bearing_laplacian.h"

#include <catch2/catch.hpp>

#include "tests/support/fixtures.h"

using namespace bearing_cert;
using bc_test::Edges;
using bc_test::Stack;

namespace {

MatX M2(double a, double b, double c, double d) {
  MatX m(2, 2);
  m << a, b, c, d;
  return m;
}

// Exact equality where every entry is a short dyadic computation.
void RequireEqual(const MatX& got, const MatX& want, double tol = 0) {
  REQUIRE(got.rows() == want.rows());
  REQUIRE(got.cols() == want.cols());
  INFO("got\n" << got << "\nwant\n" << want);
  CHECK((got - want).cwiseAbs().maxCoeff() <= tol);
}

}  // namespace

TEST_CASE("EdgeBlock is the projector onto e's orthogonal complement, weighted", "[lib][bearing_laplacian]") {
  SECTION("e = (1, 0): P = diag(0, 1)") {
    RequireEqual(EdgeBlock<double>(Stack({{1, 0}}), Weighting::kUnit), M2(0, 0, 0, 1));
  }
  SECTION("e = (2, 0): P is scale free, 1/|e| halves it, |e|^2 quadruples it") {
    const VecX e = Stack({{2, 0}});
    RequireEqual(EdgeBlock<double>(e, Weighting::kUnit), M2(0, 0, 0, 1));
    RequireEqual(EdgeBlock<double>(e, Weighting::kInverseLength), M2(0, 0, 0, 0.5));
    RequireEqual(EdgeBlock<double>(e, Weighting::kSquaredLength), M2(0, 0, 0, 4));
  }
  SECTION("e = (1, 1): P = [[1/2, -1/2], [-1/2, 1/2]]") {
    RequireEqual(EdgeBlock<double>(Stack({{1, 1}}), Weighting::kUnit), M2(0.5, -0.5, -0.5, 0.5));
  }
  SECTION("e = (3, 4): P = I - e e^T/25, squared-length form 25 I - e e^T") {
    RequireEqual(EdgeBlock<double>(Stack({{3, 4}}), Weighting::kUnit), M2(16, -12, -12, 9) / 25.0, 1e-16);
    RequireEqual(EdgeBlock<double>(Stack({{3, 4}}), Weighting::kSquaredLength), M2(16, -12, -12, 9));
    RequireEqual(EdgeBlock<double>(Stack({{3, 4}}), Weighting::kInverseLength), M2(16, -12, -12, 9) / 125.0, 1e-16);
  }
  SECTION("3D: e = (0, 0, -2) gives diag(1, 1, 0)") {
    MatX want = MatX::Identity(3, 3);
    want(2, 2) = 0;
    RequireEqual(EdgeBlock<double>(Stack({{0, 0, -2}}), Weighting::kUnit), want);
  }
  SECTION("P e = 0 and P^2 = P") {
    const VecX e = Stack({{0.3, -1.7, 2.9}});
    const MatX P = EdgeBlock<double>(e, Weighting::kUnit);
    CHECK((P * e).norm() <= 1e-15 * e.norm());
    CHECK((P * P - P).norm() <= 1e-15);
    CHECK(P.trace() == Approx(2.0).epsilon(1e-15));  // rank d − 1 = 2 projector
  }
}

TEST_CASE("B of two agents is [[P, -P], [-P, P]]", "[lib][bearing_laplacian]") {
  const VecX p = Stack({{0, 0}, {3, 4}});
  const MatX P = M2(16, -12, -12, 9) / 25.0;
  MatX want(4, 4);
  want << P, -P, -P, P;
  RequireEqual(BearingLaplacianDense<double>(2, p, Edges({{0, 1}})), want, 1e-16);
  // Orientation of the edge does not matter: P_{-e} = P_e.
  RequireEqual(BearingLaplacianDense<double>(2, p, Edges({{1, 0}})), want, 1e-16);
}

TEST_CASE("B of the right triangle (0,0), (1,0), (0,1)", "[lib][bearing_laplacian]") {
  // P01 = diag(0,1) (e = (1,0)), P02 = diag(1,0) (e = (0,1)),
  // P12 = [[.5,.5],[.5,.5]] (e = (-1,1)).
  const VecX p = Stack({{0, 0}, {1, 0}, {0, 1}});
  const auto edges = Edges({{0, 1}, {0, 2}, {1, 2}});
  const MatX P01 = M2(0, 0, 0, 1), P02 = M2(1, 0, 0, 0), P12 = M2(0.5, 0.5, 0.5, 0.5);
  MatX want(6, 6);
  want << P01 + P02, -P01, -P02,  //
      -P01, P01 + P12, -P12,      //
      -P02, -P12, P02 + P12;
  const MatX B = BearingLaplacianDense<double>(2, p, edges);
  RequireEqual(B, want);
  // Weighted form: edge 1–2 has length √2, so its block is divided by √2.
  MatX want_w(6, 6);
  const MatX Q12 = P12 / std::sqrt(2.0);
  want_w << P01 + P02, -P01, -P02, -P01, P01 + Q12, -Q12, -P02, -Q12, P02 + Q12;
  RequireEqual(BearingLaplacianDense<double>(2, p, edges, Weighting::kInverseLength), want_w, 1e-16);
  // Squared-length form: |e12|² P12 = [[1,1],[1,1]].
  MatX want_s(6, 6);
  const MatX S12 = M2(1, 1, 1, 1);
  want_s << P01 + P02, -P01, -P02, -P01, P01 + S12, -S12, -P02, -S12, P02 + S12;
  RequireEqual(BearingLaplacianDense<double>(2, p, edges, Weighting::kSquaredLength), want_s);
  // The sparse form has the same entries.
  RequireEqual(MatX(BearingLaplacianSparse<double>(2, p, edges)), want);
}

TEST_CASE("incidence matrix and graph Laplacian of a triangle and a star", "[lib][bearing_laplacian]") {
  const auto tri = Edges({{0, 1}, {0, 2}, {1, 2}});
  MatX H(3, 3);
  H << -1, 1, 0,  //
      -1, 0, 1,   //
      0, -1, 1;
  RequireEqual(MatX(IncidenceMatrix(3, tri)), H);
  MatX L(3, 3);
  L << 2, -1, -1, -1, 2, -1, -1, -1, 2;
  RequireEqual(MatX(GraphLaplacian(3, tri)), L);
  RequireEqual(MatX(GraphLaplacian(3, tri)), H.transpose() * H);
  // K3 Laplacian has eigenvalues 0, 3, 3: ‖H‖² = 3.
  Eigen::SelfAdjointEigenSolver<MatX> es(L);
  CHECK(es.eigenvalues()(2) == Approx(3.0).epsilon(1e-14));
  // Star with 4 leaves (centre 2): ‖H‖² = n = 5 (eigenvalues 0, 1, 1, 1, 5).
  const auto star = Edges({{2, 0}, {2, 1}, {3, 2}, {2, 4}});
  Eigen::SelfAdjointEigenSolver<MatX> star_es{MatX(GraphLaplacian(5, star))};
  CHECK(star_es.eigenvalues()(4) == Approx(5.0).epsilon(1e-14));
  CHECK(star_es.eigenvalues()(1) == Approx(1.0).epsilon(1e-14));
  // Row k of H: −1 at the tail, +1 at the head.
  const MatX Hs = MatX(IncidenceMatrix(5, star));
  CHECK(Hs(2, 3) == -1);
  CHECK(Hs(2, 2) == 1);
  CHECK(Hs.rowwise().sum().cwiseAbs().maxCoeff() == 0);
}

TEST_CASE("B = H̄ᵀ diag(P_k) H̄ on a 3D formation", "[lib][bearing_laplacian]") {
  const VecX p = Stack({{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}, {1, 1, 1}});
  const auto edges = Edges({{0, 1}, {0, 2}, {0, 3}, {1, 2}, {2, 3}, {3, 1}, {4, 0}, {4, 2}});
  const int d = 3, n = 5, m = static_cast<int>(edges.size());
  const MatX H = MatX(IncidenceMatrix(n, edges));
  MatX Hbar = MatX::Zero(m * d, n * d);
  for (int k = 0; k < m; ++k)
    for (int i = 0; i < n; ++i) Hbar.block(k * d, i * d, d, d) = H(k, i) * MatX::Identity(d, d);
  MatX D = MatX::Zero(m * d, m * d);
  for (int k = 0; k < m; ++k) {
    const VecX e = p.segment(edges[k].j * d, d) - p.segment(edges[k].i * d, d);
    D.block(k * d, k * d, d, d) = MatX::Identity(d, d) - e * e.transpose() / e.squaredNorm();
  }
  RequireEqual(BearingLaplacianDense<double>(d, p, edges), Hbar.transpose() * D * Hbar, 1e-15);
}

TEST_CASE("PrincipalSubmatrix picks the follower block, dense and sparse alike", "[lib][bearing_laplacian]") {
  const VecX p = Stack({{0, 0}, {1, 0}, {0, 1}});
  const auto edges = Edges({{0, 1}, {0, 2}, {1, 2}});
  const MatX B = BearingLaplacianDense<double>(2, p, edges);
  const std::vector<int> idx = {2, 3, 5};  // agent 1 (x, y) and agent 2 (y)
  const MatX sub = PrincipalSubmatrix<double>(B, idx);
  MatX want(3, 3);
  want << B(2, 2), B(2, 3), B(2, 5), B(3, 2), B(3, 3), B(3, 5), B(5, 2), B(5, 3), B(5, 5);
  RequireEqual(sub, want);
  // For the triangle: agents 1, 2 as followers: [[P01+P12, -P12], [-P12, P02+P12]].
  CHECK(sub(0, 0) == 0.5);
  CHECK(sub(1, 2) == -0.5);
  RequireEqual(MatX(PrincipalSubmatrix(BearingLaplacianSparse<double>(2, p, edges), idx)), want);
}
