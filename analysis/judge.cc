#include "analysis/judge.h"

#include <cmath>
#include <string>

#include "analysis/internal/numeric.h"

namespace bearing_cert::analysis::internal {

namespace {

class Judging {
 public:
  Judging(const JudgeInput& in, SimulationResult* r) : in_(in), o_(in.options), r_(*r) {}

  void All() {
    const bool zero = r_.stop == StopReason::kZeroStart;
    // u = 0 at every accepted step of a start off the target: the state never
    // moved (an equilibrium start, F(delta(t0)) = 0), so delta(t) = delta(t0).
    rest_ = !zero && r_.log_peak_input == kNegInf;
    ConvergedAtT(zero);
    Add(Claim::kCollisionAvoided, "||p_i(t) - p_j(t)|| > gamma for all pairs and t ((7), Theorems 1/3)",
        r_.min_distance > r_.gamma, r_.min_distance,
        "minimum over all pairs at every accepted step = " + Fmt(r_.min_distance, 6) +
            " (at t - t0 = " + Fmt(r_.min_distance_t, 6) + ") vs gamma = " + Fmt(r_.gamma, 6));
    EnvelopeHolds(zero);
    InvariantsOrLeaders();
    Add(Claim::kVNonincreasing, "V = ||delta||^2/2 is non-increasing", r_.v_max_log_increase <= 1e-9,
        r_.v_max_log_increase,
        "largest increase of ln||delta|| between accepted steps = " + Fmt(r_.v_max_log_increase) +
            "; rule: <= 1e-9 (integration error)");
    Tail(zero);
    PeakWithinBound();
  }

 private:
  void Add(Claim c, std::string claim, std::optional<bool> holds, std::optional<double> figure, std::string evidence) {
    r_.judgements.push_back({ToString(c), std::move(claim), holds, figure, std::move(evidence)});
  }

  void ConvergedAtT(bool zero) {
    const bool ok = r_.delta_final <= 1e-12 * r_.delta0;
    std::string ev = "||delta|| = " + Fmt(r_.delta_final) +
                     " at the end of the s-phase (s = ln mu = " + Fmt(r_.s_end, 6) + ", stop: " + ToString(r_.stop) +
                     "), ||delta(t0)|| = " + Fmt(r_.delta0) + "; rule: ||delta(t0+T)|| <= 1e-12 ||delta(t0)||";
    if (rest_)
      ev += "; " + kAtRest + ", so delta(t0+T) = delta(t0)";
    else if (r_.schedule23 && !zero)
      ev +=
          "; schedule (23) keeps the gain finite, so delta(t0+T) is not 0 by design (||delta(t0+T)|| / "
          "||delta(t0)|| = " +
          Fmt(r_.delta_final / r_.delta0, 4) + ")";
    if (!r_.schedule23 && (r_.stop == StopReason::kUnderflow || r_.stop == StopReason::kStatedEnd))
      ev += "; V is non-increasing, so this bounds ||delta(t0+T)||";
    Add(Claim::kConvergedAtT, "delta(t0+T) = 0 (Theorems 2/4)", zero ? true : ok, r_.delta_final, ev);
  }

  void EnvelopeHolds(bool zero) {
    const double slack = std::log1p(o_.envelope_slack);
    std::string ev = "max over [t0, t0+T) of ||delta|| / (mu^-beta e^-alpha(t-t0) ||delta(t0)||) = " +
                     FmtLog(r_.envelope_max_log_ratio, 8) + " with alpha = " + Fmt(in_.alpha) +
                     ", beta = " + Fmt(in_.beta) + " from design; rule: <= 1 + " + Fmt(o_.envelope_slack);
    if (!r_.hypotheses_hold) ev += "; the theorem's hypotheses do not all hold for this start, so (11) is not claimed";
    Add(Claim::kEnvelopeHolds, "envelope (11) on [t0, t0+T)", zero || r_.envelope_max_log_ratio <= slack,
        std::exp(r_.envelope_max_log_ratio), ev);
  }

  void InvariantsOrLeaders() {
    if (!r_.leader_follower) {
      const double lim = 1e-6 * in_.s_star;
      Add(Claim::kInvariantsConserved, "the leaderless law keeps centroid and scale (paper §III)",
          in_.projected ? std::optional<bool>(r_.centroid_drift <= lim && r_.scale_drift <= lim) : std::nullopt,
          std::max(r_.centroid_drift, r_.scale_drift),
          "integrator defect removed by " + std::to_string(r_.projections) + " projections, summed: centroid " +
              Fmt(r_.centroid_drift) + ", scale " + Fmt(r_.scale_drift) +
              " (the law itself has sum_i u_i = 0 and r^T u = 0); rule: both <= 1e-6 s*; invariants: " + r_.invariants);
    } else {
      Add(Claim::kLeadersStill, "leaders never move (F_i = 0 for leaders, (18))", r_.leader_max_motion == 0.0,
          r_.leader_max_motion, "max |p_leader(t) - p_leader(t0)| over every step = " + Fmt(r_.leader_max_motion));
    }
  }

  std::optional<bool> SlopeJudgement(const std::optional<double>& slope) const {
    const double tol = o_.slope_tolerance;
    if (!slope) return std::nullopt;
    if (*slope > tol) return false;
    if (*slope < -tol) return true;
    return std::nullopt;  // marginal
  }

  void Tail(bool zero) {
    const bool tail_ok = r_.tail_exponent.has_value();
    const std::string tail_where =
        tail_ok ? " on the tail s in [" + Fmt(r_.tail_s_begin, 5) + ", " + Fmt(r_.tail_s_end, 5) + "] (" +
                      std::to_string(r_.tail_points) +
                      " steps: the second half of the tail ||delta|| <= " + Fmt(o_.tail_start) + " ||delta(t0)||)"
                : "";
    const std::string no_tail =
        "the integration did not reach the tail ||delta|| <= " + Fmt(o_.tail_start) + " ||delta(t0)|| of the s-phase";
    const char* kappa_claim = "kappa = -d ln||delta||/ds equals b lambda_w (docs/theory.md §4)";
    if (tail_ok) {
      const double rel = std::abs(*r_.tail_exponent - r_.predicted_tail_exponent) / r_.predicted_tail_exponent;
      Add(Claim::kTailExponentMatches, kappa_claim, rel <= 0.05, *r_.tail_exponent,
          "fitted kappa = " + Fmt(*r_.tail_exponent, 6) + tail_where + " vs b lambda_w = " +
              Fmt(r_.predicted_tail_exponent, 6) + " (relative difference " + Fmt(rel, 3) + "); rule: within 5%");
    } else {
      Add(Claim::kTailExponentMatches, kappa_claim, zero ? std::optional<bool>(true) : std::nullopt, std::nullopt,
          zero    ? "delta(t0) = 0"
          : rest_ ? kAtRest + ": delta is constant, it neither decays nor grows, and there is no tail to fit"
                  : no_tail);
    }
    if (r_.schedule23) {
      Add(Claim::kInputBounded, "u is bounded on [t0, inf)", true, PeakOrNull(),
          "schedule (23): the gain is at most a + b h/(T_bar - T) = " + Fmt(in_.schedule.max_gain<double>()) +
              " and ||F|| is bounded, so u is bounded; measured peak ||u|| = " + FmtLog(r_.log_peak_input));
      const double jump = r_.input_jump_at_T.value_or(0.0);
      const double peak = std::exp(r_.log_peak_input);
      Add(Claim::kInputC1, "u is C^1", zero || rest_ ? true : jump <= 1e-9 * peak, jump,
          "schedule (23): mu-dot drops to 0 at t0+T, so u jumps there by b h/(T_bar - T) ||F(delta(t0+T))|| = " +
              Fmt(jump) + "; rule: C^1 iff the jump <= 1e-9 peak ||u||" +
              (rest_ ? "; " + kAtRest + " (u = 0, no jump)" : std::string()));
      return;
    }
    const double tol = o_.slope_tolerance;
    const std::string rule_u =
        "; rule: ||u|| ~ mu^(1/h - b lambda) in the tail, bounded iff the fitted slope "
        "d ln||u||/ds < -" +
        Fmt(tol) + ", unbounded iff > " + Fmt(tol) + ", undecided between";
    const std::string rule_du =
        "; rule: ||du/dt|| ~ mu^(2/h - b lambda), C^1 iff the fitted slope "
        "d ln||du/dt||/ds < -" +
        Fmt(tol) +
        " (du/dt -> 0 = its value after t0+T), "
        "not C^1 iff > " +
        Fmt(tol) +
        ", undecided between; du/dt = k'F + k J_F(kF) by "
        "forward-mode (dual-number) differentiation";
    const char* bounded_claim = "u is bounded up to and past t0+T (Theorems 2/4, Remark 7)";
    const char* c1_claim = "u is C^1 (Theorems 2/4, Remark 7)";
    if (tail_ok) {
      Add(Claim::kInputBounded, bounded_claim, SlopeJudgement(r_.tail_u_slope), r_.tail_u_slope,
          "fitted d ln||u||/ds = " + Fmt(*r_.tail_u_slope, 6) + tail_where +
              ", predicted 1/h - b lambda_w = " + Fmt(r_.predicted_u_slope, 6) + rule_u);
      Add(Claim::kInputC1, c1_claim, SlopeJudgement(r_.tail_du_slope), r_.tail_du_slope,
          "fitted d ln||du/dt||/ds = " + (r_.tail_du_slope ? Fmt(*r_.tail_du_slope, 6) : std::string("n/a")) +
              tail_where + ", predicted 2/h - b lambda_w = " + Fmt(r_.predicted_du_slope, 6) + rule_du);
    } else if (rest_) {
      Add(Claim::kInputBounded, bounded_claim, true, 0.0, kAtRest + ", so u = 0 is bounded");
      Add(Claim::kInputC1, c1_claim, true, 0.0, kAtRest + ", so u = 0 is C^1 (du/dt = 0)");
    } else {
      const std::optional<bool> undecided = zero ? std::optional<bool>(true) : std::nullopt;
      Add(Claim::kInputBounded, bounded_claim, undecided, std::nullopt, zero ? "delta(t0) = 0" : no_tail + rule_u);
      Add(Claim::kInputC1, c1_claim, undecided, std::nullopt, zero ? "delta(t0) = 0" : no_tail + rule_du);
    }
  }

  void PeakWithinBound() {
    const char* claim = "peak ||u|| <= the bound (12)-(14)";
    const std::optional<double> peak = PeakOrNull();
    if (peak && *peak == 0.0) {
      Add(Claim::kPeakWithinBound, claim, true, 0.0,
          "measured peak ||u|| = 0 (u = 0 at every accepted step), within any bound" +
              (r_.peak_input_bound ? ", here " + Fmt(*r_.peak_input_bound, 6) : std::string()));
    } else if (!r_.peak_input_bound) {
      Add(Claim::kPeakWithinBound, claim, std::nullopt, peak,
          "design gives no finite bound (h beta < 1 with schedule (3)); measured peak ||u|| = " +
              FmtLog(r_.log_peak_input));
    } else if (!peak) {
      Add(Claim::kPeakWithinBound, claim, false, std::nullopt,
          "||u|| grows without bound while design bounds it by " + Fmt(*r_.peak_input_bound));
    } else {
      const double ratio = *peak / *r_.peak_input_bound;
      std::string ev = "measured peak ||u|| = " + Fmt(*peak, 6) + " (at t - t0 = " + Fmt(r_.peak_input_t, 6) +
                       ", sampled at every accepted step) vs bound " + Fmt(*r_.peak_input_bound, 6) + ": ratio " +
                       Fmt(ratio, 4);
      if (!r_.hypotheses_hold) ev += "; the theorem's hypotheses do not all hold, so the bound is not claimed";
      Add(Claim::kPeakWithinBound, claim, ratio <= 1.0, ratio, ev);
    }
  }

  std::optional<double> PeakOrNull() const {
    if (r_.log_peak_input == kNegInf) return 0.0;  // u = 0 at every sample
    if (!std::isfinite(r_.log_peak_input) || r_.log_peak_input > 709) return std::nullopt;
    return std::exp(r_.log_peak_input);
  }

  const std::string kAtRest =
      "measured u = 0 at every accepted step: the state never moved (an equilibrium start, F(delta(t0)) = 0)";
  const JudgeInput& in_;
  const SimulateOptions& o_;
  SimulationResult& r_;
  bool rest_ = false;
};

}  // namespace

void Judge(const JudgeInput& in, SimulationResult* r) { Judging(in, r).All(); }

}  // namespace bearing_cert::analysis::internal
