// `bearing-cert hardware`: gains for a robot profile, chosen by NLopt on the
// floating-point model of every requirement, then re-certified in interval
// arithmetic (verify/hardware.h), then validated on simulated robots
// (analysis/hardware_validation.h). docs/theory.md §7 has the mathematics.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/hardware_validation.h"
#include "lib/problem.h"
#include "lib/robot_profile.h"
#include "lib/spectrum.h"
#include "verify/hardware.h"

namespace bearing_cert::analysis {

struct HardwareOptions {
  SpectrumOptions spectrum;
  /// Gains given on the command line (all of a, b, h, T_bar): certified as
  /// given, no search.
  std::optional<Gains> fixed;
  bool validate = true;
  ValidationOptions validation;
  /// The second route (docs/theory.md §7.1): the trajectory certificate
  /// (verify/trajectory.h) decides collision, peak and final error too, the
  /// search looks for gains it proves, and every emitted gain set is
  /// re-verified by it. Off: the condition bounds alone (faster).
  bool trajectory = true;
  /// Trajectory route: candidates of the simulation-based search certified
  /// by the tube (and validated, to prefer the highest success) at most.
  int trajectory_candidates = 3;
  std::function<void(const std::string&)> progress;
  /// @throws InputError for bad options.
  void Validate() const;
};

/// What would make an infeasible requirement set certified, one parameter at
/// a time: a value is offered only after a fresh search and certificate with
/// it (the profile or formation changed as `text` says, everything else as
/// given) certified every requirement; then `gains` are that search's.
struct FeasibilityFix {
  std::string parameter;  ///< "T", "max_wheel_speed" / "max_speed", "control_rate", "leaders", "formation_scale"
  std::string route;      ///< the route that certified the fix (kRouteCondition / kRouteTrajectory), "" when none
  double current = 0;
  /// The certified value (found); +inf/0 when none. Tried from the
  /// floating-point estimate outward (larger T, limit, rate, leaders; smaller scale).
  double needed = 0;
  bool found = false;  ///< a certified fix
  Gains gains;         ///< the gains the fresh search chose and the certificate verified (found)
  int attempts = 0;    ///< fresh searches run
  /// The trajectory route's floating-point estimate (0: none or not tried).
  double tube_estimate = 0;
  /// The fix's gains are re-verified by the trajectory certificate (found, trajectory route on).
  bool reverified = false;
  std::string text;
};

/// A requirement the search could not meet, with how far it stays.
struct SearchShortfall {
  std::string requirement;
  double ratio = 0;  ///< lhs/limit (or limit/lhs for a ">" condition) at the best point: > 1 means failed
};

/// One candidate of the trajectory route: gains the simulation-based search
/// found, the tube's certificate of them and their validated success.
struct TubeCandidate {
  Gains gains;
  double worst_ratio = 0;                    ///< max ln(lhs/limit) of the simulation model (estimate; <= 0 feasible)
  Verdict verdict = Verdict::kInconclusive;  ///< the hardware certificate with both routes
  std::optional<double> success_rate;        ///< validation of these gains (certified candidates only)
  double tube_seconds = 0;                   ///< wall time of ProveTrajectory
};

/// What the trajectory route did (docs/theory.md §7.1).
struct TrajectoryRoute {
  bool ran = false;                       ///< the route was used (not --no-trajectory)
  bool searched = false;                  ///< its simulation-based search ran
  bool feasible = false;                  ///< some simulated candidate met every requirement (estimate)
  int simulations = 0;                    ///< floating-point simulations of the search
  std::vector<TubeCandidate> candidates;  ///< certified by the tube, best estimate first
  bool chosen = false;                    ///< the emitted gains are one of these candidates
  /// Every requirement the tube decides (collision, peak, final error) is
  /// verified by it for the emitted gains.
  bool reverified = false;
  double search_seconds = 0, tube_seconds = 0, validation_seconds = 0;  ///< wall times (timing only)
  double fixes_seconds = 0;  ///< wall time of the certified fixes (both routes)
};

struct HardwareResult {
  Gains gains;
  bool searched = false;  ///< chosen by the search (false: given on the command line)
  std::string algorithm;  ///< e.g. "NLopt LN_COBYLA ..."
  int evaluations = 0;
  /// The search met every requirement in floating point (before re-certification).
  bool feasible = false;
  /// Requirements dropped to find the offered gains (infeasible set): the
  /// gains are then labelled not certified.
  std::vector<std::string> relaxed;
  std::vector<SearchShortfall> shortfalls;  ///< at the best point of the full set
  std::vector<FeasibilityFix> fixes;        ///< computed when the search finds the set infeasible
  /// Leaderless: the certificate is for p*' = centroid(p0) + (s0/s*)(p* −
  /// centroid(p*)), the target moved to the start's centroid and scale.
  bool retargeted = false;
  double b_sharp_bounded = 0, b_sharp_c1 = 0;  ///< docs/theory.md §4 (estimates, for h of the gains)
  HardwareCertificate certificate;
  std::optional<ValidationResult> validation;
  /// Some run exceeded the certified peak the requirement used.
  bool falsified = false;
  double gamma = 0;
  TrajectoryRoute trajectory;
  /// What bounded bearing errors could add to the final error, an estimate
  /// (linearisation at the target, a worst-case constant feedback error of at
  /// most ‖w‖ = sqrt(m) deg_max η, m the agents that move, against the rate
  /// k λ_w): ‖w‖/λ_w · (1 − exp(−λ_w ∫k)), ∫k over [t0, t0+T].
  double final_error_noise_estimate = 0;
  /// 0 verified, 1 refuted or falsified by validation, 3 inconclusive.
  int ExitCode() const;
};

/// Chooses (or takes) the gains, certifies every requirement and validates.
/// @throws InputError for bad input (missing initial or gamma, a unicycle in 3D, bad options).
HardwareResult RunHardware(const Problem& problem, const RobotProfile& profile, const HardwareOptions& options);

}  // namespace bearing_cert::analysis
