#include "verify/hardware.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/errors.h"
#include "lib/gain_schedule.h"
#include "lib/hardware.h"
#include "lib/internal/format.h"
#include "verify/exit_status.h"

namespace bearing_cert {
namespace {

using internal::Num;
constexpr double kInf = std::numeric_limits<double>::infinity();

bool IsGainHypothesis(const std::string& name) { return name == "gain_9" || name == "gain_20"; }

Interval Margin(const std::string& relation, const Interval& lhs, const Interval& rhs) {
  if (relation == "<" || relation == "<=") return rhs - lhs;
  if (relation == ">" || relation == ">=") return lhs - rhs;
  return lhs - rhs;
}

// A requirement `lhs relation rhs` with its labels and margin; verdict and note to be set.
HardwareRequirement Requirement(const std::string& name, const std::string& title, const std::string& lhs_label,
                                const Interval& lhs, const std::string& relation, const std::string& rhs_label,
                                const Interval& rhs) {
  HardwareRequirement r;
  r.name = name;
  r.title = title;
  r.lhs_label = lhs_label;
  r.rhs_label = rhs_label;
  r.relation = relation;
  r.lhs = lhs;
  r.rhs = rhs;
  r.margin = Margin(relation, lhs, rhs);
  return r;
}

// ‖e‖ of a d-vector of intervals.
Interval Norm(const Interval* e, int d) {
  Interval s(0.0);
  for (int k = 0; k < d; ++k) s += boost::numeric::square(e[k]);
  return sqrt(s);
}

// Block Gershgorin for the weighted bearing Laplacian B*_w (follower block
// with leaders): every eigenvalue lies within Σ_j ‖A_ij‖ of the spectrum of
// the Hermitian diagonal block A_ii (Feingold–Varga), and ‖w P‖ ≤ w, so
// λ_max ≤ max_i (Σ_{j∈N_i} w_ij + Σ_{j∈N_i, j moves} w_ij), w_ij = 1/‖e*_ij‖.
}  // namespace

Interval LambdaMaxUpperBound(const Formation& f, int* degree_max) {
  const int n = f.n(), d = f.d;
  const std::vector<bool> leader = f.leader_mask();
  std::vector<Interval> all(n, Interval(0.0)), moving(n, Interval(0.0));
  std::vector<int> degree(n, 0);
  std::vector<Interval> e(d, Interval(0.0));
  for (const Edge& ed : f.edges) {
    for (int k = 0; k < d; ++k) e[k] = Interval(f.target[ed.j * d + k]) - Interval(f.target[ed.i * d + k]);
    const Interval w = Interval(1.0) / Norm(e.data(), d);
    all[ed.i] += w;
    all[ed.j] += w;
    ++degree[ed.i];
    ++degree[ed.j];
    if (!leader[ed.j]) moving[ed.i] += w;
    if (!leader[ed.i]) moving[ed.j] += w;
  }
  Interval best(0.0);
  *degree_max = 0;
  for (int i = 0; i < n; ++i) {
    if (leader[i]) continue;
    best = internal::Larger(best, all[i] + moving[i]);
    *degree_max = std::max(*degree_max, degree[i]);
  }
  return best;
}

namespace {

// max_i ‖Σ_j P_{g_ij} g*_ij‖ at p0 with exact bearings, for the agents that move.
Interval FeedbackAtStart(const Formation& f, const VecX& p0) {
  const int n = f.n(), d = f.d;
  const std::vector<bool> leader = f.leader_mask();
  std::vector<Interval> F(static_cast<size_t>(n) * d, Interval(0.0));
  std::vector<Interval> e(d, Interval(0.0)), es(d, Interval(0.0));
  for (const Edge& ed : f.edges) {
    for (int k = 0; k < d; ++k) {
      e[k] = Interval(p0[ed.j * d + k]) - Interval(p0[ed.i * d + k]);
      es[k] = Interval(f.target[ed.j * d + k]) - Interval(f.target[ed.i * d + k]);
    }
    const Interval ne = Norm(e.data(), d), ns = Norm(es.data(), d);
    if (!(ne.lower() > 0) || !(ns.lower() > 0)) return Interval(0.0);  // no lower bound claimed
    Interval dot(0.0);
    for (int k = 0; k < d; ++k) dot += (e[k] / ne) * (es[k] / ns);
    // P_g g* for the edge seen from i (g = e/‖e‖, g* = e*/‖e*‖); from j both flip sign.
    for (int k = 0; k < d; ++k) {
      const Interval t = es[k] / ns - (e[k] / ne) * dot;
      F[static_cast<size_t>(ed.i) * d + k] += t;
      F[static_cast<size_t>(ed.j) * d + k] -= t;
    }
  }
  Interval best(0.0);
  for (int i = 0; i < n; ++i)
    if (!leader[i]) best = internal::Larger(best, Norm(&F[static_cast<size_t>(i) * d], d));
  return best;
}

// Verdict of `lhs <= limit` (or `<`) from an upper enclosure lhs and a value
// the quantity certainly reaches (`reached`, lower end used).
Verdict AtMost(const Interval& lhs, const Interval& limit, const Interval* reached, bool strict) {
  if (strict ? lhs.upper() < limit.lower() : lhs.upper() <= limit.lower()) return Verdict::kVerified;
  if (reached && reached->lower() > limit.upper()) return Verdict::kRefuted;
  return Verdict::kInconclusive;
}

}  // namespace

int HardwareCertificate::ExitCode() const { return ExitStatusOf(verdict); }

const HardwareRequirement* HardwareCertificate::Find(const std::string& name) const {
  for (const HardwareRequirement& r : requirements)
    if (r.name == name) return &r;
  return nullptr;
}

HardwareCertificate CertifyHardware(const Formation& f, const Gains& gains, double gamma, const RobotProfile& profile,
                                    CertifyResult certificate, std::optional<TrajectoryCertificate> tube) {
  if (!gains.T_bar)
    throw InputError("hardware: the gains need T_bar (schedule (23)): give it with --T-bar or let hardware choose it");
  if (gains.T != profile.T)
    throw InputError("hardware: gains.T = " + Num(gains.T) + " differs from the profile's T = " + Num(profile.T));
  if (profile.unicycle() && f.d != 2)
    throw InputError("hardware: model \"unicycle\" needs a planar formation (dimension 2), this one has dimension " +
                     std::to_string(f.d));
  HardwareCertificate hc;
  hc.certificate = std::move(certificate);
  hc.trajectory = std::move(tube);
  const TrajectoryCertificate* tc = hc.trajectory ? &*hc.trajectory : nullptr;
  const CertifyResult& cert = hc.certificate;
  HardwareBounds& B = hc.bounds;
  const Schedule sch(gains);
  const Interval eta(profile.noise_bound);
  const Interval limit(profile.speed_limit());
  const std::string limit_label = profile.unicycle() ? "max_wheel_speed" : "max_speed";
  B.k_max = sch.max_gain<Interval>();
  B.wheel_factor = hardware::WheelFactor<Interval>(profile);
  B.lambda_max = LambdaMaxUpperBound(f, &B.degree_max);
  // Certified for p*' (--retarget): its weights 1/||e*'|| are those of p* divided by s0/s*.
  if (cert.retargeted)
    B.lambda_max = cert.retarget_scale.lower() > 0 ? B.lambda_max / cert.retarget_scale : Interval(0.0, kInf);
  B.delay_samples = profile.delay_samples();
  B.sample_period = Interval(1.0) / Interval(profile.control_rate);
  const Interval deg(static_cast<double>(B.degree_max));
  const VecX& p0 = RequireInitial(f);

  // Rigidity and the theorem's hypotheses, as the certificate decided them.
  Verdict envelope = cert.check.rigidity.verdict;  // what the envelope (11) and (12)–(14) rest on
  std::string envelope_missing;
  {
    HardwareRequirement r;
    r.name = "rigidity";
    r.title = "infinitesimal bearing rigidity of p*";
    r.lhs_label = "rank B*";
    r.rhs_label = "dn - d - 1";
    r.relation = "=";
    r.lhs = Interval(static_cast<double>(cert.check.rigidity.rank_lower >= 0 ? cert.check.rigidity.rank_lower : 0));
    r.rhs = Interval(static_cast<double>(cert.check.rigidity.expected_rank));
    r.margin = r.lhs - r.rhs;
    r.verdict = cert.check.rigidity.verdict;
    r.note = cert.check.rigidity.method + ": " + cert.check.rigidity.reason;
    r.hypothesis = true;
    if (r.verdict != Verdict::kVerified) envelope_missing += " rigidity";
    hc.requirements.push_back(r);
  }
  for (const CertifiedCondition& c : cert.conditions) {
    HardwareRequirement r;
    r.name = c.name;
    for (const HypothesisSpec& s : TheoremHypotheses(f.leader_follower()))
      if (c.name == s.name) r.title = s.title;
    r.lhs_label = c.lhs_label;
    r.rhs_label = c.rhs_label;
    r.relation = c.relation;
    r.lhs = c.lhs;
    r.rhs = c.rhs;
    r.margin = Margin(c.relation, c.lhs, c.rhs);
    r.verdict = c.verdict;
    r.note = c.note.empty() ? "Theorem " + cert.theorem + " hypothesis, decided by the certificate" : c.note;
    r.hypothesis = true;
    if (!IsGainHypothesis(c.name)) {
      envelope = And(envelope, c.verdict);
      if (c.verdict != Verdict::kVerified) envelope_missing += " " + c.name;
    }
    hc.requirements.push_back(r);
  }
  const size_t n_hypotheses = hc.requirements.size();
  const bool envelope_ok = envelope == Verdict::kVerified;
  const std::string envelope_why =
      "the bound rests on the envelope (11), whose hypotheses (rigidity, (7) and the preconditions) are not all "
      "verified (" +
      envelope_missing.substr(envelope_missing.empty() ? 0 : 1) + ")";

  // Collision avoidance: Theorem 1 or 3 (through (7)), or the tube.
  {
    const Interval g(gamma);
    const CertifiedCondition* c7 = nullptr;
    for (const CertifiedCondition& c : cert.conditions)
      if (c.name == "collision_7") c7 = &c;
    HardwareRequirement r =
        Requirement("collision", "every distance between agents above gamma", c7 ? c7->lhs_label : "(7)",
                    c7 ? c7->lhs : Interval(0.0), c7 ? c7->relation : "<", c7 ? c7->rhs_label : "(7)",
                    c7 ? c7->rhs : Interval(0.0));
    const CertifiedClaim* claim = nullptr;
    for (const CertifiedClaim& c : cert.claims)
      if (c.name == "distance_above_gamma") claim = &c;
    r.verdict = claim ? claim->verdict : Verdict::kInconclusive;
    r.note = claim ? "certify's claim distance_above_gamma: " + claim->reason : "no claim";
    if (tc) {
      TubeDecision t;
      t.lhs_label = "certified min distance along the tube";
      t.lhs = tc->min_distance.range;
      t.relation = ">";
      t.rhs_label = "gamma";
      t.rhs = g;
      t.margin = t.lhs - g;
      const TrajectoryClaim* ca = tc->Find("collision_avoided");
      if (tc->min_distance.certified && t.lhs.lower() > g.upper()) {
        t.verdict = Verdict::kVerified;
        t.note = "every distance stays above gamma along the whole tube";
      } else if (ca && ca->verdict != Verdict::kInconclusive) {
        t.verdict = ca->verdict;
        t.note = "claim collision_avoided: " + ca->evidence;
      } else {
        t.note = tc->min_distance.certified ? "the tube's lower bound does not clear gamma"
                                            : "the tube certified no minimum distance (" + tc->stop_reason + ")";
      }
      r.trajectory = t;
    }
    hc.requirements.push_back(r);
  }

  // Peak wheel speed (or speed).
  const Interval u0 = sch.initial_gain<Interval>() * FeedbackAtStart(f, p0);
  B.command_at_t0 = B.wheel_factor * u0;
  B.command_any_state = B.wheel_factor * B.k_max * deg;
  B.noise_command = B.wheel_factor * B.k_max * hardware::NoiseFeedbackBound(B.degree_max, eta);
  if (cert.scalars.peak_input_bound) {
    B.peak_input = *cert.scalars.peak_input_bound;
    B.has_peak_input = true;
    B.command_model = B.wheel_factor * B.peak_input + B.noise_command;
  }
  bool peak_uses_envelope = false;
  {
    const bool model_usable = envelope_ok && B.has_peak_input && B.command_model.upper() < B.command_any_state.upper();
    HardwareRequirement r =
        Requirement(profile.unicycle() ? "peak_wheel_speed" : "peak_speed",
                    profile.unicycle() ? "peak wheel speed within max_wheel_speed" : "peak speed within max_speed",
                    profile.unicycle() ? "certified peak wheel speed" : "certified peak speed",
                    model_usable ? B.command_model : B.command_any_state, "<=", limit_label, limit);
    peak_uses_envelope = model_usable;
    r.verdict = AtMost(r.lhs, limit, &B.command_at_t0, false);
    const std::string factor = profile.unicycle() ? " sqrt(1 + (W/2l)^2)" : "";
    if (model_usable) {
      r.note = "(" + std::string(profile.unicycle() ? "sqrt(1 + (W/2l)^2) " : "") +
               "(peak of (12)-(14) + k_max deg_max noise_bound)): the continuous-time model's peak ||u|| plus what "
               "bearing errors within noise_bound add at the largest gain";
    } else {
      r.note =
          "k_max deg_max" + factor + ": holds at every state and for every bearing error (each term ||P_g g*|| <= 1)";
      if (!envelope_ok) r.note += "; the tighter peak of (12)-(14) is not used: " + envelope_why;
    }
    if (r.verdict == Verdict::kRefuted)
      r.note += "; refuted: already at t0 the input with exact bearings needs " + FormatInterval(B.command_at_t0) +
                " at the worst heading";
    if (tc) {
      TubeDecision t;
      t.lhs_label = std::string(profile.unicycle() ? "sqrt(1 + (W/2l)^2) " : "") +
                    "(tube's peak max_i ||u_i|| + k_max deg_max noise_bound)";
      t.relation = "<=";
      t.rhs_label = limit_label;
      t.rhs = limit;
      if (tc->peak_agent_input.certified) {
        B.command_tube = B.wheel_factor * tc->peak_agent_input.range + B.noise_command;
        B.has_tube_command = true;
        t.lhs = B.command_tube;
        t.margin = limit - t.lhs;
        const Interval reached = B.wheel_factor * tc->peak_agent_input.range;
        t.verdict = AtMost(t.lhs, limit, &reached, false);
        t.note =
            "the trajectory certificate's sup over [t0, t0+T) of max_i ||u_i|| along the exact trajectory, plus what "
            "bearing errors within noise_bound add at the largest gain";
        if (t.verdict == Verdict::kRefuted)
          t.note +=
              "; refuted: with exact bearings the input reaches " + FormatInterval(reached) + " at the worst heading";
      } else {
        t.lhs = Interval(0.0, kInf);
        t.margin = limit - t.lhs;
        t.note = "the tube certified no peak input (" + tc->stop_reason + ")";
      }
      r.trajectory = t;
    }
    hc.requirements.push_back(r);
  }

  // Sampled-data stability of the linearisation (docs/theory.md §7).
  {
    const int D = B.delay_samples;
    HardwareRequirement r = Requirement(
        "sampled_data", "sampled-data stability at the control rate with the latency",
        "dt k_max lambda_max(B*_w" + std::string(f.leader_follower() ? "_ff)" : ")"),
        B.sample_period * B.k_max * B.lambda_max, "<",
        D == 0 ? "2 (no delay)" : "1/D, D = " + std::to_string(D) + (D == 1 ? " sample" : " samples") + " of delay",
        hardware::SampledGainLimit<Interval>(D));
    r.verdict = r.lhs.upper() < r.rhs.lower() ? Verdict::kVerified : Verdict::kInconclusive;
    r.note =
        "zero-order hold, delay of D = ceil(latency rate) samples: every mode of the linearisation obeys "
        "x_{k+1} = x_k - q_k x_{k-D}, 0 < q_k <= dt k_max lambda_max, which contracts for any time-varying q_k "
        "below the limit (sufficient; for a constant gain the exact limit is 2 cos(D pi/(2D+1)) = " +
        Num(hardware::LevinMayLimit(D)) +
        "); a local condition on the linearisation at p*, lambda_max by block Gershgorin";
    if (r.verdict != Verdict::kVerified)
      r.note += "; not met, which proves no instability (the condition is sufficient)";
    hc.requirements.push_back(r);
  }

  // Final error at t0+T under (23).
  {
    B.final_error_default = !profile.final_error;
    // s* of the target certified for (s(p*') = s0 when retargeted).
    B.final_error_tolerance =
        profile.final_error ? *profile.final_error : (Interval(1.0) / Interval(100.0) * cert.scalars.s_star).lower();
    B.final_error = hardware::FinalErrorBound(cert.scalars.delta0, cert.scalars.alpha, cert.scalars.beta,
                                              Interval(gains.h), Interval(gains.T), Interval(*gains.T_bar));
    const std::string target = cert.target();
    HardwareRequirement r =
        Requirement("final_error", "final error ||p(t0+T) - " + target + "|| within the tolerance",
                    "envelope (11) at t0+T: e^{-beta s_T - alpha T} ||delta(t0)||", B.final_error, "<=",
                    !B.final_error_default ? "final_error"
                    : cert.retargeted      ? "final_error (default: 1 % of s(p*') = s(p0))"
                                           : "final_error (default: 1 % of s*)",
                    Interval(B.final_error_tolerance));
    if (!envelope_ok) {
      r.verdict = Verdict::kInconclusive;
      r.note = envelope_why;
    } else {
      r.verdict = r.lhs.upper() <= r.rhs.lower() ? Verdict::kVerified : Verdict::kInconclusive;
      r.note = "continuous-time model with exact bearings; s_T = h ln(T_bar/(T_bar - T))";
      if (r.verdict != Verdict::kVerified)
        r.note += "; the bound exceeds the tolerance, which proves nothing against it (the bound is not tight)";
    }
    if (tc) {
      TubeDecision t;
      t.lhs_label = "tube's certified ||delta(t0+T)||";
      t.relation = r.relation;
      t.rhs_label = r.rhs_label;
      t.rhs = r.rhs;
      if (tc->delta_at_T.certified) {
        t.lhs = tc->delta_at_T.range;
        t.margin = r.rhs - t.lhs;
        t.verdict = t.lhs.upper() <= r.rhs.lower()  ? Verdict::kVerified
                    : t.lhs.lower() > r.rhs.upper() ? Verdict::kRefuted
                                                    : Verdict::kInconclusive;
        t.note = "the exact trajectory's ||delta(t0+T)|| (continuous-time model, exact bearings)" +
                 std::string(t.verdict == Verdict::kRefuted ? "; refuted: it certainly exceeds the tolerance" : "");
      } else {
        t.lhs = Interval(0.0, kInf);
        t.margin = r.rhs - t.lhs;
        t.note = "the tube certified no ||delta(t0+T)|| (" + tc->stop_reason + ")";
      }
      r.trajectory = t;
    }
    hc.requirements.push_back(r);
  }

  // Noise at the target.
  {
    HardwareRequirement r =
        Requirement("noise_at_target", "input driven by bearing noise at the largest gain within the limit",
                    std::string("k_max deg_max noise_bound") + (profile.unicycle() ? " sqrt(1 + (W/2l)^2)" : ""),
                    B.noise_command, "<=", limit_label, limit);
    const Interval reached = B.wheel_factor * B.k_max * hardware::NoiseFeedbackWorstLower(eta);
    r.verdict = AtMost(r.lhs, limit, &reached, false);
    r.note = "at p*, for every heading and every bearing error within noise_bound = " + Num(profile.noise_bound) +
             " rad (" + (profile.noise_bound_given ? "given" : "default 4 sigma") + ")";
    if (r.verdict == Verdict::kRefuted)
      r.note += "; refuted: one bearing off by noise_bound drives " + FormatInterval(reached) + " at the worst heading";
    hc.requirements.push_back(r);
  }

  // Either route proves a requirement; a refutation by either stands (both are sound).
  for (HardwareRequirement& r : hc.requirements) {
    r.condition_verdict = r.verdict;
    const Verdict tube_verdict = r.trajectory ? r.trajectory->verdict : Verdict::kInconclusive;
    if (r.verdict == Verdict::kRefuted || tube_verdict == Verdict::kRefuted)
      r.verdict = Verdict::kRefuted;
    else if (r.verdict == Verdict::kVerified || tube_verdict == Verdict::kVerified)
      r.verdict = Verdict::kVerified;
    if (r.verdict == Verdict::kVerified)
      r.route = r.condition_verdict == Verdict::kVerified ? kRouteCondition : kRouteTrajectory;
  }
  // The hypotheses are premises of the condition route only: collision (Theorem
  // 1/3), the envelope (11) for the final error and the peak (12)-(14). When the
  // tube proved collision and the final error, and the peak is proved by the
  // tube or by the bound that holds at every state, no requirement rests on them.
  auto by_tube = [&](const char* name) {
    const HardwareRequirement* q = hc.Find(name);
    return q && q->trajectory && q->trajectory->verdict == Verdict::kVerified;
  };
  const HardwareRequirement* peak = hc.Find(profile.unicycle() ? "peak_wheel_speed" : "peak_speed");
  const bool peak_free = by_tube(profile.unicycle() ? "peak_wheel_speed" : "peak_speed") ||
                         (peak && peak->condition_verdict == Verdict::kVerified && !peak_uses_envelope);
  const bool free_of_hypotheses = by_tube("collision") && by_tube("final_error") && peak_free;
  for (size_t k = 0; k < n_hypotheses; ++k) {
    hc.requirements[k].needed = !free_of_hypotheses;
    if (free_of_hypotheses)
      hc.requirements[k].note +=
          (hc.requirements[k].note.empty() ? "" : "; ") +
          std::string("not needed: the trajectory certificate proves collision, peak and final error directly");
  }
  hc.verdict = Verdict::kVerified;
  for (const HardwareRequirement& r : hc.requirements)
    if (r.needed) hc.verdict = And(hc.verdict, r.verdict);
  return hc;
}

}  // namespace bearing_cert
