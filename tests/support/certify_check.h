// Checks a CertifyResult against the 50-digit recomputation: every interval
// contains the high-precision value of what it encloses, and every verified or
// refuted verdict agrees with the high-precision comparison. Used by the unit
// and the property tests.
#pragma once

#include <string>

#include <catch2/catch.hpp>

#include "tests/support/high_precision.h"
#include "verify/certify.h"

namespace bc_test {

/// x ∈ iv, allowing 1e-40 relative for the recomputation's own error.
inline bool EnclosesHp(const bearing_cert::Interval& iv, const Big& x) {
  const Big slack = Big("1e-40") * std::max(Big(1), abs(x));
  if (boost::multiprecision::isinf(x)) return boost::multiprecision::isinf(Big(iv.upper()));
  return Big(iv.lower()) - slack <= x && x <= Big(iv.upper()) + slack;
}

#define BC_CHECK_ENCLOSES(iv, x)                                                                          \
  do {                                                                                                    \
    INFO(#iv " = [" << (iv).lower() << ", " << (iv).upper() << "], 50-digit " #x " = " << bc_test::Str(x)); \
    CHECK(bc_test::EnclosesHp((iv), (x)));                                                                \
  } while (0)

/// The 50-digit scalars for the start the certificate is about (p0 or p0').
inline HpConditions HpConditionsFor(const bearing_cert::Formation& f, const bearing_cert::CertifyResult& r,
                                    const HpSpectrum& sp) {
  std::vector<Big> p0 = ToBig(*f.initial);
  if (r.normalized) p0 = HpNormalisedStart(f.d, p0, ToBig(f.target));
  return ComputeHpConditions(f, sp, p0);
}

/// Soundness of every condition and scalar of a certificate.
inline void CheckCertifyAgainstHp(const bearing_cert::Formation& f, const bearing_cert::CertifyResult& r,
                                  const HpSpectrum& sp) {
  using bearing_cert::Verdict;
  const HpConditions hp = HpConditionsFor(f, r, sp);
  const bool lf = f.leader_follower();
  CHECK(r.theorem == (lf ? "4" : "2"));
  const auto& sc = r.scalars;
  BC_CHECK_ENCLOSES(sc.dmin, hp.dmin);
  BC_CHECK_ENCLOSES(sc.s_star, hp.s_star);
  BC_CHECK_ENCLOSES(sc.delta0, hp.delta0);
  BC_CHECK_ENCLOSES(sc.sin2, hp.sin2);
  BC_CHECK_ENCLOSES(sc.gamma_max, hp.gamma_max);
  const bool lambda_pos = hp.lambda > 0;
  const bool sin_pos = lf || hp.sin2 > 0;
  if (lambda_pos && sin_pos) {
    BC_CHECK_ENCLOSES(sc.b_min, lf ? hp.b_min20 : hp.b_min9);
    BC_CHECK_ENCLOSES(sc.alpha, hp.alpha);
    BC_CHECK_ENCLOSES(sc.beta, hp.beta);
  }
  if (hp.lambda_w > 0) {
    BC_CHECK_ENCLOSES(sc.b_sharp_bounded, hp.b_sharp_bounded);
    BC_CHECK_ENCLOSES(sc.b_sharp_c1, hp.b_sharp_c1);
  }
  if (sc.peak_input_bound && lambda_pos && sin_pos) {
    const Big peak = HpPeakInputBound(hp);
    INFO("certified peak bound [" << sc.peak_input_bound->lower() << ", " << sc.peak_input_bound->upper()
                                  << "], 50-digit " << Str(peak));
    REQUIRE_FALSE(boost::multiprecision::isinf(peak));
    CHECK(EnclosesHp(*sc.peak_input_bound, peak));
  }
  for (const auto& c : r.conditions) {
    INFO("condition " << c.name << " [" << c.lhs.lower() << ", " << c.lhs.upper() << "] " << c.relation << " ["
                      << c.rhs.lower() << ", " << c.rhs.upper() << "]: " << ToString(c.verdict) << " " << c.note);
    Big lhs, rhs;
    bool decidable = true;  // can 50 digits decide the relation?
    if (c.name == "collision_7") {
      lhs = hp.delta0;
      rhs = hp.bound7;
    } else if (c.name == "gain_9") {
      lhs = hp.lhs9;
      rhs = hp.rhs9;
    } else if (c.name == "gain_20") {
      lhs = hp.lhs20;
      rhs = hp.rhs20;
    } else if (c.name == "centroid") {
      lhs = hp.centroid_error;
      rhs = 0;
      decidable = false;  // equality: decided exactly by the certificate
    } else if (c.name == "scale") {
      lhs = hp.scale0;
      rhs = hp.s_star;
      decidable = false;
    } else if (c.name == "not_reflected") {
      lhs = hp.reflect_norm;
      rhs = 0;
    } else {
      FAIL("unexpected condition " << c.name);
    }
    CHECK(EnclosesHp(c.lhs, lhs));
    CHECK(EnclosesHp(c.rhs, rhs));
    const Big margin = Big("1e-35") * (abs(lhs) + abs(rhs) + 1);
    if (decidable && abs(lhs - rhs) > margin) {
      bool holds = false;
      if (c.relation == "<") holds = lhs < rhs;
      else if (c.relation == ">") holds = lhs > rhs;
      else if (c.relation == "!=") holds = lhs != rhs;
      else FAIL("unexpected relation " << c.relation);
      if (c.verdict == Verdict::kVerified) CHECK(holds);
      if (c.verdict == Verdict::kRefuted) CHECK_FALSE(holds);
    } else if (decidable) {
      // Equal to 50 digits (for doubles of moderate size: exactly equal):
      // none of "<", ">", "!=" may be verified.
      CHECK(c.verdict != Verdict::kVerified);
    }
    if (!decidable && c.verdict == Verdict::kVerified && !r.normalized) {
      CHECK(abs(lhs - rhs) <= margin);
    }
  }
  if (r.conclusion == Verdict::kVerified) {
    CHECK(r.check.rigidity.verdict == Verdict::kVerified);
    CHECK(r.check.selftest.ok);
    for (const auto& c : r.conditions) CHECK(c.verdict == Verdict::kVerified);
  }
}

}  // namespace bc_test
