// Soundness of the certificates (issue 3, item 5) over random formations:
// every enclosure contains a 50-digit recomputation, every exact rigidity
// verdict agrees with exact rational elimination, every interval condition
// contains the 50-digit values of its sides and its verdict agrees with them,
// and the design scalars agree with the recomputation to 1e-9.
#include <cmath>

#include <rapidcheck/catch.h>

#include "lib/design.h"
#include "tests/support/certify_check.h"
#include "tests/support/exact.h"
#include "tests/support/generators.h"
#include "tests/support/high_precision.h"
#include "verify/certify.h"
#include "verify/enclosures.h"
#include "verify/exact_rigidity.h"
#include "verify/verified_cholesky.h"

using namespace bearing_cert;
using bc_test::Big;
using bc_test::FormationShape;
using bc_test::GenFormation;

namespace {

FormationShape Shape(int d, bool leaders) {
  FormationShape s;
  s.d = d;
  s.n_min = 3;
  s.n_max = d == 2 ? 8 : 6;
  s.allow_leaders = leaders;
  return s;
}

bool EnclosesHp(const Enclosure& e, const Big& x, const Big& norm) {
  const Big slack = Big("1e-40") * (norm + 1);
  return Big(e.lower()) - slack <= x && x <= Big(e.upper()) + slack;
}

void AssertEnclosures(const Formation& f, const SpectralEnclosures& e, const bc_test::HpSpectrum& hp) {
  RC_ASSERT(EnclosesHp(e.lambda_d2, hp.lambda_d2, hp.B_norm));
  RC_ASSERT(EnclosesHp(e.lambda_w, hp.lambda_w, hp.Bw_norm));
  RC_ASSERT(EnclosesHp(e.B_norm, hp.B_norm, hp.B_norm));
  RC_ASSERT(EnclosesHp(e.H_norm2, hp.H_norm2, hp.H_norm2));
  if (f.leader_follower()) {
    RC_ASSERT(EnclosesHp(e.lambda_ff, hp.lambda_ff, hp.B_norm));
    RC_ASSERT(EnclosesHp(e.lambda_w_ff, hp.lambda_w_ff, hp.Bw_norm));
  }
}

}  // namespace

TEST_CASE("every enclosure contains the 50-digit eigenvalue", "[properties][verify][enclosures]") {
  for (int d : {2, 3}) {
    rc::prop("EncloseSpectrum ∋ high-precision value (d = " + std::to_string(d) + ")", [d] {
      FormationShape sh = Shape(d, true);
      sh.tree_only = *rc::gen::weightedElement<bool>({{1, true}, {4, false}});
      Formation f = *GenFormation(sh);
      // Huge and tiny scales (not powers of two) as well as the raw grid.
      const double s = *rc::gen::element(1.0, 1.0, 1e6, 1e-6, 0.1);
      f.target *= s;
      const SpectrumResult est = ComputeSpectrum(f);
      const SpectralEnclosures e = EncloseSpectrum(f, est);
      const bc_test::HpSpectrum hp = bc_test::ComputeHpSpectrumExact(f);
      RC_TAG(e.lambda_d2.tight ? "lambda_d2 tight" : "lambda_d2 trivial lower");
      AssertEnclosures(f, e, hp);
      // Where it is tight and well conditioned, it is narrow (issue 3: ≤ 1e-8).
      if (e.lambda_d2.tight && hp.lambda_d2 > Big("1e-3") * hp.B_norm)
        RC_ASSERT(RelativeWidth(e.lambda_d2.range) <= 1e-8);
      // A positive lower bound is a proof of rigidity: it must agree with the exact rank.
      if (e.lambda_d2.lower() > 0) RC_ASSERT(bc_test::ExactBearingRank(f) == f.d * f.n() - f.d - 1);
      if (f.leader_follower() && e.lambda_ff.lower() > 0) RC_ASSERT(hp.lambda_ff > 0);
    });
  }
  rc::prop("a perturbed estimate still gives sound enclosures", [] {
    Formation f = *GenFormation(Shape(*bc_test::Uni(2, 4), true));
    SpectrumResult est = ComputeSpectrum(f);
    const double factor = *rc::gen::element(0.0, 0.5, 0.999, 1.001, 2.0, -1.0);
    for (EigenEstimate* x :
         {&est.lambda_d2, &est.lambda_w, &est.lambda_ff, &est.lambda_w_ff, &est.B_norm, &est.H_norm2}) {
      x->value *= factor;
      for (Eigen::Index i = 0; i < x->vector.size(); ++i) x->vector[i] += *bc_test::Uni(-10, 11) / 100.0;
    }
    AssertEnclosures(f, EncloseSpectrum(f, est), bc_test::ComputeHpSpectrumExact(f));
  });
}

TEST_CASE("exact rigidity verdicts agree with exact rational elimination", "[properties][verify][exact_rigidity]") {
  for (int d : {2, 3}) {
    rc::prop("CertifyRigidity vs GMP rank (d = " + std::to_string(d) + ")", [d] {
      FormationShape sh = Shape(d, false);
      const int kind = *bc_test::Uni(0, 4);
      sh.tree_only = kind == 0;
      sh.dense = kind == 1;
      sh.max_shift = 3;
      Formation f = *GenFormation(sh);
      const double s = *rc::gen::element(1.0, 1e6, 1e-6, 0.1, 3.0);
      f.target *= s;  // exactness is for the scaled doubles, whatever they are
      const int dn = f.d * f.n(), expected = dn - f.d - 1;
      const int exact = bc_test::ExactBearingRank(f);
      const RigidityCertificate c = CertifyRigidity(f);
      RC_TAG(exact == expected ? "rigid" : "not rigid");
      RC_ASSERT(c.expected_rank == expected);
      // No inconclusive verdicts at this size: no limit is hit.
      RC_ASSERT(c.verdict == (exact == expected ? Verdict::kVerified : Verdict::kRefuted));
      if (c.rank_lower >= 0) RC_ASSERT(c.rank_lower <= exact);
      if (c.rank_upper >= 0) RC_ASSERT(c.rank_upper >= exact);
      if (c.verdict == Verdict::kRefuted) {
        RC_ASSERT(bc_test::ExactlyInKernel(f, c.flex));
        RC_ASSERT(bc_test::OutsideTrivialSpan(f, c.flex));
      }
      const std::uint32_t p = *rc::gen::element(1048573u, 65521u, 257u, 7u);
      RC_ASSERT(RankModPrime(f, p) <= exact);
    });
  }
  rc::prop("collinear formations are refuted, never verified", [] {
    const Formation f = *bc_test::GenCollinearFormation(*bc_test::Uni(2, 4));
    const RigidityCertificate c = CertifyRigidity(f);
    RC_ASSERT(c.verdict == Verdict::kRefuted);
    RC_ASSERT(bc_test::ExactlyInKernel(f, c.flex));
    RC_ASSERT(bc_test::OutsideTrivialSpan(f, c.flex));
  });
}

TEST_CASE("verified Cholesky never proves a false bound", "[properties][verify][cholesky]") {
  rc::prop("ProveMinEigenvalueAbove(A, σ) ⇒ λ_min(X) > σ for the extreme X", [] {
    const int N = *bc_test::Uni(1, 9);
    MatX A(N, N);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j <= i; ++j) A(i, j) = A(j, i) = *bc_test::Uni(-100, 101) / 16.0;
    A += *bc_test::Uni(0, 40) / 4.0 * MatX::Identity(N, N);
    const double rad = *rc::gen::element(0.0, 0.0, 1e-10, 1e-3);
    IMat IA(N, N);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) IA(i, j) = Interval(A(i, j) - rad, A(i, j) + rad);
    bc_test::BigMatrix M(N), Mlo(N);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) {
        M(i, j) = Big(A(i, j));
        Mlo(i, j) = Big(A(i, j)) - (i == j ? Big(rad) : Big(0));  // diagonal lowered: a member of the enclosure
      }
    const Big lam = bc_test::HpSymmetricEigen(M).Eigenvalue(0);
    const Big lam_lo = bc_test::HpSymmetricEigen(Mlo).Eigenvalue(0);
    const double sigma = bc_test::ToDouble(lam) + *rc::gen::element(-1.0, -1e-6, -1e-12, 0.0, 1e-12, 1e-6);
    const bool proven = ProveMinEigenvalueAbove(IA, sigma).proven;
    RC_TAG(proven ? "proven" : "not proven");
    if (proven) {
      RC_ASSERT(lam > Big(sigma));
      RC_ASSERT(lam_lo > Big(sigma));
    }
  });
}

TEST_CASE("certificates of Theorems 2 and 4 agree with 50 digits", "[properties][verify][certify]") {
  for (int d : {2, 3}) {
    for (bool leaders : {false, true}) {
      rc::prop(std::string("Certify sound (d = ") + std::to_string(d) + (leaders ? ", leaders)" : ", leaderless)"),
               [d, leaders] {
                 FormationShape sh = Shape(d, false);
                 sh.dense = *rc::gen::arbitrary<bool>();
                 Formation f = *GenFormation(sh);
                 if (leaders) {
                   const int nl = *bc_test::Uni(2, f.n());
                   for (int l = 0; l < nl; ++l) f.leaders.push_back(l);
                 }
                 bc_test::AddProblem(&f);
                 const SpectrumResult s = ComputeSpectrum(f);
                 // Put b and γ near the floating-point thresholds half of the
                 // time: verdicts next to the boundary are where unsound
                 // rounding would show.
                 if (*rc::gen::arbitrary<bool>()) {
                   const DesignResult est = ComputeDesign(f, s);
                   const double fb = *rc::gen::element(0.5, 1 - 1e-6, 1 + 1e-6, 2.0, 10.0);
                   const double fg = *rc::gen::element(0.5, 1 - 1e-6, 1 + 1e-6, 0.1);
                   if (std::isfinite(est.b_min) && est.b_min > 0) f.gains.b = est.b_min * fb;
                   if (std::isfinite(est.gamma_max) && est.gamma_max > 0) f.gamma = est.gamma_max * fg;
                 }
                 CertifyOptions o;
                 o.normalize = *rc::gen::weightedElement<bool>({{3, true}, {1, false}});
                 const CertifyResult r = Certify(f, s, o);
                 RC_TAG(ToString(r.conclusion));
                 const bc_test::HpSpectrum hp = bc_test::ComputeHpSpectrumExact(f);
                 const std::vector<std::string> bad = bc_test::CertifyViolations(f, r, hp);
                 for (const auto& b : bad) RC_LOG() << b << "\n";
                 RC_ASSERT(bad.empty());
                 // The rigidity verdict agrees with the exact rank.
                 const bool rigid = bc_test::ExactBearingRank(f) == f.d * f.n() - f.d - 1;
                 RC_ASSERT(r.check.rigidity.verdict == (rigid ? Verdict::kVerified : Verdict::kRefuted));
                 if (r.conclusion == Verdict::kVerified) RC_ASSERT(rigid);
                 RC_ASSERT(r.ExitCode() == (r.conclusion == Verdict::kVerified  ? 0
                                            : r.conclusion == Verdict::kRefuted ? 1
                                                                                : 3));
               });
    }
  }
}

TEST_CASE("design scalars agree with a 50-digit recomputation to 1e-9", "[properties][lib][design][crosscheck]") {
  for (int d : {2, 3}) {
    for (bool leaders : {false, true}) {
      rc::prop(std::string("ComputeDesign vs 50 digits (d = ") + std::to_string(d) +
                   (leaders ? ", leaders)" : ", leaderless)"),
               [d, leaders] {
                 FormationShape sh = Shape(d, false);
                 sh.dense = true;
                 Formation f = *GenFormation(sh);
                 if (leaders) {
                   const int nl = *bc_test::Uni(2, f.n());
                   for (int l = 0; l < nl; ++l) f.leaders.push_back(l);
                 }
                 bc_test::AddProblem(&f);
                 const SpectrumResult s = ComputeSpectrum(f);
                 const bc_test::HpSpectrum hps = bc_test::ComputeHpSpectrum(f);
                 const Big lam = leaders ? hps.lambda_ff : hps.lambda_d2;
                 const Big lamw = leaders ? hps.lambda_w_ff : hps.lambda_w;
                 // Well conditioned only: λ at least 1e-4 of ‖B‖ (a double λ
                 // is accurate to ~1e-16·‖B‖, so 1e-9 relative needs a margin).
                 RC_PRE(lam > Big("1e-4") * hps.B_norm && lamw > Big("1e-4") * hps.Bw_norm);
                 const DesignResult r = ComputeDesign(f, s);
                 const bc_test::HpConditions hp = bc_test::ComputeHpConditions(f, hps, bc_test::ToBig(*f.initial));
                 RC_PRE(hp.sin2 > Big("1e-3"));  // sin²θ0 near 0 is ill conditioned
                 const double tol = 1e-9;
                 RC_ASSERT(bc_test::RelClose(r.b_min, leaders ? hp.b_min20 : hp.b_min9, tol));
                 RC_ASSERT(bc_test::RelClose(r.gamma_max, hp.gamma_max, tol) ||
                           abs(Big(r.gamma_max) - hp.gamma_max) <= Big(tol) * hp.dmin);
                 RC_ASSERT(bc_test::RelClose(r.alpha, hp.alpha, tol));
                 RC_ASSERT(bc_test::RelClose(r.beta, hp.beta, tol));
                 RC_ASSERT(bc_test::RelClose(r.b_sharp_bounded, hp.b_sharp_bounded, tol));
                 RC_ASSERT(bc_test::RelClose(r.b_sharp_c1, hp.b_sharp_c1, tol));
                 const Big peak = bc_test::HpPeakInputBound(hp);
                 RC_ASSERT(boost::multiprecision::isinf(peak) == !r.peak_input_bound.has_value());
                 if (r.peak_input_bound) RC_ASSERT(bc_test::RelClose(*r.peak_input_bound, peak, tol));
               });
    }
  }
}
