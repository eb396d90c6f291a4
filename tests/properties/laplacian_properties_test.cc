// Properties of lib/ over random connected formations in R² and R³ (issue 2,
// item 9): B ⪰ 0, B(1⊗I_d) = 0, Bp = 0, B = H̄ᵀdiag(P)H̄, sparse = dense,
// invariance of rank and λ under translation, rotation and scaling, residuals
// of every eigenpair, dense path = sparse path, F = textbook F.
#include <cmath>

#include <rapidcheck/catch.h>

#include "lib/bearing_laplacian.h"
#include "lib/control_law.h"
#include "lib/geometry.h"
#include "lib/spectrum.h"
#include "tests/support/generators.h"
#include "tests/support/high_precision.h"

using namespace bearing_cert;
using bc_test::FormationShape;
using bc_test::GenFormation;

namespace {

FormationShape Shape(int d, int n_max = 8) {
  FormationShape s;
  s.d = d;
  s.n_max = n_max;
  s.allow_leaders = true;
  return s;
}

MatX Hbar(const Formation& f) {
  const int d = f.d, n = f.n(), m = f.m();
  const MatX H = MatX(IncidenceMatrix(n, f.edges));
  MatX out = MatX::Zero(m * d, n * d);
  for (int k = 0; k < m; ++k)
    for (int i = 0; i < n; ++i) out.block(k * d, i * d, d, d) = H(k, i) * MatX::Identity(d, d);
  return out;
}

// A rotation of R^d from d(d−1)/2 random Givens angles.
MatX RandomRotation(int d) {
  MatX R = MatX::Identity(d, d);
  for (int a = 0; a < d; ++a)
    for (int b = a + 1; b < d; ++b) {
      const double t = *bc_test::Uni(0, 6283) / 1000.0;
      MatX G = MatX::Identity(d, d);
      G(a, a) = G(b, b) = std::cos(t);
      G(a, b) = -std::sin(t);
      G(b, a) = std::sin(t);
      R = G * R;
    }
  return R;
}

VecX Transform(int d, const VecX& p, const MatX& R, const VecX& t, double s) {
  VecX q(p.size());
  for (Eigen::Index i = 0; i < p.size() / d; ++i) q.segment(i * d, d) = s * (R * p.segment(i * d, d)) + t;
  return q;
}

double Lambda(const MatX& A, int k) {
  Eigen::SelfAdjointEigenSolver<MatX> es(A, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(k);
}

}  // namespace

TEST_CASE("bearing Laplacian structure on random formations", "[properties][lib][bearing_laplacian]") {
  for (int d : {2, 3}) {
    rc::prop("B ⪰ 0, B(1⊗I) = 0, Bp = 0, B = H̄ᵀdiag(P)H̄ (d = " + std::to_string(d) + ")", [d] {
      const Formation f = *GenFormation(Shape(d));
      const MatX B = BearingLaplacianDense<double>(d, f.target, f.edges);
      const double nb = std::max(1.0, B.norm());
      RC_ASSERT((B - B.transpose()).norm() == 0.0);
      RC_ASSERT(Lambda(B, 0) >= -1e-13 * nb);
      const int n = f.n();
      for (int k = 0; k < d; ++k) {
        VecX one = VecX::Zero(d * n);
        for (int i = 0; i < n; ++i) one[i * d + k] = 1;
        RC_ASSERT((B * one).norm() <= 1e-14 * nb * std::sqrt(n));
      }
      RC_ASSERT((B * f.target).norm() <= 1e-14 * nb * f.target.norm());
      // The same structure on the edge-scaled integer matrix, exactly: for
      // integer coordinates its entries are small integers.
      Formation g = f;
      g.target = g.target * 4.0;  // k/2^s, s ≤ 2 → integers
      const MatX K = BearingLaplacianDense<double>(d, g.target, g.edges, Weighting::kSquaredLength);
      RC_ASSERT((K * g.target).isZero(0));
      VecX ones = VecX::Ones(d * n);
      RC_ASSERT((K * ones).isZero(0));
      // Factorisation through the incidence matrix.
      const MatX Hb = Hbar(f);
      MatX D = MatX::Zero(f.m() * d, f.m() * d);
      for (int k = 0; k < f.m(); ++k) {
        const VecX e = f.target.segment(f.edges[k].j * d, d) - f.target.segment(f.edges[k].i * d, d);
        D.block(k * d, k * d, d, d) = EdgeBlock<double>(e, Weighting::kUnit);
      }
      RC_ASSERT((Hb.transpose() * D * Hb - B).norm() <= 1e-15 * nb);
      // Graph Laplacian = HᵀH.
      const MatX H = MatX(IncidenceMatrix(n, f.edges));
      RC_ASSERT((MatX(GraphLaplacian(n, f.edges)) - H.transpose() * H).norm() == 0.0);
      // Sparse = dense, for every weighting.
      for (Weighting w : {Weighting::kUnit, Weighting::kInverseLength, Weighting::kSquaredLength}) {
        const MatX Bd = BearingLaplacianDense<double>(d, f.target, f.edges, w);
        const MatX Bs = MatX(BearingLaplacianSparse<double>(d, f.target, f.edges, w));
        RC_ASSERT((Bd - Bs).norm() <= 1e-15 * std::max(1.0, Bd.norm()));
      }
    });
  }
}

TEST_CASE("rank and λ are invariant under translation and rotation, λ under scaling", "[properties][lib][spectrum]") {
  for (int d : {2, 3}) {
    rc::prop("invariance (d = " + std::to_string(d) + ")", [d] {
      Formation f = *GenFormation(Shape(d));
      f.leaders.clear();
      const MatX R = RandomRotation(d);
      VecX t(d);
      for (int k = 0; k < d; ++k) t[k] = *bc_test::Uni(-1000, 1001) / 8.0;
      const double s = *rc::gen::element(1e-3, 0.37, 3.0, 1e3);
      RC_TAG(s);
      Formation g = f;
      g.target = Transform(d, f.target, R, t, s);
      const SpectrumResult a = ComputeSpectrum(f), b = ComputeSpectrum(g);
      const double scale = a.B_norm.value;
      // λ_{d+2}(B) is invariant under similarity; ‖B‖ too.
      RC_ASSERT(std::abs(a.lambda_d2.value - b.lambda_d2.value) <= 1e-10 * scale);
      RC_ASSERT(std::abs(a.B_norm.value - b.B_norm.value) <= 1e-10 * scale);
      // B_w scales as 1/s.
      RC_ASSERT(std::abs(a.lambda_w.value - s * b.lambda_w.value) <= 1e-10 * a.lambda_w.value + 1e-10 * scale);
      // The rank agrees wherever the float estimate is not borderline.
      if (a.lambda_d2.value > 1e-8 * scale || a.lambda_d2.value < 1e-14 * scale) RC_ASSERT(a.rank == b.rank);
      // Pure translation by a dyadic vector gives exactly the same B.
      Formation h = f;
      h.target = Transform(d, f.target, MatX::Identity(d, d), t, 1.0);
      RC_ASSERT(BearingLaplacianDense<double>(d, h.target, h.edges) ==
                BearingLaplacianDense<double>(d, f.target, f.edges));
    });
  }
}

TEST_CASE("every eigenpair of ComputeSpectrum passes a recomputed residual check", "[properties][lib][spectrum]") {
  for (int d : {2, 3}) {
    rc::prop("residuals, dense path (d = " + std::to_string(d) + ")", [d] {
      const Formation f = *GenFormation(Shape(d, 10));
      const SpectrumResult s = ComputeSpectrum(f);
      RC_ASSERT(s.path == "dense");
      RC_ASSERT(s.ok);
      const MatX B = BearingLaplacianDense<double>(d, f.target, f.edges);
      const MatX Bw = BearingLaplacianDense<double>(d, f.target, f.edges, Weighting::kInverseLength);
      const double tol = 1e-11;
      auto res = [](const MatX& A, const EigenEstimate& e) {
        RC_ASSERT(e.ok);
        RC_ASSERT(std::abs(e.vector.norm() - 1) <= 1e-12);
        return (A * e.vector - e.value * e.vector).norm();
      };
      RC_ASSERT(res(B, s.lambda_d2) <= tol * B.norm());
      RC_ASSERT(res(B, s.B_norm) <= tol * B.norm());
      RC_ASSERT(res(Bw, s.lambda_w) <= tol * Bw.norm());
      const MatX L = MatX(GraphLaplacian(f.n(), f.edges));
      RC_ASSERT(res(L, s.H_norm2) <= tol * L.norm());
      if (f.leader_follower()) {
        const auto ff = f.follower_coordinates();
        RC_ASSERT(res(PrincipalSubmatrix<double>(B, ff), s.lambda_ff) <= tol * B.norm());
        RC_ASSERT(res(PrincipalSubmatrix<double>(Bw, ff), s.lambda_w_ff) <= tol * Bw.norm());
      }
      // λ_{d+2}'s vector is outside the trivial null space (dense path: it is
      // the (d+2)-th eigenvector, orthogonal to the d+1 trivial ones when rigid).
      if (s.rigid_estimate() && s.lambda_d2.value > 1e-6 * s.B_norm.value)
        RC_ASSERT((TrivialNullSpace(d, f.target).transpose() * s.lambda_d2.vector).norm() <= 1e-8);
      // Values agree with 50 digits.
      const bc_test::HpSpectrum hp = bc_test::ComputeHpSpectrum(f);
      RC_ASSERT(std::abs(s.lambda_d2.value - bc_test::ToDouble(hp.lambda_d2)) <= 1e-12 * B.norm());
      RC_ASSERT(std::abs(s.lambda_w.value - bc_test::ToDouble(hp.lambda_w)) <= 1e-12 * Bw.norm());
      RC_ASSERT(std::abs(s.H_norm2.value - bc_test::ToDouble(hp.H_norm2)) <= 1e-12 * L.norm());
      if (f.leader_follower())
        RC_ASSERT(std::abs(s.lambda_ff.value - bc_test::ToDouble(hp.lambda_ff)) <= 1e-12 * B.norm());
    });
  }
}

TEST_CASE("dense path = sparse path on formations large enough for the sparse one",
          "[properties][lib][spectrum][sparse]") {
  for (int d : {2, 3}) {
    rc::prop("dense vs sparse (d = " + std::to_string(d) + ")", [d] {
      FormationShape sh = Shape(d);
      sh.n_min = 12;
      sh.n_max = 24;
      sh.range = 30;
      sh.dense = *rc::gen::arbitrary<bool>();
      const Formation f = *GenFormation(sh);
      SpectrumOptions od, os;
      od.path = SpectrumOptions::Path::kDense;
      os.path = SpectrumOptions::Path::kSparse;
      const SpectrumResult a = ComputeSpectrum(f, od), b = ComputeSpectrum(f, os);
      RC_ASSERT(a.ok);
      RC_ASSERT(b.path == "sparse");
      const double scale = a.B_norm.value;
      RC_TAG(a.rigid_estimate() ? "rigid" : "not rigid");
      if (!b.ok) {
        // Allowed to fail (it says so), never to be silently wrong.
        RC_ASSERT(!b.message.empty());
        RC_TAG("sparse path reported failure");
        return;
      }
      RC_ASSERT(std::abs(a.lambda_d2.value - b.lambda_d2.value) <= 1e-9 * scale);
      RC_ASSERT(std::abs(a.lambda_w.value - b.lambda_w.value) <= 1e-9 * scale);
      RC_ASSERT(std::abs(a.B_norm.value - b.B_norm.value) <= 1e-9 * scale);
      RC_ASSERT(std::abs(a.H_norm2.value - b.H_norm2.value) <= 1e-9 * a.H_norm2.value);
      if (f.leader_follower()) {
        RC_ASSERT(std::abs(a.lambda_ff.value - b.lambda_ff.value) <= 1e-9 * scale);
        RC_ASSERT(std::abs(a.lambda_w_ff.value - b.lambda_w_ff.value) <= 1e-9 * scale);
      }
    });
  }
}

TEST_CASE("cancellation-free F equals the textbook F where both are accurate", "[properties][lib][control_law]") {
  for (int d : {2, 3}) {
    rc::prop("F vs textbook (d = " + std::to_string(d) + ")", [d] {
      const Formation f = *GenFormation(Shape(d));
      const int n = f.n();
      const double dmin = MinDistance(d, f.target).distance;
      // ‖δ_i‖ ≤ d_min/4: no edge collapses, both forms are accurate.
      VecX delta(d * n);
      for (int i = 0; i < d * n; ++i) delta[i] = dmin / 4 / std::sqrt(d) * *bc_test::Uni(-100, 101) / 100.0;
      const std::vector<bool> leader = f.leader_mask();
      const VecX F = FeedbackKernel(d, f.target, f.edges, leader)(delta);
      const VecX Ft = BearingFeedbackTextbook(d, f.target, VecX(f.target + delta), f.edges, leader);
      RC_ASSERT((F - Ft).norm() <= 1e-13 * std::sqrt(f.m()));
      // Leaders get exactly zero.
      for (int i = 0; i < n; ++i)
        if (!leader.empty() && leader[i]) RC_ASSERT(F.segment(i * d, d).isZero(0));
      // Tiny δ: F = −B_w δ + O(‖δ‖²) keeps its relative precision.
      const double t = *rc::gen::element(1e-9, 1e-13, 1e-20);
      const VecX tiny = t * delta;
      const VecX Fs = FeedbackKernel(d, f.target, f.edges, {})(tiny);
      const MatX Bw = BearingLaplacianDense<double>(d, f.target, f.edges, Weighting::kInverseLength);
      const VecX lin = -Bw * tiny;
      RC_ASSERT((Fs - lin).norm() <= (1e-12 + 100 * t) * (Bw.norm() * tiny.norm()));
    });
  }
}

TEST_CASE("MinDistance is the minimum over all pairs", "[properties][lib][geometry]") {
  rc::prop("MinDistance = brute force", [] {
    const int d = *bc_test::Uni(2, 4);
    FormationShape sh = Shape(d, 30);
    sh.range = 50;
    const Formation f = *GenFormation(sh);
    const int n = f.n();
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        best = std::min(best, (f.target.segment(i * d, d) - f.target.segment(j * d, d)).norm());
    const ClosestPair c = MinDistance(d, f.target);
    RC_ASSERT(c.distance == best);
    RC_ASSERT((f.target.segment(c.i * d, d) - f.target.segment(c.j * d, d)).norm() == best);
    const auto pairs = PairsWithin(d, f.target, best);
    RC_ASSERT(!pairs.empty());
  });
}
