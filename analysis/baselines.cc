#include "analysis/baselines.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/integrate.h"
#include "analysis/internal/invariants.h"
#include "analysis/internal/numeric.h"
#include "analysis/json_contract.h"
#include "lib/control_law.h"
#include "lib/design.h"
#include "lib/errors.h"
#include "lib/gain_schedule.h"
#include "lib/geometry.h"

namespace bearing_cert::analysis {

using internal::Fmt;
using internal::kNegInf;
using internal::LogNorm;

const char* ToString(Law law) {
  static const char* const kNames[] = {"prescribed_time", "exponential", "finite_time"};
  const auto i = static_cast<size_t>(law);
  return i < sizeof kNames / sizeof kNames[0] ? kNames[i] : "exponential";
}

void BaselineOptions::Validate() const {
  if (gain && !(*gain > 0 && std::isfinite(*gain)))
    throw InputError("baseline gain = " + Fmt(*gain, 17) + ": must be a finite number > 0");
  if (!(alpha > 0 && alpha < 1)) throw InputError("--alpha = " + Fmt(alpha, 17) + ": must be in (0, 1)");
  if (!(rtol > 0 && rtol < 1e-2) || !(rtol_finite_time > 0 && rtol_finite_time < 1e-2))
    throw InputError("baseline rtol must be in (0, 1e-2)");
  if (!(end_level > 0)) throw InputError("baseline end_level must be > 0");
  if (!(t_max_factor > 0)) throw InputError("baseline t_max_factor must be > 0");
  if (!(tail_start > 0 && tail_start < 1)) throw InputError("baseline tail_start must be in (0, 1)");
}

double BaselineGain(const Gains& g) { return Schedule(g).initial_gain<double>(); }

namespace {

/// The bookkeeping of a baseline run over the shared integrator
/// (analysis/integrate.h): level crossings, peak input, minimum distance,
/// the input exponents on the tail, and its end (settled, t_max, stalled).
class BaselineObserver : public internal::Observer {
 public:
  BaselineObserver(const Formation& f, const FeedbackKernel& K, const BaselineOptions& o, double lnd0, double t_max,
                   LawRun* run)
      : f_(f),
        K_(K),
        o_(o),
        run_(run),
        ln_gain_(std::log(run->gain)),
        ln_tail_(lnd0 + std::log(o.tail_start)),
        ln_end_(std::log(o.end_level)),
        t_max_(t_max) {
    lnd = lnd0;
  }
  void Start(double /*t*/, const VecX& /*delta*/, const VecX& F) override { log_peak = ln_gain_ + LogNorm(F); }
  void Step(internal::StepView& step) override {
    const double lnx = step.LnDelta();
    for (size_t k = 0; k < o_.crossing_levels.size(); ++k) {
      if (run_->crossing_times[k]) continue;
      const double level = std::log(o_.crossing_levels[k]);
      if (lnx <= level) run_->crossing_times[k] = step.BisectAccurate(level);
    }
  }
  bool Accepted(const internal::StepEnd& e) override {
    lnd = e.lnd;
    const double lnF = LogNorm(e.F);
    const double lnu = ln_gain_ + lnF;
    log_peak = std::max(log_peak, lnu);
    run_->min_distance = std::min(run_->min_distance, MinDistance(f_.d, VecX(f_.target + e.delta)).distance);
    if (lnd <= ln_tail_ && lnF > kNegInf) {
      const VecX Fhat = e.F / std::exp(lnF);
      K_.EvalWithDerivative(e.delta, Fhat, &Fs_, &JF_);
      const double lndu = 2.0 * ln_gain_ + lnF + LogNorm(JF_);
      fit_u.Add(lnd, lnu);
      fit_du.Add(lnd, lndu);
    }
    if (e.stall >= 50) {
      run_->status = "stalled";
      return true;
    }
    return !(e.t < t_max_ && lnd > ln_end_);
  }

  internal::LineFit fit_u, fit_du;
  double log_peak = kNegInf;
  double lnd;

 private:
  const Formation& f_;
  const FeedbackKernel& K_;
  const BaselineOptions& o_;
  LawRun* run_;
  double ln_gain_, ln_tail_, ln_end_, t_max_;
  VecX Fs_, JF_;
};

}  // namespace

LawRun SimulateBaseline(const Formation& f, Law law, const BaselineOptions& o) {
  o.Validate();
  if (law == Law::kPrescribedTime) throw InputError("SimulateBaseline: use Simulate for the prescribed-time law");
  const Gains g = ResolveGains(f);
  const VecX& p0 = RequireInitial(f);
  LawRun run;
  run.law = law;
  run.gain = o.gain ? *o.gain : BaselineGain(g);
  const double alpha = law == Law::kFiniteTime ? o.alpha : 1.0;
  run.form =
      law == Law::kExponential
          ? "u_i = -k sum_j P(g_ij) g*_ij, k = " + Fmt(run.gain, 6) + " (Zhao-Zelazo [13])"
          : "u_i = -k sum_j sig_alpha(P(g_ij) g*_ij), sig_alpha(x) = ||x||^(alpha-1) x, alpha = " + Fmt(alpha, 4) +
                ", k = " + Fmt(run.gain, 6) + " (finite time, after [17])";
  const FeedbackKernel K(f, alpha);
  VecX delta = p0 - f.target;

  internal::Invariants inv;
  const bool leaderless = !f.leader_follower();
  if (leaderless) {
    VecX m;
    double E;
    inv.Setup(f.d, f.target, delta, 1e-12, &m, &E);
    inv.Project(&delta, 0, true);
  }
  const double lnd0 = LogNorm(delta);
  run.delta0 = std::exp(lnd0);
  run.crossing_times.assign(o.crossing_levels.size(), std::nullopt);
  for (size_t k = 0; k < o.crossing_levels.size(); ++k)
    if (lnd0 <= std::log(o.crossing_levels[k])) run.crossing_times[k] = 0.0;
  run.min_distance = MinDistance(f.d, f.target + delta).distance;
  if (!(lnd0 > kNegInf)) {
    run.convergence_time = 0.0;
    run.bounded = run.c1 = true;
    return run;
  }

  // Fehlberg 7(8) for the smooth exponential law; Dormand–Prince 5(4) for the
  // finite-time law, whose right-hand side is only Hölder where an edge term vanishes.
  internal::Phase phase;
  phase.K = &K;
  phase.gain = run.gain;
  phase.method = law == Law::kFiniteTime ? SimulateOptions::Method::kDopri5 : SimulateOptions::Method::kFehlberg78;
  phase.rtol = law == Law::kFiniteTime ? o.rtol_finite_time : o.rtol;
  phase.invariants = leaderless ? &inv : nullptr;
  phase.projection_threshold = 1e-12;
  phase.t_limit = o.t_max_factor * g.T;
  phase.max_steps = o.max_steps;
  const double t_max = phase.t_limit;
  const double ln_end = std::log(o.end_level);
  BaselineObserver obs(f, K, o, lnd0, t_max, &run);
  double t_end = 0;
  if (lnd0 > ln_end) {
    const internal::PhaseResult res = internal::Integrate(phase, delta, obs);
    if (res.max_steps) run.status = "max_steps";
    if (res.step_failure) run.status = "step_failure at t = " + Fmt(res.t, 10);
    run.steps = res.steps;
    t_end = res.t;
  } else {
    VecX F0 = K(delta);
    F0 *= run.gain;
    obs.Start(0.0, delta, VecX(F0 / run.gain));
  }
  const double lnd = obs.lnd;
  const double log_peak = obs.log_peak;
  const internal::LineFit& fit_u = obs.fit_u;
  const internal::LineFit& fit_du = obs.fit_du;
  run.t_end = t_end;
  run.delta_end = std::exp(lnd);
  run.peak_input = internal::SafeExp(log_peak);
  if (fit_u.ok()) run.nu_u = fit_u.slope();
  if (fit_du.ok()) run.nu_du = fit_du.slope();
  // ‖u_i‖ ≤ k·deg(i) for both baselines (‖P g*‖ ≤ 1 and ‖sig_α(x)‖ = ‖x‖^α ≤ 1).
  run.bounded = true;
  if (law == Law::kExponential) {
    run.convergence_note = "asymptotic: delta never reaches 0 in finite time";
    run.c1 = true;
    run.smoothness_evidence =
        "u = k F(delta(t)) with F smooth along the trajectory: C-infinity; tail exponents "
        "nu_u = " +
        (run.nu_u ? Fmt(*run.nu_u, 4) : std::string("n/a")) +
        ", nu_du = " + (run.nu_du ? Fmt(*run.nu_du, 4) : std::string("n/a")) + " (d ln X / d ln||delta||, 1 expected)";
  } else {
    if (lnd <= ln_end) {
      run.convergence_time = run.t_end;
      run.convergence_note =
          "settling time: the first t with ||delta|| <= " + Fmt(o.end_level) + " (delta reaches 0 in finite time)";
    } else {
      run.convergence_note = "did not settle within " + Fmt(t_max) + " s";
    }
    if (run.nu_du) {
      run.c1 = *run.nu_du > 0.05;
      run.smoothness_evidence = "tail exponent nu_du = d ln||du/dt|| / d ln||delta|| = " + Fmt(*run.nu_du, 4) +
                                " (2 alpha - 1 = " + Fmt(2 * alpha - 1, 4) +
                                " expected); rule: C^1 iff nu_du > 0.05, i.e. du/dt -> 0 when delta settles at 0 "
                                "(otherwise du/dt jumps to 0 at the settling time)";
    } else {
      run.smoothness_evidence = "the tail ||delta|| <= " + Fmt(o.tail_start) + " ||delta(t0)|| was not reached";
    }
  }
  return run;
}

LawRun FromSimulation(const SimulationResult& r, const std::vector<double>& levels) {
  LawRun run;
  run.law = Law::kPrescribedTime;
  run.form = std::string("u_i = -(a + b mu'/mu) sum_j P(g_ij) g*_ij, schedule ") + (r.schedule23 ? "(23)" : "(3)");
  run.gain = BaselineGain(r.gains);
  run.delta0 = r.delta0;
  run.delta_end = r.delta_final;
  run.t_end = r.t_end_s_phase;
  run.crossing_times = r.crossing_times;
  run.crossing_times.resize(levels.size());
  if (!r.schedule23 && (r.stop == StopReason::kUnderflow || r.stop == StopReason::kZeroStart)) {
    run.convergence_time = r.gains.T;
    run.convergence_note = "t0 + T by construction: delta underflowed (||delta|| = " + Fmt(r.delta_final) +
                           ") as s = ln mu -> infinity, i.e. as t -> t0+T";
  } else {
    run.convergence_note = std::string("no exact convergence measured (stop: ") + ToString(r.stop) + ")";
  }
  const std::optional<double> peak = r.PeakInput();
  run.peak_input = peak ? *peak : std::numeric_limits<double>::infinity();
  run.min_distance = r.min_distance;
  if (r.tail_exponent && *r.tail_exponent > 0) {
    if (r.tail_u_slope) run.nu_u = -*r.tail_u_slope / *r.tail_exponent;
    if (r.tail_du_slope) run.nu_du = -*r.tail_du_slope / *r.tail_exponent;
  }
  run.bounded = r.Holds(Claim::kInputBounded);
  run.c1 = r.Holds(Claim::kInputC1);
  if (const Judgement* j = r.Find(Claim::kInputC1)) run.smoothness_evidence = j->evidence;
  run.steps = r.steps;
  run.status = ToString(r.status);
  return run;
}

CompareResult Compare(const Formation& f, const SpectrumResult& spectrum, const CompareOptions& o) {
  o.baseline.Validate();
  o.simulate.Validate();
  const Gains g = ResolveGains(f);
  const double gamma = RequireGamma(f);
  const VecX& p0 = RequireInitial(f);
  for (double q : o.fractions)
    if (!(q > 0 && q < 1)) throw InputError("compare: fraction " + Fmt(q, 17) + " must be in (0, 1)");
  if (!(o.coarse > 0 && o.fine > 0)) throw InputError("compare: tolerances must be > 0");
  CompareResult res;
  const int d = f.d, n = f.n();
  res.T = g.T;
  res.r_star = Centered<double>(d, f.target).norm();
  res.coarse_level = o.coarse * res.r_star;
  res.fine_level = o.fine * res.r_star;
  const std::vector<double> levels = {res.coarse_level, res.fine_level};
  const double dmin = MinDistance(d, f.target).distance;
  const double bound7 = (dmin - gamma) / std::sqrt(static_cast<double>(n));
  const VecX delta_file = p0 - f.target;
  const std::vector<int> moving = f.follower_coordinates();

  struct Start {
    std::string label;
    VecX p;
  };
  std::vector<Start> starts = {{"file", p0}};
  VecX dir = VecX::Zero(delta_file.size());
  for (int q : moving) dir[q] = delta_file[q];
  const double dir_norm = dir.norm();
  if (dir_norm > 0) {
    for (double q : o.fractions) {
      VecX p = p0;
      for (int c : moving) p[c] = f.target[c] + dir[c] * (q * bound7 / dir_norm);
      if (!f.leader_follower()) p = NormalizedStart<double>(d, p, f.target);
      const double dn0 = (p - f.target).norm();
      const double refl = ((p - f.target) + 2.0 * Centered<double>(d, f.target)).norm();
      if (!(dn0 < bound7) || !(refl > 0)) {
        res.skipped.push_back("q = " + Fmt(q) + ": ||delta(t0)|| = " + Fmt(dn0) + " violates (7) (bound " +
                              Fmt(bound7) + ")");
        continue;
      }
      starts.push_back({"q = " + Fmt(q), p});
    }
  }
  SimulateOptions so = o.simulate;
  so.crossing_levels = levels;
  so.record = false;
  so.post_time = 0;
  BaselineOptions bo = o.baseline;
  bo.crossing_levels = levels;
  for (const Start& s : starts) {
    Formation fs = f;
    fs.initial = s.p;
    CompareStart cs;
    cs.label = s.label;
    const SimulationResult pt = Simulate(fs, spectrum, so);
    cs.delta0 = pt.delta0;
    cs.runs.push_back(FromSimulation(pt, levels));
    cs.runs.push_back(SimulateBaseline(fs, Law::kExponential, bo));
    cs.runs.push_back(SimulateBaseline(fs, Law::kFiniteTime, bo));
    res.starts.push_back(std::move(cs));
  }
  std::sort(res.starts.begin(), res.starts.end(),
            [](const CompareStart& x, const CompareStart& y) { return x.delta0 < y.delta0; });

  // Judgements over the starts.
  auto times = [&](size_t law, bool conv) {
    std::vector<std::optional<double>> out;
    for (const CompareStart& cs : res.starts)
      out.push_back(conv ? cs.runs[law].convergence_time : cs.runs[law].crossing_times[1]);
    return out;
  };
  auto increasing = [](const std::vector<std::optional<double>>& v, double* spread) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    bool inc = true;
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i]) return false;
      lo = std::min(lo, *v[i]);
      hi = std::max(hi, *v[i]);
      if (i > 0 && !(*v[i] > *v[i - 1])) inc = false;
    }
    *spread = hi - lo;
    return inc;
  };
  auto list = [](const std::vector<std::optional<double>>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + (v[i] ? Fmt(*v[i], 5) : std::string("none"));
    return s;
  };
  {
    const auto conv = times(0, true);
    const auto fine = times(0, false);
    bool all_T = !conv.empty();
    for (const auto& c : conv) all_T = all_T && c && *c == g.T;
    bool fine_within = true;
    for (const auto& c : fine) fine_within = fine_within && c && *c <= g.T;
    res.judgements.push_back({"prescribed_time_independent",
                              "the prescribed-time law converges at t0+T from every start", all_T && fine_within, g.T,
                              "exact convergence times " + list(conv) + " (T = " + Fmt(g.T) +
                                  "); times to ||delta|| <= " + Fmt(res.fine_level) + ": " + list(fine) +
                                  ", all <= T: " + (fine_within ? "yes" : "NO")});
  }
  {
    const auto fine = times(1, false);
    double spread = 0;
    const bool inc = increasing(fine, &spread);
    res.judgements.push_back(
        {"exponential_time_grows", "the exponential law's time to ||delta|| <= eps grows with ||delta(t0)||",
         res.starts.size() >= 2 ? std::optional<bool>(inc && spread > 0) : std::nullopt, spread,
         "times to " + Fmt(res.fine_level) + " by increasing ||delta(t0)||: " + list(fine) + " (never exactly 0)"});
  }
  {
    const auto conv = times(2, true);
    double spread = 0;
    const bool inc = increasing(conv, &spread);
    res.judgements.push_back({"finite_time_grows", "the finite-time law's settling time grows with ||delta(t0)||",
                              res.starts.size() >= 2 ? std::optional<bool>(inc && spread > 0) : std::nullopt, spread,
                              "settling times by increasing ||delta(t0)||: " + list(conv)});
  }
  return res;
}

namespace {
std::string TimeOr(const std::optional<double>& t) { return t ? Fmt(*t, 5) : std::string("-"); }
std::string YesNo(const std::optional<bool>& b) { return b ? (*b ? "yes" : "NO") : "undecided"; }
}  // namespace

std::string CompareResult::FullReport() const {
  std::ostringstream os;
  os << "Comparison of the prescribed-time law with two baselines (simulation; figures are measurements)\n";
  if (!starts.empty())
    for (const LawRun& r : starts.front().runs) os << "  " << ToString(r.law) << ": " << r.form << "\n";
  os << "  tolerances: eps1 = " << Fmt(coarse_level) << ", eps2 = " << Fmt(fine_level)
     << " (absolute, multiples of ||r*|| = " << Fmt(r_star, 6) << "); T = " << Fmt(T) << "\n\n";
  char line[512];
  std::snprintf(line, sizeof line, "  %-12s %-10s %-16s %-11s %-11s %-11s %-11s %-5s\n", "start", "||delta0||", "law",
                "t(eps1)", "t(eps2)", "t(delta=0)", "peak ||u||", "C1");
  os << line;
  for (const CompareStart& cs : starts) {
    for (const LawRun& r : cs.runs) {
      std::snprintf(line, sizeof line, "  %-12s %-10s %-16s %-11s %-11s %-11s %-11s %-5s\n", cs.label.c_str(),
                    Fmt(cs.delta0, 4).c_str(), ToString(r.law), TimeOr(r.crossing_times[0]).c_str(),
                    TimeOr(r.crossing_times[1]).c_str(),
                    (r.convergence_time ? Fmt(*r.convergence_time, 5) : std::string("never")).c_str(),
                    Fmt(r.peak_input, 4).c_str(), YesNo(r.c1).c_str());
      os << line;
    }
  }
  for (const std::string& s : skipped) os << "  skipped " << s << "\n";
  os << "\n  Judgements (from simulation):\n";
  for (const Judgement& j : judgements)
    os << "    " << j.name << ": " << YesNo(j.holds) << "\n      " << j.evidence << "\n";
  if (!starts.empty()) {
    os << "\n  Smoothness evidence (first start):\n";
    for (const LawRun& r : starts.front().runs)
      os << "    " << ToString(r.law) << ": " << r.smoothness_evidence << "\n";
  }
  return os.str();
}

nlohmann::json CompareResult::ToJson() const {
  using contract::Measured;
  nlohmann::json j;
  j["judgements_from"] = "simulation: floating-point measurements and judgements, not certificates";
  j["r_star"] = Measured(r_star);
  j["tolerances"] = {coarse_level, fine_level};
  nlohmann::json js = nlohmann::json::array();
  for (const CompareStart& cs : starts) {
    nlohmann::json s;
    s["label"] = cs.label;
    s["delta0"] = Measured(cs.delta0);
    nlohmann::json laws = nlohmann::json::array();
    for (const LawRun& r : cs.runs) {
      nlohmann::json l;
      l["law"] = ToString(r.law);
      l["form"] = r.form;
      l["gain"] = r.gain;
      nlohmann::json ct = nlohmann::json::array();
      for (const auto& t : r.crossing_times) ct.push_back(Measured(t, "the tolerance was not reached"));
      l["time_to_tolerance"] = ct;
      l["convergence_time"] = Measured(r.convergence_time, r.convergence_note);
      l["convergence_note"] = r.convergence_note;
      l["peak_input"] = Measured(r.peak_input, "grows without bound");
      l["min_distance_measured"] = Measured(r.min_distance);
      l["nu_u"] = Measured(r.nu_u, "not measured: " + r.smoothness_evidence);
      l["nu_du"] = Measured(r.nu_du, "not measured: " + r.smoothness_evidence);
      l["input_bounded"] = contract::Judged(r.bounded);
      l["input_c1"] = contract::Judged(r.c1);
      l["smoothness_evidence"] = r.smoothness_evidence;
      l["delta_end"] = Measured(r.delta_end, "||delta|| overflowed");
      l["status"] = r.status;
      laws.push_back(l);
    }
    s["laws"] = laws;
    js.push_back(s);
  }
  j["starts"] = js;
  j["skipped"] = skipped;
  j["judgements"] = contract::JudgementsJson(judgements);
  return j;
}

}  // namespace bearing_cert::analysis
