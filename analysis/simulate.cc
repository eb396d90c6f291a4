#include "analysis/simulate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "lib/control_law.h"
#include "analysis/internal/invariants.h"
#include "analysis/internal/numeric.h"
#include "analysis/internal/stepper.h"
#include "lib/conditions.h"
#include "lib/errors.h"
#include "lib/gain_schedule.h"
#include "lib/geometry.h"

namespace bearing_cert::analysis {

using internal::Fmt;
using internal::FmtLog;
using internal::kNegInf;
using internal::LogNorm;

const char* ToString(SimulationStatus s) {
  switch (s) {
    case SimulationStatus::kOk: return "ok";
    case SimulationStatus::kStoppedEarly: return "stopped_early";
    case SimulationStatus::kFailed: return "failed";
  }
  return "failed";
}

const char* ToString(StopReason r) {
  switch (r) {
    case StopReason::kUnderflow: return "underflow";
    case StopReason::kStalled: return "stalled";
    case StopReason::kHorizon: return "horizon";
    case StopReason::kSMax: return "s_max";
    case StopReason::kMaxSteps: return "max_steps";
    case StopReason::kStatedEnd: return "stop_ratio";
    case StopReason::kZeroStart: return "zero_start";
    case StopReason::kStepFailure: return "step_failure";
  }
  return "step_failure";
}

void SimulateOptions::Validate() const {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw InputError(what);
  };
  need(rtol > 0 && rtol < 1e-2, "simulate: rtol = " + Fmt(rtol, 17) + ": must be in (0, 1e-2)");
  need(delta_floor >= 0 && delta_floor < 1, "simulate: delta_floor = " + Fmt(delta_floor, 17) + ": must be in [0, 1)");
  need(s_max >= 0, "simulate: s_max = " + Fmt(s_max, 17) + ": must be >= 0 (0 = no limit)");
  need(tolerance > 0 && tolerance < 1, "simulate: tolerance = " + Fmt(tolerance, 17) + ": must be in (0, 1)");
  need(tail_start > 0 && tail_start < 1, "simulate: tail_start = " + Fmt(tail_start, 17) + ": must be in (0, 1)");
  need(slope_tolerance >= 0, "simulate: slope_tolerance must be >= 0");
  need(envelope_slack >= 0, "simulate: envelope_slack must be >= 0");
  need(std::isfinite(post_time), "simulate: post_time must be finite");
  need(grid >= 0 && grid <= 10000000, "simulate: grid = " + std::to_string(grid) + ": must be in [0, 1e7]");
  need(post_rows >= 0 && post_rows <= 10000000, "simulate: post_rows must be in [0, 1e7]");
  need(max_steps > 0, "simulate: max_steps must be > 0");
  need(stall_steps > 0, "simulate: stall_steps must be > 0");
  need(stop_ratio >= 0 && stop_ratio < 1, "simulate: stop_ratio = " + Fmt(stop_ratio, 17) + ": must be in [0, 1)");
  for (double e : crossing_levels) need(e > 0 && std::isfinite(e), "simulate: crossing levels must be finite and > 0");
}

const Judgement* SimulationResult::Find(const std::string& name) const {
  for (const Judgement& j : judgements)
    if (j.name == name) return &j;
  return nullptr;
}

std::optional<bool> SimulationResult::Holds(const std::string& name) const {
  const Judgement* j = Find(name);
  return j ? j->holds : std::nullopt;
}

std::optional<double> SimulationResult::PeakInput() const {
  if (Holds("input_bounded") == std::optional<bool>(false)) return std::nullopt;
  if (log_peak_input == -std::numeric_limits<double>::infinity()) return 0.0;  // u ≡ 0: started at the target
  if (!std::isfinite(log_peak_input) || log_peak_input > 709) return std::nullopt;
  return std::exp(log_peak_input);
}

namespace {

/// The simulation run: setup, both phases, and the bookkeeping of the checks.
class Run {
 public:
  Run(const Formation& f, const SpectrumResult& spectrum, const DesignResult& design, const SimulateOptions& o)
      : f_(f), o_(o), K_(f), design_(design), sched_(ResolveGains(f)) {
    g_ = sched_.g;
    r_.gains = g_;
    r_.gamma = RequireGamma(f);
    p0_ = RequireInitial(f);
    d_ = f.d;
    n_ = f.n();
    dn_ = d_ * n_;
    a_ = g_.a;
    b_ = g_.b;
    h_ = g_.h;
    T_ = g_.T;
    r_.leader_follower = f.leader_follower();
    r_.schedule23 = sched_.hardware();
    r_.lambda_w = f.leader_follower() ? spectrum.lambda_w_ff.value : spectrum.lambda_w.value;
    r_.predicted_tail_exponent = b_ * r_.lambda_w;
    r_.predicted_u_slope = TailSlope(0, b_, h_, r_.lambda_w);
    r_.predicted_du_slope = TailSlope(1, b_, h_, r_.lambda_w);
    r_.peak_input_bound = design.peak_input_bound;
    if (!spectrum.rigid_estimate())
      r_.notes.push_back("the target is not infinitesimally bearing rigid (floating-point rank " +
                         std::to_string(spectrum.rank) + " < " + std::to_string(spectrum.expected_rank) +
                         "): the law may settle on another formation with the same bearings, and the "
                         "predicted tail exponent b lambda_w is meaningless");
    // Centroid and scale are exact equalities that a floating-point start meets
    // only to rounding: they are judged by SetupInvariants (normalised within
    // normalized_tolerance) instead of by design's == comparison.
    r_.hypotheses_hold = true;
    for (const auto& c : design.conditions)
      if (c.name != "centroid" && c.name != "scale") r_.hypotheses_hold = r_.hypotheses_hold && c.holds;
    for (int l : f.leaders)
      for (int c = 0; c < d_; ++c) leader_coords_.push_back(l * d_ + c);
    post_time_ = o.post_time >= 0 ? o.post_time : (r_.schedule23 ? T_ : 0.25 * T_);
    r_.tolerance = o.tolerance;
    r_.method = o.method == SimulateOptions::Method::kDopri5 ? "Dormand-Prince 5(4)" : "Fehlberg 7(8)";
    r_.rtol = o.rtol;
    r_.post_time = post_time_;
  }

  SimulationResult Execute() {
    const auto start = std::chrono::steady_clock::now();
    delta_ = p0_ - f_.target;
    SetupInvariants();
    delta0_vec_ = delta_;
    lnd0_ = LogNorm(delta_);
    polar_ = o_.coordinates == SimulateOptions::Coordinates::kPolar;
    for (int q : leader_coords_) polar_ = polar_ && delta_[q] == 0.0;
    if (o_.coordinates == SimulateOptions::Coordinates::kPolar && !polar_)
      r_.notes.push_back("a leader does not start on its target: integrated in deviation coordinates");
    r_.coordinates = polar_ ? "polar" : "deviation";
    r_.delta0 = std::exp(lnd0_);
    if (!(lnd0_ > kNegInf)) {
      ZeroStart();
    } else {
      SPhase();
      if (r_.status != SimulationStatus::kFailed && post_time_ > 0) PostPhase();
      Judge();
    }
    r_.elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return std::move(r_);
  }

 private:
  void SetupInvariants() {
    if (f_.leader_follower()) {
      r_.invariants = "none";
      return;
    }
    inv_.d = d_;
    inv_.n = n_;
    inv_.rstar = Centered<double>(d_, f_.target);
    inv_.R2 = inv_.rstar.squaredNorm();
    inv_.centroid_acc = VecX::Zero(d_);
    VecX m;
    double E;
    inv_.Measure(delta_, &m, &E);
    const double s_star = std::sqrt(inv_.R2 / n_);
    const bool normalized = m.norm() <= o_.normalized_tolerance * s_star &&
                            std::abs(E) <= o_.normalized_tolerance * inv_.R2;
    if (!normalized) r_.hypotheses_hold = false;
    if (normalized) {
      inv_.m_target = VecX::Zero(d_);
      inv_.E_target = 0;
      r_.invariants = "target";
    } else {
      inv_.m_target = m;
      inv_.E_target = E;
      r_.invariants = "start";
      r_.notes.push_back("the start does not meet the leaderless preconditions centroid(p(t0)) = centroid(p*), "
                         "s(t0) = s* (centroid off by " + Fmt(m.norm()) + ", s(t0)/s* = " +
                         Fmt(std::sqrt((inv_.R2 + E) / inv_.R2), 8) +
                         "): the law keeps the start's centroid and scale, so delta cannot converge to 0");
    }
    if (o_.project) {
      inv_.Project(&delta_, 0, true);
      inv_.centroid_acc.setZero();
      inv_.scale_acc = 0;
    }
    project_ = o_.project;
  }

  void ZeroStart() {
    r_.stop = StopReason::kZeroStart;
    r_.message = "delta(t0) = 0: the start is the target, nothing to simulate";
    r_.min_distance = MinDistance(d_, f_.target).distance;
    r_.log_peak_input = kNegInf;
    r_.time_to_tolerance = 0.0;
    r_.s_to_tolerance = 0.0;
    r_.crossing_times.assign(o_.crossing_levels.size(), 0.0);
    Judge();
  }

  // --- observation ----------------------------------------------------------
  struct Point {
    bool s_phase = true;
    double s = 0, tau = 0, trem = 0;
  };

  double LnGain(const Point& pt) const { return pt.s_phase ? sched_.log_gain_of_s(pt.s) : std::log(a_); }

  /// ln‖du/dt‖ at δ with feedback F (math.md §5.4): du/dt = k̇F + k J_F(kF).
  double LnDu(const Point& pt, const VecX& delta, const VecX& F) {
    const double lnF = LogNorm(F);
    if (!(lnF > kNegInf)) return kNegInf;
    const double nF = std::exp(lnF);
    const VecX Fhat = F / nF;
    K_.EvalWithDerivative(delta, Fhat, &scratch_F_, &scratch_JF_);
    if (pt.s_phase) {
      const double c = sched_.c_of_s(pt.s);
      scratch_w_ = (b_ / h_) * Fhat + (c * c) * scratch_JF_;
      return 2.0 * sched_.log_mu_dot_over_mu_of_s(pt.s) + lnF + LogNorm(scratch_w_);
    }
    return 2.0 * std::log(a_) + lnF + LogNorm(scratch_JF_);
  }

  /// Bookkeeping at an accepted point (not at dense-output rows).
  void Observe(const Point& pt, const VecX& delta, const VecX& F) {
    const double lnd = LogNorm(delta);
    last_lnd_ = lnd;
    if (have_prev_) r_.v_max_log_increase = std::max(r_.v_max_log_increase, lnd - prev_lnd_);
    prev_lnd_ = lnd;
    have_prev_ = true;
    p_ = f_.target + delta;
    const ClosestPair cp = MinDistance(d_, p_);
    if (cp.distance < r_.min_distance) {
      r_.min_distance = cp.distance;
      r_.min_distance_t = T_ - pt.trem;
    }
    const double lnF = LogNorm(F);
    const double lnu = LnGain(pt) + lnF;
    if (lnu > r_.log_peak_input) {
      r_.log_peak_input = lnu;
      r_.peak_input_t = T_ - pt.trem;
    }
    if (pt.s_phase) {
      const double lnenv = LogEnvelope11(lnd0_, design_.alpha, design_.beta, pt.s, pt.tau);
      r_.envelope_max_log_ratio = std::max(r_.envelope_max_log_ratio, lnd - lnenv);
    }
    for (int q : leader_coords_)
      r_.leader_max_motion = std::max(r_.leader_max_motion, std::abs(delta[q] - delta0_vec_[q]));
    const bool tail = pt.s_phase && lnd <= lnd0_ + std::log(o_.tail_start);
    double lndu = std::numeric_limits<double>::quiet_NaN();
    // du/dt costs about three F evaluations: every point before the tail, every
    // 4th in the tail (enough for the slope fit).
    if (!tail || (tail_count_ % 4) == 0) {
      lndu = LnDu(pt, delta, F);
      if (std::isfinite(lndu)) r_.log_peak_du = std::max(r_.log_peak_du, lndu);
    }
    if (tail) {
      ++tail_count_;
      tail_pts_.push_back({pt.s, lnd, lnu, lndu});
    }
  }

  TrajectoryRow MakeRow(const Point& pt, const VecX& delta) {
    TrajectoryRow row;
    row.phase = pt.s_phase ? "s" : "t";
    row.s = pt.s;
    row.t = f_t0_ + (T_ - pt.trem);
    if (pt.s_phase) row.t = f_t0_ + pt.tau;
    row.t_remaining = pt.trem;
    row.p = f_.target + delta;
    row.delta_norm = std::exp(LogNorm(delta));
    VecX F(dn_);
    K_.Eval(delta.data(), F.data());
    const double lnk = LnGain(pt);
    row.u_agent.resize(n_);
    for (int i = 0; i < n_; ++i) row.u_agent[i] = internal::SafeExp(lnk + LogNorm(F.data() + i * d_, d_));
    row.u_norm = internal::SafeExp(lnk + LogNorm(F));
    row.min_distance = MinDistance(d_, row.p).distance;
    return row;
  }

  /// First t inside the last step with ln‖δ‖ ≤ level: bisection on the dense
  /// output, then secant steps on the method-accurate state (AccurateAt).
  template <class St>
  double Crossing(St& st, double level) {
    double lo = st.t_old(), hi = st.t();
    VecX x;
    for (int it = 0; it < 60 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++it) {
      const double mid = 0.5 * (lo + hi);
      st.DenseAt(mid, &x);
      if (LnDelta(x) > level)
        lo = mid;
      else
        hi = mid;
    }
    // Secant refinement; g is monotone decreasing and smooth on the step.
    auto g = [&](double t) {
      st.AccurateAt(t, &x);
      return LnDelta(x) - level;
    };
    const double a = st.t_old(), b = st.t();
    double t1 = hi, g1 = g(t1);
    double t0 = std::clamp(hi - 1e-6 * (b - a) * (g1 > 0 ? -1 : 1), a, b), g0 = g(t0);
    for (int it = 0; it < 6 && g1 != g0 && std::abs(t1 - t0) > 1e-15 * std::max(1.0, std::abs(t1)); ++it) {
      const double t2 = std::clamp(t1 - g1 * (t1 - t0) / (g1 - g0), a, b);
      t0 = t1;
      g0 = g1;
      t1 = t2;
      g1 = g(t1);
    }
    return std::isfinite(t1) ? t1 : hi;
  }

  /// The tolerance and the absolute crossing levels reached in the last step.
  template <class St>
  void FindTolerance(St& st, bool s_phase) {
    const double lnx = LnDelta(st.x());
    auto to_time = [&](double x) { return s_phase ? sched_.tau_of_s(x) : x; };
    if (!r_.time_to_tolerance) {
      const double target = lnd0_ + std::log(o_.tolerance);
      if (lnx <= target) {
        const double hi = Crossing(st, target);
        r_.s_to_tolerance = s_phase ? hi : r_.s_end;
        r_.time_to_tolerance = to_time(hi);
      }
    }
    for (size_t k = 0; k < o_.crossing_levels.size(); ++k) {
      if (r_.crossing_times[k]) continue;
      const double level = std::log(o_.crossing_levels[k]);
      if (lnx <= level) r_.crossing_times[k] = to_time(Crossing(st, level));
    }
  }

  // --- the s-phase: [t0, t0+T) as s ∈ [0, ∞) (or [0, s_T] for (23)) ----------
  struct SSys {
    Run* run;
    void operator()(const internal::State& x, internal::State& dxdt, double s) const {
      dxdt.resize(x.size());
      const double c = run->sched_.c_of_s(s);
      if (!run->polar_) {
        run->K_.Eval(x.data(), dxdt.data());
        dxdt *= c;
        return;
      }
      // δ = e^z y; G = F(δ)/e^z. Below e^-600, F(δ)/‖δ‖ equals its linear limit
      // to ~1e-260 relative, so z is clamped there and δ never underflows.
      const int dn = run->dn_;
      const double ez = std::exp(std::max(x[dn], -600.0));
      VecX& dl = run->scratch_delta_;
      dl = ez * x.head(dn);
      run->K_.Eval(dl.data(), dxdt.data());
      dxdt.head(dn) /= ez;
      const double yy = x.head(dn).squaredNorm();
      const double gdot = x.head(dn).dot(dxdt.head(dn)) / yy;
      dxdt.head(dn) -= gdot * x.head(dn);
      dxdt.head(dn) *= c;
      dxdt[dn] = c * gdot;
    }
  };

  /// δ from the integrated state (polar or deviation).
  void ToDelta(const internal::State& x, VecX* delta) const {
    if (!polar_) {
      *delta = x;
      return;
    }
    *delta = std::exp(x[dn_]) * x.head(dn_);
  }
  double LnDelta(const internal::State& x) const {
    return polar_ ? x[dn_] + LogNorm(x.data(), dn_) : LogNorm(x);
  }
  /// F(δ) at the current state from the stored derivative (no new evaluation).
  void FeedbackFromDerivative(const internal::State& x, const internal::State& dxdt, double c, VecX* F) const {
    if (!polar_) {
      *F = dxdt / c;
      return;
    }
    const double yy = x.head(dn_).squaredNorm();
    *F = (std::exp(x[dn_]) / c) * (dxdt.head(dn_) + (dxdt[dn_] / yy) * x.head(dn_));
  }
  struct TSys {
    Run* run;
    void operator()(const internal::State& x, internal::State& dxdt, double /*t*/) const {
      dxdt.resize(x.size());
      run->K_.Eval(x.data(), dxdt.data());
      dxdt *= run->a_;
    }
  };

  void SPhase() {
    if (o_.method == SimulateOptions::Method::kFehlberg78)
      SPhaseWith<internal::Method::kFehlberg78>();
    else
      SPhaseWith<internal::Method::kDopri5>();
  }
  void PostPhase() {
    if (o_.method == SimulateOptions::Method::kFehlberg78)
      PostPhaseWith<internal::Method::kFehlberg78>();
    else
      PostPhaseWith<internal::Method::kDopri5>();
  }

  template <internal::Method M>
  void SPhaseWith() {
    internal::Stepper<SSys, M> st(SSys{this}, o_.rtol, polar_ ? dn_ : -1);
    internal::State X;
    if (polar_) {
      X.resize(dn_ + 1);
      X.head(dn_) = delta_ / std::exp(lnd0_);
      X[dn_] = lnd0_;
    } else {
      X = delta_;
    }
    st.Initialize(X, 0.0, 1e-4);
    const double s_T = sched_.s_at_T();
    double s_limit = s_T;
    if (o_.s_max > 0) s_limit = std::min(s_limit, o_.s_max);
    r_.min_distance = std::numeric_limits<double>::infinity();
    r_.log_peak_input = kNegInf;
    r_.log_peak_du = kNegInf;

    // Output rows: uniform in t on [t0, t0+T), then one per decade of ‖δ‖.
    std::vector<double> grid_s;
    if (o_.record)
      for (int j = 0; j < o_.grid; ++j) grid_s.push_back(sched_.s_of_tau(T_ * j / o_.grid));
    size_t next_grid = 0;
    const double ln10 = std::log(10.0);
    double next_decade = std::floor(lnd0_ / ln10);

    VecX F;
    FeedbackFromDerivative(st.x(), st.dxdt(), sched_.c_of_s(0.0), &F);
    Point pt{true, 0.0, 0.0, sched_.t_remaining_of_s(0.0)};
    Observe(pt, delta_, F);
    if (o_.record && next_grid < grid_s.size() && grid_s[0] == 0.0) {
      r_.rows.push_back(MakeRow(pt, delta_));
      ++next_grid;
    }
    r_.crossing_times.assign(o_.crossing_levels.size(), std::nullopt);
    for (size_t k = 0; k < o_.crossing_levels.size(); ++k)
      if (lnd0_ <= std::log(o_.crossing_levels[k])) r_.crossing_times[k] = 0.0;

    int stall = 0;
    VecX xs, ds;
    r_.stop = StopReason::kUnderflow;
    for (;;) {
      if (r_.steps >= o_.max_steps) {
        r_.stop = StopReason::kMaxSteps;
        break;
      }
      if (!st.Step(s_limit)) {
        r_.stop = StopReason::kStepFailure;
        r_.status = SimulationStatus::kFailed;
        r_.message = "the step-size controller gave up at s = " + Fmt(st.t(), 8);
        break;
      }
      ++r_.steps;
      const double s = st.t();
      // Dense-output rows inside this step (before any projection).
      while (next_grid < grid_s.size() && grid_s[next_grid] <= s) {
        st.DenseAt(grid_s[next_grid], &xs);
        ToDelta(xs, &ds);
        const double sg = grid_s[next_grid];
        r_.rows.push_back(MakeRow(Point{true, sg, sched_.tau_of_s(sg), sched_.t_remaining_of_s(sg)}, ds));
        ++next_grid;
      }
      FindTolerance(st, true);
      // Stalled: the step moved δ by no more than its own error allowance
      // (the state then wanders on the set of equilibria at the rtol level).
      ToDelta(st.x(), &ds);
      ToDelta(st.x_old(), &xs);
      const double change = (ds - xs).template lpNorm<Eigen::Infinity>();
      stall = (change <= std::max(0x1p-46, 10 * o_.rtol) * ds.template lpNorm<Eigen::Infinity>()) ? stall + 1 : 0;
      const double c = sched_.c_of_s(s);
      if (polar_) {
        X = st.x();
        if (project_ && !f_.leader_follower() && r_.invariants == "target") {
          VecX y = X.head(dn_);
          double z = X[dn_];
          if (inv_.ProjectPolar(&y, &z, o_.projection_threshold, false)) {
            ++r_.projections;
            X.head(dn_) = y;
            X[dn_] = z;
            st.Reset(X);
          }
        } else if (project_ && !f_.leader_follower()) {
          ToDelta(X, &delta_);
          if (inv_.Project(&delta_, o_.projection_threshold, false)) {
            ++r_.projections;
            const double ln = LogNorm(delta_);
            X.head(dn_) = delta_ / std::exp(ln);
            X[dn_] = ln;
            st.Reset(X);
          }
        }
        ToDelta(st.x(), &delta_);
      } else {
        delta_ = st.x();
        if (project_ && inv_.Project(&delta_, o_.projection_threshold, false)) {
          ++r_.projections;
          st.Reset(delta_);
        }
      }
      const double xinf = polar_ ? std::exp(st.x()[dn_]) * st.x().head(dn_).template lpNorm<Eigen::Infinity>()
                                 : st.x().template lpNorm<Eigen::Infinity>();
      FeedbackFromDerivative(st.x(), st.dxdt(), c, &F);
      pt = Point{true, s, sched_.tau_of_s(s), sched_.t_remaining_of_s(s)};
      Observe(pt, delta_, F);
      if (o_.record && next_grid >= grid_s.size() && last_lnd_ / ln10 < next_decade) {
        r_.rows.push_back(MakeRow(pt, delta_));
        next_decade = std::floor(last_lnd_ / ln10);
      }
      if (o_.stop_ratio > 0 && last_lnd_ <= lnd0_ + std::log(o_.stop_ratio)) {
        r_.stop = StopReason::kStatedEnd;
        break;
      }
      if (!std::isfinite(xinf)) {  // a non-finite state is a failed step, never a figure
        r_.stop = StopReason::kStepFailure;
        r_.status = SimulationStatus::kFailed;
        r_.message = "the state became non-finite at s = " + Fmt(s, 8);
        break;
      }
      if (!r_.schedule23 && xinf <= o_.delta_floor) {
        r_.stop = StopReason::kUnderflow;
        break;
      }
      if (s >= s_T) {
        r_.stop = StopReason::kHorizon;
        break;
      }
      if (o_.s_max > 0 && s >= o_.s_max) {
        r_.stop = StopReason::kSMax;
        break;
      }
      if (stall >= o_.stall_steps) {
        r_.stop = StopReason::kStalled;
        break;
      }
    }
    r_.rhs_evaluations += st.rhs_evaluations();
    r_.rejected_steps += st.rejected();
    r_.s_end = st.t();
    r_.t_end_s_phase = sched_.tau_of_s(r_.s_end);
    r_.delta_final = std::exp(LogNorm(delta_));
    if (r_.stop == StopReason::kSMax || r_.stop == StopReason::kMaxSteps) {
      r_.status = SimulationStatus::kStoppedEarly;
      r_.message = std::string("the s-integration stopped at the stated end (") + ToString(r_.stop) + ") s = " +
                   Fmt(r_.s_end, 8) + " before the state underflowed";
    }
    if (r_.schedule23) {
      const double jump = b_ * h_ / (sched_.horizon() - T_) * std::exp(LogNorm(F));
      r_.input_jump_at_T = jump;
    }
    // The final row at t0+T.
    if (o_.record) {
      Point end{true, r_.s_end, r_.schedule23 ? T_ : sched_.tau_of_s(r_.s_end), r_.schedule23 ? 0.0 : sched_.t_remaining_of_s(r_.s_end)};
      r_.rows.push_back(MakeRow(end, delta_));
    }
    r_.delta_after = r_.delta_final;
  }

  // --- after t0+T: μ̇ = 0, gain a, integrated in t -------------------------------
  template <internal::Method M>
  void PostPhaseWith() {
    polar_ = false;  // δ is tiny but representable here: plain deviation coordinates
    internal::Stepper<TSys, M> st(TSys{this}, o_.rtol);
    st.Initialize(delta_, T_, std::min(1e-3, post_time_));
    const double t_end = T_ + post_time_;
    std::vector<double> grid_t;
    if (o_.record)
      for (int j = 1; j <= o_.post_rows; ++j) grid_t.push_back(T_ + post_time_ * j / o_.post_rows);
    size_t next = 0;
    VecX xs, F;
    long steps = 0;
    while (st.t() < t_end) {
      if (steps >= o_.max_steps || !st.Step(t_end)) {
        r_.notes.push_back("the post-T integration stopped at t = " + Fmt(st.t(), 8));
        break;
      }
      ++steps;
      ++r_.steps;
      const double t = st.t();
      while (next < grid_t.size() && grid_t[next] <= t) {
        st.DenseAt(grid_t[next], &xs);
        r_.rows.push_back(MakeRow(Point{false, r_.s_end, grid_t[next], T_ - grid_t[next]}, xs));
        ++next;
      }
      FindTolerance(st, false);
      delta_ = st.x();
      if (project_ && inv_.Project(&delta_, o_.projection_threshold, false)) {
        ++r_.projections;
        st.Reset(delta_);
      }
      F = st.dxdt() / a_;
      Observe(Point{false, r_.s_end, t, T_ - t}, delta_, F);
    }
    r_.rhs_evaluations += st.rhs_evaluations();
    r_.rejected_steps += st.rejected();
    r_.delta_after = std::exp(LogNorm(delta_));
  }

  // --- judgements -------------------------------------------------------------
  void Add(std::string name, std::string claim, std::optional<bool> holds, std::optional<double> figure,
           std::string evidence) {
    r_.judgements.push_back({std::move(name), std::move(claim), holds, figure, std::move(evidence)});
  }

  void Judge() {
    const bool zero = r_.stop == StopReason::kZeroStart;
    const double tol_final = 1e-12;
    // Convergence at t0+T.
    {
      const bool ok = r_.delta_final <= tol_final * r_.delta0;
      std::string ev = "||delta|| = " + Fmt(r_.delta_final) + " at the end of the s-phase (s = ln mu = " +
                       Fmt(r_.s_end, 6) + ", stop: " + ToString(r_.stop) + "), ||delta(t0)|| = " + Fmt(r_.delta0) +
                       "; rule: ||delta(t0+T)|| <= 1e-12 ||delta(t0)||";
      if (r_.schedule23) ev += "; schedule (23) keeps the gain finite, so delta(t0+T) is small but not 0 by design";
      if (!r_.schedule23 && (r_.stop == StopReason::kUnderflow || r_.stop == StopReason::kStatedEnd))
        ev += "; V is non-increasing, so this bounds ||delta(t0+T)||";
      Add("converged_at_T", "delta(t0+T) = 0 (Theorems 2/4)", zero ? true : ok, r_.delta_final, ev);
    }
    // Collision avoidance (7).
    Add("collision_avoided", "||p_i(t) - p_j(t)|| > gamma for all pairs and t ((7), Theorems 1/3)",
        r_.min_distance > r_.gamma, r_.min_distance,
        "minimum over all pairs at every accepted step = " + Fmt(r_.min_distance, 6) + " (at t - t0 = " +
            Fmt(r_.min_distance_t, 6) + ") vs gamma = " + Fmt(r_.gamma, 6));
    // Envelope (11).
    {
      const double slack = std::log1p(o_.envelope_slack);
      std::string ev = "max over [t0, t0+T) of ||delta|| / (mu^-beta e^-alpha(t-t0) ||delta(t0)||) = " +
                       FmtLog(r_.envelope_max_log_ratio, 8) + " with alpha = " + Fmt(design_.alpha) +
                       ", beta = " + Fmt(design_.beta) + " from design; rule: <= 1 + " + Fmt(o_.envelope_slack);
      if (!r_.hypotheses_hold) ev += "; the theorem's hypotheses do not all hold for this start, so (11) is not claimed";
      Add("envelope_holds", "envelope (11) on [t0, t0+T)", zero || r_.envelope_max_log_ratio <= slack,
          std::exp(r_.envelope_max_log_ratio), ev);
    }
    // Invariants or leaders.
    if (!r_.leader_follower) {
      r_.centroid_drift = inv_.centroid_acc.size() ? inv_.centroid_acc.norm() : 0.0;
      r_.scale_drift = std::abs(inv_.scale_acc);
      const double s_star = inv_.R2 > 0 ? std::sqrt(inv_.R2 / n_) : 1.0;
      const double lim = 1e-6 * s_star;
      Add("invariants_conserved", "the leaderless law keeps centroid and scale (paper §III)",
          project_ ? std::optional<bool>(r_.centroid_drift <= lim && r_.scale_drift <= lim) : std::nullopt,
          std::max(r_.centroid_drift, r_.scale_drift),
          "integrator defect removed by " + std::to_string(r_.projections) +
              " projections, summed: centroid " + Fmt(r_.centroid_drift) + ", scale " + Fmt(r_.scale_drift) +
              " (the law itself has sum_i u_i = 0 and r^T u = 0); rule: both <= 1e-6 s*; invariants: " +
              r_.invariants);
    } else {
      Add("leaders_still", "leaders never move (F_i = 0 for leaders, (18))", r_.leader_max_motion == 0.0,
          r_.leader_max_motion, "max |p_leader(t) - p_leader(t0)| over every step = " + Fmt(r_.leader_max_motion));
    }
    Add("v_nonincreasing", "V = ||delta||^2/2 is non-increasing", r_.v_max_log_increase <= 1e-9,
        r_.v_max_log_increase,
        "largest increase of ln||delta|| between accepted steps = " + Fmt(r_.v_max_log_increase) +
            "; rule: <= 1e-9 (integration error)");
    // Tail: fitted on its second half in s, where the a-term of the gain and
    // the faster modes have decayed (math.md §4 is about the limit s → ∞).
    if (!tail_pts_.empty()) {
      const double s_mid = 0.5 * (tail_pts_.front().s + tail_pts_.back().s);
      for (const TailPoint& q : tail_pts_) {
        if (q.s < s_mid) continue;
        fit_delta_.Add(q.s, q.lnd);
        fit_u_.Add(q.s, q.lnu);
        if (std::isfinite(q.lndu)) fit_du_.Add(q.s, q.lndu);
      }
    }
    const bool tail_ok = fit_delta_.ok() && fit_delta_.count >= 8;
    if (tail_ok) {
      r_.tail_exponent = -fit_delta_.slope();
      r_.tail_u_slope = fit_u_.slope();
      if (fit_du_.ok()) r_.tail_du_slope = fit_du_.slope();
      r_.tail_points = static_cast<int>(fit_delta_.count);
      r_.tail_s_begin = fit_delta_.x_min;
      r_.tail_s_end = fit_delta_.x_max;
    }
    const std::string tail_where = tail_ok ? " on the tail s in [" + Fmt(r_.tail_s_begin, 5) + ", " +
                                                 Fmt(r_.tail_s_end, 5) + "] (" + std::to_string(r_.tail_points) +
                                                 " steps: the second half of the tail ||delta|| <= " + Fmt(o_.tail_start) + " ||delta(t0)||)"
                                           : "";
    const std::string no_tail = "the integration did not reach the tail ||delta|| <= " + Fmt(o_.tail_start) +
                                " ||delta(t0)|| of the s-phase";
    if (tail_ok) {
      const double rel = std::abs(*r_.tail_exponent - r_.predicted_tail_exponent) / r_.predicted_tail_exponent;
      Add("tail_exponent_matches", "kappa = -d ln||delta||/ds equals b lambda_w (math.md §4)", rel <= 0.05,
          *r_.tail_exponent,
          "fitted kappa = " + Fmt(*r_.tail_exponent, 6) + tail_where + " vs b lambda_w = " +
              Fmt(r_.predicted_tail_exponent, 6) + " (relative difference " + Fmt(rel, 3) + "); rule: within 5%");
    } else {
      Add("tail_exponent_matches", "kappa = -d ln||delta||/ds equals b lambda_w (math.md §4)", zero ? std::optional<bool>(true) : std::nullopt,
          std::nullopt, zero ? "delta(t0) = 0" : no_tail);
    }
    const double tol = o_.slope_tolerance;
    auto slope_judgement = [&](const std::optional<double>& slope) -> std::optional<bool> {
      if (!slope) return std::nullopt;
      if (*slope > tol) return false;
      if (*slope < -tol) return true;
      return std::nullopt;  // marginal
    };
    if (r_.schedule23) {
      const double kmax = sched_.max_gain<double>();
      Add("input_bounded", "u is bounded on [t0, inf)", true, PeakOrNull(),
          "schedule (23): the gain is at most a + b h/(T_bar - T) = " + Fmt(kmax) +
              " and ||F|| is bounded, so u is bounded; measured peak ||u|| = " + FmtLog(r_.log_peak_input));
      const double jump = r_.input_jump_at_T.value_or(0.0);
      const double peak = std::exp(r_.log_peak_input);
      Add("input_c1", "u is C^1", zero ? true : jump <= 1e-9 * peak, jump,
          "schedule (23): mu-dot drops to 0 at t0+T, so u jumps there by b h/(T_bar - T) ||F(delta(t0+T))|| = " +
              Fmt(jump) + "; rule: C^1 iff the jump <= 1e-9 peak ||u||");
    } else {
      const std::string rule_u = "; rule: ||u|| ~ mu^(1/h - b lambda) in the tail, bounded iff the fitted slope "
                                 "d ln||u||/ds < -" + Fmt(tol) + ", unbounded iff > " + Fmt(tol) +
                                 ", undecided between";
      const std::string rule_du = "; rule: ||du/dt|| ~ mu^(2/h - b lambda), C^1 iff the fitted slope "
                                  "d ln||du/dt||/ds < -" + Fmt(tol) + " (du/dt -> 0 = its value after t0+T), "
                                  "not C^1 iff > " + Fmt(tol) + ", undecided between; du/dt = k'F + k J_F(kF) by "
                                  "forward-mode (dual-number) differentiation";
      if (tail_ok) {
        Add("input_bounded", "u is bounded up to and past t0+T (Theorems 2/4, Remark 7)",
            slope_judgement(r_.tail_u_slope), r_.tail_u_slope,
            "fitted d ln||u||/ds = " + Fmt(*r_.tail_u_slope, 6) + tail_where + ", predicted 1/h - b lambda_w = " +
                Fmt(r_.predicted_u_slope, 6) + rule_u);
        Add("input_c1", "u is C^1 (Theorems 2/4, Remark 7)", slope_judgement(r_.tail_du_slope), r_.tail_du_slope,
            "fitted d ln||du/dt||/ds = " + (r_.tail_du_slope ? Fmt(*r_.tail_du_slope, 6) : std::string("n/a")) +
                tail_where + ", predicted 2/h - b lambda_w = " + Fmt(r_.predicted_du_slope, 6) + rule_du);
      } else {
        Add("input_bounded", "u is bounded up to and past t0+T (Theorems 2/4, Remark 7)",
            zero ? std::optional<bool>(true) : std::nullopt, std::nullopt, zero ? "delta(t0) = 0" : no_tail + rule_u);
        Add("input_c1", "u is C^1 (Theorems 2/4, Remark 7)", zero ? std::optional<bool>(true) : std::nullopt,
            std::nullopt, zero ? "delta(t0) = 0" : no_tail + rule_du);
      }
    }
    // Peak vs certified bound.
    {
      const std::optional<double> peak = PeakOrNull();
      if (!r_.peak_input_bound) {
        Add("peak_within_bound", "peak ||u|| <= the bound (12)-(14)", std::nullopt, peak,
            "design gives no finite bound (h beta < 1 with schedule (3)); measured peak ||u|| = " +
                FmtLog(r_.log_peak_input));
      } else if (!peak) {
        Add("peak_within_bound", "peak ||u|| <= the bound (12)-(14)", false, std::nullopt,
            "||u|| grows without bound while design bounds it by " + Fmt(*r_.peak_input_bound));
      } else {
        const double ratio = *peak / *r_.peak_input_bound;
        std::string ev = "measured peak ||u|| = " + Fmt(*peak, 6) + " (at t - t0 = " + Fmt(r_.peak_input_t, 6) +
                         ", sampled at every accepted step) vs bound " + Fmt(*r_.peak_input_bound, 6) +
                         ": ratio " + Fmt(ratio, 4);
        if (!r_.hypotheses_hold) ev += "; the theorem's hypotheses do not all hold, so the bound is not claimed";
        Add("peak_within_bound", "peak ||u|| <= the bound (12)-(14)", ratio <= 1.0, ratio, ev);
      }
    }
  }

  std::optional<double> PeakOrNull() const {
    if (!std::isfinite(r_.log_peak_input) || r_.log_peak_input > 709) return std::nullopt;
    return std::exp(r_.log_peak_input);
  }

  const Formation& f_;
  SimulateOptions o_;
  FeedbackKernel K_;
  const DesignResult& design_;
  Schedule sched_;
  SimulationResult r_;
  Gains g_;
  VecX p0_, p_, delta_, delta0_vec_;
  int d_ = 0, n_ = 0, dn_ = 0;
  double a_ = 0, b_ = 0, h_ = 0, T_ = 0, post_time_ = 0;
  const double f_t0_ = 0.0;
  double lnd0_ = 0, prev_lnd_ = 0, last_lnd_ = 0;
  bool have_prev_ = false, project_ = false, polar_ = false;
  VecX scratch_delta_;
  int tail_count_ = 0;
  std::vector<int> leader_coords_;
  internal::Invariants inv_;
  internal::LineFit fit_delta_, fit_u_, fit_du_;
  struct TailPoint {
    double s, lnd, lnu, lndu;
  };
  std::vector<TailPoint> tail_pts_;
  VecX scratch_F_, scratch_JF_, scratch_w_;
};

}  // namespace

SimulationResult SimulateWithDesign(const Formation& f, const SpectrumResult& spectrum, const DesignResult& design,
                                    const SimulateOptions& options) {
  options.Validate();
  Run run(f, spectrum, design, options);
  SimulationResult r = run.Execute();
  if (r.stop == StopReason::kStepFailure && options.coordinates == SimulateOptions::Coordinates::kPolar) {
    // Polar coordinates can break down on extremely stiff formations (e.g.
    // scale 1e-6, where bλ_w ~ 1e7): fall back to plain deviation coordinates.
    SimulateOptions o = options;
    o.coordinates = SimulateOptions::Coordinates::kDeviation;
    Run again(f, spectrum, design, o);
    SimulationResult d = again.Execute();
    d.notes.push_back("polar coordinates failed (" + r.message +
                      "); this run integrated the deviation delta directly (--coordinates deviation)");
    return d;
  }
  return r;
}

SimulationResult Simulate(const Formation& f, const SpectrumResult& spectrum, const SimulateOptions& options) {
  options.Validate();
  ResolveGains(f);
  RequireGamma(f);
  RequireInitial(f);
  const DesignResult design = ComputeDesign(f, spectrum);
  return SimulateWithDesign(f, spectrum, design, options);
}

}  // namespace bearing_cert::analysis
