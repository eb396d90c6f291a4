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
#include "verify/equilibrium.h"
#include "verify/exact_rigidity.h"
#include "verify/interval.h"
#include "verify/interval_selftest.h"

namespace bearing_cert {

/// Options of the certification stage.
struct CertifyOptions {
  /// Certify the normalised start p0' = p̄* + (s*/s0)(p0 − p̄0) instead of the
  /// file's p0 (docs/theory.md §6.4). Off by default: a certificate is about the
  /// input as written, so a p0 whose centroid or scale differs from the
  /// target's (however slightly) gets those preconditions refuted.
  bool normalize = false;
  /// Certify against the retargeted target p*′ = p̄0 + (s0/s*)(p* − p̄*) (the
  /// target moved to the start's centroid and scale, same bearings) instead
  /// of the file's p*, for the file's p0 (docs/theory.md §6.4). Leaderless
  /// only (ignored with leaders); excludes `normalize`.
  bool retarget = false;
  RigidityOptions rigidity;
  EnclosureOptions enclosures;
  /// Above this dn a certified λ_{d+2}(B*) > 0 decides rigidity (verified)
  /// before the exact modular rank is tried; at or below it the modular rank
  /// (milliseconds there) decides first.
  int spectral_rigidity_min_dim = 600;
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

/// One claim of the theorem with its own verdict from its own evidence:
/// verified when a theorem whose hypotheses are all verified gives it, refuted
/// only by a proof against it, inconclusive otherwise (a failed sufficient
/// condition refutes nothing).
struct CertifiedClaim {
  std::string name;   ///< convergence_at_t0_plus_T, distance_above_gamma, input_bounded_and_C1
  std::string claim;  ///< the statement, in words
  Verdict verdict = Verdict::kInconclusive;
  std::string reason;  ///< the theorem that gives it, the proof against it, or the missing hypotheses
};

/// The full certificate.
struct CertifyResult {
  CheckCertificate check;
  std::string theorem;  ///< "2" or "4"
  CertifiedScalars scalars;
  std::vector<CertifiedCondition> conditions;  ///< hypotheses of the theorem
  std::vector<CertifiedClaim> claims;          ///< each claim, decided on its own
  bool normalized = false;                     ///< the certificate is for p0', not p0 (--normalize)
  /// Enclosure of max_i ‖p0_i − p0'_i‖ (only when normalized).
  Interval normalization_distance{0.0};
  /// Leaderless, not normalised: enclosures of ‖p̄(t0) − p̄*‖ and s(t0) − s*.
  Interval centroid_offset{0.0}, scale_offset{0.0};
  std::string normalization_note;
  /// Whether the start (p0, or p0', which has p0's bearings) is an equilibrium,
  /// F(δ(t0)) = 0, decided exactly: the premise of every uniqueness argument.
  StartEquilibrium start_equilibrium;
  /// The certificate is for the retargeted target p*′, not the file's p*
  /// (--retarget): every target quantity below is p*′'s.
  bool retargeted = false;
  /// Enclosure of s0/s*, the scale factor from p* to p*′ (only when retargeted).
  Interval retarget_scale{1.0};
  std::string retarget_note;
  /// All hypotheses of the theorem (and rigidity) verified / one refuted / else.
  Verdict conclusion = Verdict::kInconclusive;
  /// "p0" or "p0'": the start every line of this certificate is about.
  const char* start() const { return normalized ? "p0'" : "p0"; }
  /// "p*" or "p*'": the target every line of this certificate is about.
  const char* target() const { return retargeted ? "p*'" : "p*"; }
  /// Exit status of `certify`: 0 verified, 1 refuted, 3 inconclusive.
  int ExitCode() const;
};

/// Exact rigidity plus enclosures.
CheckCertificate CertifyCheck(const Formation& f, const SpectrumResult& estimate, const CertifyOptions& options = {});

/// The input checks of Certify, cheap, so that a caller can fail fast before
/// computing the spectrum.
/// @throws InputError when gains, gamma or the initial condition are missing,
///   when `normalize` or `retarget` is asked for a start with every agent at
///   one point, or when both are asked for.
void ValidateCertifyInput(const Formation& f, const CertifyOptions& options = {});

/// Every hypothesis of Theorem 2 or 4, each claim and the conclusion.
/// @throws InputError as ValidateCertifyInput.
CertifyResult Certify(const Formation& f, const SpectrumResult& estimate, const CertifyOptions& options = {});

/// Certify given an already computed CheckCertificate.
CertifyResult CertifyWith(const Formation& f, CheckCertificate check, const CertifyOptions& options = {});

}  // namespace bearing_cert
