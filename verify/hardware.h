// The hardware certificate (docs/theory.md §7): the theorem's certificate for
// the chosen gains, reused as it is, plus the deployment's requirements —
// peak wheel speed, sampled-data stability, final error at t0+T and the
// noise-driven input — each decided in interval arithmetic, tri-state, with
// the two sides compared and the margin.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lib/formation.h"
#include "lib/robot_profile.h"
#include "lib/verdict.h"
#include "verify/certify.h"
#include "verify/interval.h"
#include "verify/trajectory.h"

namespace bearing_cert {

/// The routes that can prove a requirement (docs/theory.md §7.1).
inline constexpr const char* kRouteCondition = "condition bound";
inline constexpr const char* kRouteTrajectory = "trajectory certificate";

/// The trajectory certificate's side of a requirement: `lhs relation rhs`
/// with the tube's certified numbers (verify/trajectory.h).
struct TubeDecision {
  std::string lhs_label, relation, rhs_label;
  Interval lhs{0.0}, rhs{0.0};
  Interval margin{0.0};
  Verdict verdict = Verdict::kInconclusive;
  std::string note;
};

/// One requirement: `lhs relation rhs`, decided for the whole enclosure.
/// lhs, margin and note are the condition route's (the paper's bounds);
/// `trajectory` the tube's when it decides this requirement; `verdict` is
/// verified when either route proves it.
struct HardwareRequirement {
  std::string name;   ///< JSON name: rigidity, collision_7, gain_20, ..., peak_wheel_speed, sampled_data, final_error,
                      ///< noise_at_target
  std::string title;  ///< in words
  std::string lhs_label, rhs_label, relation;
  Interval lhs{0.0}, rhs{0.0};
  /// Positive when met: rhs − lhs for "<" and "<=", lhs − rhs for ">"; the
  /// signed difference lhs − rhs for "=" and "!=".
  Interval margin{0.0};
  Verdict verdict = Verdict::kInconclusive;
  std::string note;         ///< why this verdict, and for which model the bound holds
  bool hypothesis = false;  ///< one of the theorem's hypotheses (or rigidity), not a physical requirement
  Verdict condition_verdict = Verdict::kInconclusive;  ///< the condition route's own verdict
  std::optional<TubeDecision> trajectory;              ///< the tube's decision (collision, peak, final error)
  /// Which route proved it (kRouteCondition or kRouteTrajectory), "" when none did.
  std::string route;
  /// False for a hypothesis the verdict does not rest on: the trajectory
  /// certificate proved every physical requirement that would have needed it.
  bool needed = true;
};

/// Certified quantities of the deployment (enclosures).
struct HardwareBounds {
  Interval k_max{0.0};          ///< a + bh/(T̄ − T), the largest gain of (23)
  Interval lambda_max{0.0};     ///< upper bound of λ_max(B*_w) (leaderless) or λ_max((B*_w)_ff)
  Interval wheel_factor{1.0};   ///< sqrt(1 + (W/2ℓ)²), 1 for a single integrator
  int degree_max = 0;           ///< largest number of neighbours of an agent that moves
  int delay_samples = 0;        ///< ⌈latency · rate⌉
  Interval sample_period{0.0};  ///< Δt
  /// Certified peak of ‖u‖ from (12)–(14) for the continuous-time model with
  /// exact bearings; `has_peak_input` false when none is proven.
  Interval peak_input{0.0};
  bool has_peak_input = false;
  /// c · (peak_input + k_max · deg_max · η): the model's peak plus what bearing errors within η add.
  Interval command_model{0.0};
  /// c · k_max · deg_max: holds at every state, for every bearing error (‖P_ĝ g*‖ ≤ 1).
  Interval command_any_state{0.0};
  /// c · max_i ‖u_i(t0)‖ with exact bearings: a value the input takes (lower bound of the peak).
  Interval command_at_t0{0.0};
  Interval final_error{0.0};  ///< envelope (11) at t0+T under (23)
  double final_error_tolerance = 0;
  bool final_error_default = false;  ///< tolerance = 1 % of s* (rounded down)
  Interval noise_command{0.0};  ///< c · k_max · deg_max · η: the wheel speed bearing errors can drive at the target
  /// The trajectory route's peak: c · (peak_agent_input + k_max · deg_max · η),
  /// the tube's certified sup of max_i ‖u_i‖ plus what bearing errors add
  /// (`has_tube_command` false when the tube certified no peak).
  Interval command_tube{0.0};
  bool has_tube_command = false;
};

/// The hardware certificate.
struct HardwareCertificate {
  CertifyResult certificate;  ///< Theorem 2 or 4 for the gains, exactly as `certify` computes it
  HardwareBounds bounds;
  std::vector<HardwareRequirement> requirements;  ///< rigidity and the hypotheses first, then the physical ones
  Verdict verdict = Verdict::kInconclusive;       ///< And over every needed requirement
  /// The trajectory certificate used for the second route (none: not run).
  std::optional<TrajectoryCertificate> trajectory;
  /// Exit status as `certify`: 0 verified, 1 refuted, 3 inconclusive.
  int ExitCode() const;
  /// The requirement named `name`, or nullptr.
  const HardwareRequirement* Find(const std::string& name) const;
};

/// Block-Gershgorin upper bound of λ_max(B*_w) (leaderless) or
/// λ_max((B*_w)_ff) (leaders), and the largest degree of an agent that moves.
Interval LambdaMaxUpperBound(const Formation& f, int* degree_max);

/// Decides every requirement for f's gains (schedule (23): T_bar given,
/// gains.T == profile.T) from `certificate`, computed for the same formation,
/// and, when `tube` is given (ProveTrajectory for the same gains, γ and
/// start), by the trajectory certificate too: collision from its certified
/// minimum distance, the peak from its certified peak of max_i ‖u_i‖, the
/// final error from its certified ‖δ(t0+T)‖.
/// @throws InputError when the gains have no T_bar, T differs from the
///   profile's, or a unicycle profile meets a formation with d != 2.
HardwareCertificate CertifyHardware(const Formation& f, const Gains& gains, double gamma, const RobotProfile& profile,
                                    CertifyResult certificate,
                                    std::optional<TrajectoryCertificate> tube = std::nullopt);

}  // namespace bearing_cert
