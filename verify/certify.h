// The certificate of Theorem 2 (leaderless) or Theorem 4 (leader-follower).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lib/design.h"
#include "lib/formation.h"
#include "lib/spectrum.h"
#include "lib/verdict.h"
#include "verify/enclosures.h"
#include "verify/exact_rigidity.h"
#include "verify/interval.h"
#include "verify/interval_selftest.h"

namespace bearing_cert {

/// Options of the certification stage.
struct CertifyOptions {
  /// Certify the normalised start p0' = p̄* + (s*/s0)(p0 − p̄0) even when it is
  /// far from p0 (math.md §6.4).
  bool normalize = false;
  /// p0 and p0' count as equal when every coordinate differs by at most this
  /// many ulps of the largest |coordinate| of p0.
  double normalize_ulps = 16;
  RigidityOptions rigidity;
  EnclosureOptions enclosures;
};

/// A condition decided in interval arithmetic: `lhs relation rhs`.
struct CertifiedCondition {
  std::string name, lhs_label, rhs_label, relation;
  Interval lhs{0.0}, rhs{0.0};
  Verdict verdict = Verdict::kInconclusive;
  std::string note;
};

/// Certified scalars; `upper` of b_min is what a user must exceed, `lower` of
/// gamma_max is the largest collision radius certainly allowed.
struct CertifiedScalars {
  Interval dmin{0.0}, s_star{0.0}, delta0{0.0}, sin2{0.0};
  Interval b_min{0.0}, gamma_max{0.0}, alpha{0.0}, beta{0.0};
  Interval b_sharp_bounded{0.0}, b_sharp_c1{0.0};
  /// Upper end is the certified peak of ‖u‖; nullopt when no finite bound is proven.
  std::optional<Interval> peak_input_bound;
};

/// Rigidity and spectral enclosures: what `check` reports.
struct CheckCertificate {
  RigidityCertificate rigidity;
  SpectralEnclosures spectrum;
  Interval dmin{0.0}, s_star{0.0};
  IntervalSelfTestResult selftest;
};

/// The full certificate.
struct CertifyResult {
  CheckCertificate check;
  std::string theorem;     ///< "2" or "4"
  CertifiedScalars scalars;
  std::vector<CertifiedCondition> conditions;  ///< hypotheses of the theorem
  bool normalized = false;        ///< the certificate is for p0', not p0
  double normalization_distance = 0;  ///< upper bound of ‖p0 − p0'‖∞
  std::string normalization_note;
  Verdict conclusion = Verdict::kInconclusive;
  /// Exit status of `certify`: 0 verified, 1 refuted, 3 inconclusive.
  int ExitCode() const;
};

/// Exact rigidity plus enclosures.
CheckCertificate CertifyCheck(const Formation& f, const SpectrumResult& estimate, const CertifyOptions& options = {});

/// Every hypothesis of Theorem 2 or 4 and the conclusion.
/// @throws InputError when gains, gamma or the initial condition are missing.
CertifyResult Certify(const Formation& f, const SpectrumResult& estimate, const CertifyOptions& options = {});

/// Certify given an already computed CheckCertificate.
CertifyResult CertifyWith(const Formation& f, CheckCertificate check, const CertifyOptions& options = {});

}  // namespace bearing_cert
