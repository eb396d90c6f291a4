// A robot profile: what the deployment's robots can do (speed limits, control
// rate, latency, bearing noise) and what the deployment needs (settling time T,
// final error). Read from JSON with the same strictness and one-line errors as
// a formation file. The formulas that use it are in lib/hardware.h.
#pragma once

#include <optional>
#include <string>

namespace bearing_cert {

/// The robot's motion model.
enum class RobotModel {
  kUnicycle,         ///< differential drive, controlled through a hand point ℓ ahead of the axle
  kSingleIntegrator  ///< ṗ = u with ‖u‖ ≤ max_speed (e.g. a velocity-controlled multirotor)
};

/// Optional search bounds [lo, hi] on one gain.
struct GainRange {
  double lo = 0, hi = 0;
};

/// A parsed, validated profile. Every number is finite; positivity rules are
/// stated per field.
struct RobotProfile {
  std::string name;  ///< optional "name", for reports
  RobotModel model = RobotModel::kSingleIntegrator;
  // unicycle
  double look_ahead = 0;       ///< ℓ > 0 (m)
  double wheel_track = 0;      ///< W > 0 (m)
  double max_wheel_speed = 0;  ///< > 0 (m/s)
  // single integrator
  double max_speed = 0;  ///< > 0 (m/s)

  double control_rate = 0;   ///< > 0 (Hz)
  double bearing_noise = 0;  ///< σ >= 0 (rad)
  /// Hard bound on each bearing's angular error (rad), in [0, π/2); given or 4σ.
  double noise_bound = 0;
  bool noise_bound_given = false;
  double latency = 0;  ///< >= 0 (s)
  double T = 0;        ///< required settling time > 0 (s)
  /// Tolerance on ‖p(t0+T) − p*‖ (m); nullopt: 1 % of the target's scale s*.
  std::optional<double> final_error;
  std::optional<GainRange> a_bounds, b_bounds, h_bounds, T_bar_bounds;

  bool unicycle() const { return model == RobotModel::kUnicycle; }
  /// The limit the speed requirements compare with: max_wheel_speed or max_speed.
  double speed_limit() const { return unicycle() ? max_wheel_speed : max_speed; }
  /// Δt = 1/control_rate.
  double sample_period() const { return 1.0 / control_rate; }
  /// DelaySamples(latency, control_rate).
  int delay_samples() const;
};

/// The tolerance of the whole-period rule, exactly the double nearest 1e-9
/// (1e-9 as a C++ literal), taken as the rational it is.
inline constexpr double kWholePeriodTolerance = 1e-9;

/// Samples of delay D for a latency (s) at a control rate (Hz), decided on
/// the exact rationals of the two doubles: with x = latency · rate (the
/// latency in periods of exactly 1/rate), D = N when |x − N| ≤
/// kWholePeriodTolerance for the integer N nearest x, else D = ⌈x⌉ — an
/// absolute rule, no rounding anywhere. Precondition: both finite, ≥ 0, x ≤ 2^31 − 2.
int DelaySamples(double latency, double rate);

/// A profile with its identity, as LoadSource gives a formation.
struct ProfileSource {
  std::string path;
  std::string sha256;
  RobotProfile profile;
};

/// Parses a profile from JSON text; `source` names the input in messages.
/// @throws InputError "SOURCE: KEY: VALUE: RULE" for every violation.
RobotProfile ParseRobotProfile(const std::string& text, const std::string& source);

/// Reads, hashes and parses a profile file.
/// @throws InputError when it cannot be read or is invalid.
ProfileSource LoadRobotProfile(const std::string& path);

/// "unicycle" or "single-integrator".
const char* ToString(RobotModel m);

}  // namespace bearing_cert
