// Validation Monte Carlo of a robot profile (docs/theory.md §7): simulated
// robots, sampled, delayed, with noisy bearings and saturating wheels, run the
// law (18) with schedule (23) and check the gains a certificate claims for them.
//
// The model of one run (t0 = 0, horizon T = gains.T = profile.T):
//  - Samples k = 0..N−1 at t_k = k·Δt, Δt = 1/control_rate, N = ⌈T·rate − 1e−9⌉;
//    step k lasts Δt_k = Δt except the last, Δt_{N−1} = T − (N−1)Δt, so a run
//    ends exactly at T. The input is held over each step (zero-order hold).
//  - p_i, the controlled point, is the hand point of a unicycle or the position of
//    a single integrator; p_i(0) is the file's `initial`. Unicycle headings φ_i
//    are uniform in [0, 2π) per run, the axle centre c_i = p_i − ℓ(cos φ_i, sin φ_i).
//  - Delay D = profile.delay_samples(): at sample k the controller uses the
//    positions of sample max(0, k − D). The heading that turns u into (v, ω) is
//    the current one (odometry); only the bearings are delayed.
//  - Every follower i measures every neighbour j (both ends of each edge measure,
//    independently; leaders measure nothing): ĝ_ij is the true bearing of the
//    delayed positions turned by θ ~ N(0, σ) truncated to |θ| ≤ noise_bound
//    (DrawTruncatedNormal), in the plane for d = 2, about a uniform random axis
//    ⊥ g for d ≥ 3 (PerturbBearing). A neighbour at distance 0 has no bearing
//    and contributes nothing.
//  - u_i = −k(t_k) Σ_j P_{ĝ_ij} g*_ij, P_x = I − xxᵀ, k = Schedule(gains).gain;
//    leaders u = 0 and never move.
//  - Single integrator: commanded speed ‖u_i‖, scaled to max_speed when above it;
//    p_i += Δt_k u_i (exact under the hold).
//  - Unicycle: (v, ω) = hardware::HandPointToUnicycle, wheels = hardware::WheelSpeeds;
//    commanded wheel speed max(|left|, |right|); above max_wheel_speed both
//    wheels are scaled by the same factor (the curvature is kept); the pose is
//    integrated exactly with the applied constant (v, ω) (StepUnicycle).
//  - A saturated sample is one (robot, sample) pair whose command was scaled.
//  - min_distance: over all pairs of controlled points at every t_k and at T.
//    final_error = ‖p(T) − p*‖ over the stacked controlled points.
//
// Randomness: run r uses std::mt19937_64(ValidationRunSeed(seed, r)) and the
// draws of this file only (no std:: distribution, whose algorithms differ
// between standard libraries), in a fixed order: the headings, then per sample
// per edge the two directed measurements. Runs are independent and reduced in
// run order, so a result does not depend on the thread count.
#pragma once

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "lib/formation.h"
#include "lib/robot_profile.h"

namespace bearing_cert::analysis {

/// Options of a validation.
struct ValidationOptions {
  int runs = 64;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0 = all cores
  /// @throws InputError for runs < 1 or > 100000, threads < 0 or > 1024.
  void Validate() const;
};

/// Bounds the runs are compared with.
struct ValidationBounds {
  double final_error_tolerance = 0;  ///< success needs ‖p(t0+T) − p*‖ <= this
  double gamma = 0;                  ///< success needs every hand-point distance > gamma at every sample
  /// Certified for every state and every bearing error within noise_bound: the commanded
  /// wheel speed (unicycle) or speed (single integrator) never exceeds it. Exceeding it in any run =
  /// falsified certificate.
  double command_bound_any_state = std::numeric_limits<double>::infinity();
  /// Certified for the continuous-time model with exact bearings plus the noise term; the sampled,
  /// delayed, noisy robots may leave this model, so exceeding it is reported (count) but is not by
  /// itself a falsification.
  double command_bound_model = std::numeric_limits<double>::infinity();
};

/// One run's outcome.
struct ValidationRun {
  std::uint64_t seed = 0;  ///< ValidationRunSeed(options.seed, run)
  double final_error = 0, min_distance = 0, peak_command = 0;
  long saturated_samples = 0;  ///< (robot, sample) pairs whose command was scaled
  bool success = false;
};

struct ValidationResult {
  int runs = 0;
  int threads = 0;  ///< worker threads used: the requested number (or all cores), at most runs
  std::uint64_t seed = 0;
  double success_rate = 0, max_final_error = 0, min_distance = 0;
  /// Largest commanded wheel speed (unicycle) or ‖u_i‖ (single integrator), before
  /// saturation, over all runs.
  double peak_command = 0;
  int runs_hitting_limit = 0;           ///< runs with a saturated sample
  long saturated_samples = 0;           ///< summed over runs
  int exceed_any_state_bound = 0;       ///< runs whose peak_command exceeds command_bound_any_state (falsified)
  int exceed_model_bound = 0;           ///< runs whose peak_command exceeds command_bound_model
  std::vector<ValidationRun> outcomes;  ///< in run order
  /// The run with the largest peak_command (the first such), sampled for a figure:
  /// time t_k, largest commanded and applied wheel speed (or speed) over robots at t_k.
  std::vector<double> worst_t, worst_command, worst_applied;
  std::uint64_t worst_seed = 0;
  int worst_run = 0;
  // The model's discretisation, for reports.
  int samples = 0;        ///< N
  int delay_samples = 0;  ///< D
  double sample_period = 0;
  double elapsed_s = 0;  ///< wall time (the only field that varies between identical calls)
};

/// f must have `initial`; gains must have T_bar (schedule (23)) and gains.T == profile.T.
/// @throws InputError for a unicycle profile with f.d != 2, a missing initial, bad options,
/// gains without T_bar or with T != profile.T, a profile or bounds outside their rules.
ValidationResult ValidateHardware(const Formation& f, const Gains& gains, const RobotProfile& profile,
                                  const ValidationBounds& bounds, const ValidationOptions& options);

/// The seed of run `run` of a validation with `seed` (SplitMix64 mix).
std::uint64_t ValidationRunSeed(std::uint64_t seed, int run);

/// θ ~ N(0, σ) conditioned on |θ| <= bound, by exact rejection (from the normal
/// when bound >= σ, from the uniform on [−bound, bound] otherwise, so at least
/// 60 % of proposals are accepted). 0 when σ = 0 or bound = 0.
/// @throws InputError for σ or bound negative or NaN.
double DrawTruncatedNormal(std::mt19937_64& rng, double sigma, double bound);

/// A measured bearing: the unit vector g (length d) turned by θ = DrawTruncatedNormal(σ, bound)
/// into out: cos θ g + sin θ w with w = (−g_y, g_x) for d = 2 and w uniform on the unit vectors ⊥ g
/// for d >= 3 (a rotation about the uniform random axis g × w ⊥ g); out = g for d = 1 or θ = 0.
/// @throws InputError for d outside [1, 64].
void PerturbBearing(std::mt19937_64& rng, int d, const double* g, double sigma, double bound, double* out);

/// Pose of a differential-drive robot: axle centre and heading.
struct UnicyclePose {
  double x = 0, y = 0, phi = 0;
  /// The hand point (x, y) + ℓ(cos φ, sin φ).
  void HandPoint(double look_ahead, double* px, double* py) const;
};

/// What StepUnicycle commanded and applied.
struct UnicycleCommand {
  double commanded = 0;  ///< max(|left|, |right|) before saturation
  double applied = 0;    ///< after it (<= max_wheel_speed)
  bool saturated = false;
};

/// One held sample of a unicycle: (v, ω) of the hand-point velocity (ux, uy),
/// wheel saturation at profile.max_wheel_speed, then the exact arc over dt with
/// the applied v = (l + r)/2, ω = (r − l)/W (a straight line when |ω dt| < 1e−12).
/// The hand point moves by dt·u + O(dt²) when nothing saturates.
UnicycleCommand StepUnicycle(const RobotProfile& profile, double ux, double uy, double dt, UnicyclePose* pose);

}  // namespace bearing_cert::analysis
