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
  std::function<void(const std::string&)> progress;
  /// @throws InputError for bad options.
  void Validate() const;
};

/// What would make an infeasible requirement set feasible, one parameter at a
/// time (floating-point search: an estimate, not a certificate).
struct FeasibilityFix {
  std::string parameter;  ///< "T", "max_wheel_speed" / "max_speed", "formation_scale"
  double current = 0;
  double needed =
      0;  ///< the smallest (T, limit) or largest (scale factor) value found feasible; +inf/0 when none in range
  bool found = false;
  std::string text;
};

/// A requirement the search could not meet, with how far it stays.
struct SearchShortfall {
  std::string requirement;
  double ratio = 0;  ///< lhs/limit (or limit/lhs for a ">" condition) at the best point: > 1 means failed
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
  std::vector<FeasibilityFix> fixes;
  double b_sharp_bounded = 0, b_sharp_c1 = 0;  ///< docs/theory.md §4 (estimates, for h of the gains)
  HardwareCertificate certificate;
  std::optional<ValidationResult> validation;
  /// Some run exceeded the certified peak the requirement used.
  bool falsified = false;
  double gamma = 0;
  /// 0 verified, 1 refuted or falsified by validation, 3 inconclusive.
  int ExitCode() const;
};

/// Chooses (or takes) the gains, certifies every requirement and validates.
/// @throws InputError for bad input (missing initial or gamma, a unicycle in 3D, bad options).
HardwareResult RunHardware(const Problem& problem, const RobotProfile& profile, const HardwareOptions& options);

}  // namespace bearing_cert::analysis
