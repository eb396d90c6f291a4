// Checks a CertifyResult against the 50-digit recomputation: every interval
// contains the high-precision value of what it encloses, and every verified or
// refuted verdict agrees with the high-precision comparison. Used by the unit
// and the property tests.
#pragma once

#include <sstream>
#include <string>
#include <vector>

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

/// The 50-digit scalars for the start the certificate is about (p0 or p0').
inline HpConditions HpConditionsFor(const bearing_cert::Formation& f, const bearing_cert::CertifyResult& r,
                                    const HpSpectrum& sp) {
  std::vector<Big> p0 = ToBig(*f.initial);
  if (r.normalized) p0 = HpNormalisedStart(f.d, p0, ToBig(f.target));
  return ComputeHpConditions(f, sp, p0);
}

/// Soundness of every condition and scalar of a certificate against 50 digits.
/// Returns one line per violation (empty: sound), so that unit tests (CHECK)
/// and properties (RC_ASSERT, with shrinking) can share it.
inline std::vector<std::string> CertifyViolations(const bearing_cert::Formation& f,
                                                  const bearing_cert::CertifyResult& r, const HpSpectrum& sp) {
  using bearing_cert::Verdict;
  std::vector<std::string> bad;
  auto show = [](const bearing_cert::Interval& iv) {
    std::ostringstream os;
    os.precision(17);
    os << "[" << iv.lower() << ", " << iv.upper() << "]";
    return os.str();
  };
  auto encl = [&](const char* what, const bearing_cert::Interval& iv, const Big& x) {
    if (!EnclosesHp(iv, x)) bad.push_back(std::string(what) + " = " + show(iv) + " misses 50-digit " + Str(x));
  };
  const HpConditions hp = HpConditionsFor(f, r, sp);
  const bool lf = f.leader_follower();
  if (r.theorem != (lf ? "4" : "2")) bad.push_back("theorem " + r.theorem);
  const auto& sc = r.scalars;
  encl("d*_min", sc.dmin, hp.dmin);
  encl("s*", sc.s_star, hp.s_star);
  encl("||delta0||", sc.delta0, hp.delta0);
  encl("sin^2(theta0)", sc.sin2, hp.sin2);
  encl("gamma_max", sc.gamma_max, hp.gamma_max);
  const bool lambda_pos = hp.lambda > 0;
  const bool sin_pos = lf || hp.sin2 > 0;
  if (lambda_pos && sin_pos) {
    encl("b_min", sc.b_min, lf ? hp.b_min20 : hp.b_min9);
    encl("alpha", sc.alpha, hp.alpha);
    encl("beta", sc.beta, hp.beta);
  }
  if (hp.lambda_w > 0) {
    encl("b_sharp_bounded", sc.b_sharp_bounded, hp.b_sharp_bounded);
    encl("b_sharp_c1", sc.b_sharp_c1, hp.b_sharp_c1);
  }
  if (sc.peak_input_bound && lambda_pos && sin_pos) {
    const Big peak = HpPeakInputBound(hp);
    if (boost::multiprecision::isinf(peak))
      bad.push_back("a finite peak bound where the 50-digit one is infinite");
    else
      encl("peak_input_bound", *sc.peak_input_bound, peak);
  }
  for (const auto& c : r.conditions) {
    const std::string tag = "condition " + c.name + " " + show(c.lhs) + " " + c.relation + " " + show(c.rhs) + " (" +
                            ToString(c.verdict) + ")";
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
      bad.push_back("unexpected " + tag);
      continue;
    }
    if (!EnclosesHp(c.lhs, lhs)) bad.push_back(tag + ": lhs misses 50-digit " + Str(lhs));
    if (!EnclosesHp(c.rhs, rhs)) bad.push_back(tag + ": rhs misses 50-digit " + Str(rhs));
    const Big margin = Big("1e-35") * (abs(lhs) + abs(rhs) + 1);
    if (decidable && abs(lhs - rhs) > margin) {
      bool holds = false;
      if (c.relation == "<")
        holds = lhs < rhs;
      else if (c.relation == ">")
        holds = lhs > rhs;
      else if (c.relation == "!=")
        holds = lhs != rhs;
      else
        bad.push_back("unexpected relation in " + tag);
      if (c.verdict == Verdict::kVerified && !holds) bad.push_back(tag + ": verified but false in 50 digits");
      if (c.verdict == Verdict::kRefuted && holds) bad.push_back(tag + ": refuted but true in 50 digits");
    } else if (decidable) {
      // Equal to 50 digits (for doubles of moderate size: exactly equal):
      // none of "<", ">", "!=" may be verified.
      if (c.verdict == Verdict::kVerified) bad.push_back(tag + ": verified with equal sides");
    }
    if (!decidable && c.verdict == Verdict::kVerified && !r.normalized && abs(lhs - rhs) > margin)
      bad.push_back(tag + ": equality verified but the sides differ in 50 digits");
  }
  if (r.conclusion == Verdict::kVerified) {
    if (r.check.rigidity.verdict != Verdict::kVerified) bad.push_back("conclusion verified without rigidity");
    if (!r.check.selftest.ok) bad.push_back("conclusion verified without the interval self-test");
    for (const auto& c : r.conditions)
      if (c.verdict != Verdict::kVerified) bad.push_back("conclusion verified with " + c.name + " not verified");
  }
  return bad;
}

/// Catch form of CertifyViolations.
inline void CheckCertifyAgainstHp(const bearing_cert::Formation& f, const bearing_cert::CertifyResult& r,
                                  const HpSpectrum& sp) {
  const std::vector<std::string> bad = CertifyViolations(f, r, sp);
  for (const auto& b : bad) FAIL_CHECK(b);
  CHECK(bad.empty());
}

}  // namespace bc_test
