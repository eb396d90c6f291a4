// The design stage: the paper's conditions and gain thresholds in floating point.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lib/conditions.h"
#include "lib/formation.h"
#include "lib/gain_schedule.h"
#include "lib/spectrum.h"

namespace bearing_cert {

/// One condition compared in floating point: `lhs relation rhs`.
struct ConditionEstimate {
  std::string name;       ///< collision_7, gain_9, gain_20, centroid, scale, not_reflected
  std::string lhs_label;  ///< what lhs is, e.g. "||delta(t0)||"
  std::string rhs_label;
  std::string relation;  ///< "<", ">", "=", "!="
  double lhs = 0, rhs = 0;
  bool holds = false;  ///< the floating-point comparison (an estimate)
};

/// Everything `design` reports. All values are floating-point estimates.
struct DesignResult {
  bool leader_follower = false;
  Gains gains;
  double gamma = 0;
  ConditionScalars<double> scalars{};
  double scale0 = 0;          ///< s(t0)
  double centroid_error = 0;  ///< ‖p̄(t0) − p̄*‖
  double b_min = 0;           ///< (9) or (20)
  double b_sharp_bounded = 0, b_sharp_c1 = 0;
  double gamma_max = 0;
  double K = 0, alpha = 0, beta = 0;
  /// Peak of the bound (12)–(14) over the whole horizon; nullopt when that
  /// bound is infinite (hβ̄ < 1 with schedule (3)).
  std::optional<double> peak_input_bound;
  std::vector<ConditionEstimate> conditions;

  /// Every condition holds in floating point except the exact equalities
  /// centroid and scale, which a floating-point start meets only to rounding
  /// (simulation and campaigns judge those by their own tolerance).
  bool HoldsUpToNormalization() const;
};

/// The scalars of the conditions from the formation, its initial condition and
/// its spectrum.
ConditionScalars<double> ConditionScalarsOf(const Formation& f, const SpectrumResult& s);

/// Options of the design stage.
struct DesignOptions {
  /// Evaluate at the normalised start p0' = p̄* + (s*/s0)(p0 − p̄0) (leaderless,
  /// s0 > 0), as `certify --normalize` does, so estimates and enclosures are
  /// about the same start.
  bool normalize = false;
};

/// Evaluates every condition and threshold.
/// @throws InputError when gains, gamma or the initial condition are missing.
DesignResult ComputeDesign(const Formation& f, const SpectrumResult& s, const DesignOptions& options = {});

}  // namespace bearing_cert
