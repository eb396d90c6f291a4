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
  return HardwareRequirement{
      name, title, lhs_label, rhs_label, relation, lhs, rhs, Margin(relation, lhs, rhs), Verdict::kInconclusive,
      "",   false};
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
                                    CertifyResult certificate) {
  if (!gains.T_bar)
    throw InputError("hardware: the gains need T_bar (schedule (23)): give it with --T-bar or let hardware choose it");
  if (gains.T != profile.T)
    throw InputError("hardware: gains.T = " + Num(gains.T) + " differs from the profile's T = " + Num(profile.T));
  if (profile.unicycle() && f.d != 2)
    throw InputError("hardware: model \"unicycle\" needs a planar formation (dimension 2), this one has dimension " +
                     std::to_string(f.d));
  (void)gamma;
  HardwareCertificate hc;
  hc.certificate = std::move(certificate);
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
  const bool envelope_ok = envelope == Verdict::kVerified;
  const std::string envelope_why =
      "the bound rests on the envelope (11), whose hypotheses (rigidity, (7) and the preconditions) are not all "
      "verified (" +
      envelope_missing.substr(envelope_missing.empty() ? 0 : 1) + ")";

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
  {
    const bool model_usable = envelope_ok && B.has_peak_input && B.command_model.upper() < B.command_any_state.upper();
    HardwareRequirement r =
        Requirement(profile.unicycle() ? "peak_wheel_speed" : "peak_speed",
                    profile.unicycle() ? "peak wheel speed within max_wheel_speed" : "peak speed within max_speed",
                    profile.unicycle() ? "certified peak wheel speed" : "certified peak speed",
                    model_usable ? B.command_model : B.command_any_state, "<=", limit_label, limit);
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

  hc.verdict = Verdict::kVerified;
  for (const HardwareRequirement& r : hc.requirements) hc.verdict = And(hc.verdict, r.verdict);
  return hc;
}

}  // namespace bearing_cert
