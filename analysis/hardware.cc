#include "analysis/hardware.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlopt.hpp>

#include "lib/conditions.h"
#include "lib/design.h"
#include "lib/errors.h"
#include "lib/gain_schedule.h"
#include "lib/hardware.h"
#include "lib/internal/format.h"
#include "verify/certify.h"

namespace bearing_cert::analysis {
namespace {

using internal::Num;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Relative margin the search keeps on every requirement (in ln), so that the
/// gains rounded to 6 digits still meet them and the interval re-certification
/// (enclosures ~1e-9 wide) decides them.
constexpr double kMargin = 1e-3;

enum Req { kGain, kPeak, kSampled, kFinal, kNoise, kNumReq };

/// The requirements in floating point: ln(lhs/limit) ≤ 0 each (ln(2/(bhK)) for
/// the gain condition (9)/(20), i.e. β̄ > 2/h). The same formulas as the
/// certificate (lib/conditions.h, lib/hardware.h), in double.
struct Model {
  DesignResult design;  ///< the design at placeholder gains (K, the scalars, λ_w)
  ConditionScalars<double> cs{};
  double K = 0;  ///< K1 or K2 (gain-independent rate constant)
  double gamma = 0, Phi = 0, deg = 0, lambda_bar = 0, c = 1, dt = 0, q_limit = 2, limit = 0, eta = 0, tol = 0, T = 0;
  std::array<const char*, kNumReq> names{};

  /// The model with every length multiplied by L (docs/theory.md §7).
  Model Scaled(double L, bool tol_scales) const {
    Model m = *this;
    m.K /= L;
    m.cs.delta0 *= L;
    m.lambda_bar /= L;
    if (tol_scales) m.tol *= L;
    return m;
  }

  double PeakCommand(const Gains& g) const {
    const Schedule sch(g);
    const double kmax = sch.max_gain<double>();
    const double any = c * kmax * deg;
    const auto sup = PeakProfileSup(GainScalarsOf<double>(g), g.a * K, g.b * K);
    if (!sup || !std::isfinite(*sup)) return any;
    return std::min(any, c * (Phi * *sup + kmax * deg * eta));
  }

  std::array<double, kNumReq> G(const Gains& g) const {
    std::array<double, kNumReq> r{};
    const double kmax = Schedule(g).max_gain<double>();
    r[kGain] = std::log(2.0 / (g.b * g.h * K));
    r[kPeak] = std::log(PeakCommand(g) / limit);
    r[kSampled] = std::log(dt * kmax * lambda_bar / q_limit);
    const double sT = g.h * std::log(*g.T_bar / (*g.T_bar - g.T));
    r[kFinal] = cs.delta0 > 0 ? std::log(cs.delta0) - g.b * K * sT - g.a * K * g.T - std::log(tol) : -kInf;
    r[kNoise] = eta > 0 ? std::log(c * kmax * deg * eta / limit) : -kInf;
    return r;
  }
};

struct Bounds {
  std::array<double, 4> lo{}, hi{};
};

Gains FromX(const double* x, double T) {
  Gains g;
  g.a = std::exp(x[0]);
  g.b = std::exp(x[1]);
  g.h = std::exp(x[2]);
  g.T = T;
  g.T_bar = T + std::exp(x[3]);
  return g;
}

struct SearchState {
  const Model* model = nullptr;
  std::array<bool, kNumReq> active{};
  int evaluations = 0;
};

struct MinimaxConstraint {
  SearchState* s;
  int j;
};

double MinimaxObjective(unsigned /*n*/, const double* x, double* /*grad*/, void* /*data*/) { return x[4]; }

double MinimaxConstraintFn(unsigned /*n*/, const double* x, double* /*grad*/, void* data) {
  auto* c = static_cast<MinimaxConstraint*>(data);
  ++c->s->evaluations;
  const double v = c->s->model->G(FromX(x, c->s->model->T))[c->j] + kMargin - x[4];
  return std::isfinite(v) ? v : 1e300;
}

double PeakObjective(unsigned /*n*/, const double* x, double* /*grad*/, void* data) {
  auto* s = static_cast<SearchState*>(data);
  ++s->evaluations;
  const double v = std::log(s->model->PeakCommand(FromX(x, s->model->T)));
  return std::isfinite(v) ? v : 1e300;
}

double ConstraintFn(unsigned /*n*/, const double* x, double* /*grad*/, void* data) {
  auto* c = static_cast<MinimaxConstraint*>(data);
  ++c->s->evaluations;
  const double v = c->s->model->G(FromX(x, c->s->model->T))[c->j] + kMargin;
  return std::isfinite(v) ? v : 1e300;
}

double WorstViolation(const Model& m, const std::array<bool, kNumReq>& active, const Gains& g) {
  const auto r = m.G(g);
  double worst = -kInf;
  for (int j = 0; j < kNumReq; ++j)
    if (active[j]) worst = std::max(worst, std::isfinite(r[j]) || r[j] > 0 ? r[j] : -kInf);
  return std::isnan(worst) ? kInf : worst;
}

/// The point that minimises the worst ln-ratio over the active requirements
/// (feasible iff ≤ 0), from a few deterministic starts.
struct SearchResult {
  std::array<double, 4> x{};
  double worst = kInf;
  int evaluations = 0;
};

SearchResult Minimax(const Model& m, const std::array<bool, kNumReq>& active, const Bounds& b) {
  SearchState st{&m, active, 0};
  std::array<MinimaxConstraint, kNumReq> cons{};
  SearchResult best;
  const double b_need = std::log(4.0 / (m.K * 2.0));  // twice b_min at h = 2
  const std::array<std::array<double, 4>, 3> starts{{{std::log(0.2), b_need, std::log(2.0), std::log(0.1 * m.T)},
                                                     {std::log(0.05), b_need, std::log(4.0), std::log(m.T)},
                                                     {std::log(0.5), b_need, std::log(1.0), std::log(0.01 * m.T)}}};
  for (const auto& s0 : starts) {
    nlopt::opt opt(nlopt::LN_COBYLA, 5);
    std::vector<double> lo(b.lo.begin(), b.lo.end()), hi(b.hi.begin(), b.hi.end());
    lo.push_back(-1e3);
    hi.push_back(1e3);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(MinimaxObjective, nullptr);
    for (int j = 0; j < kNumReq; ++j) {
      cons[j] = {&st, j};
      if (active[j]) opt.add_inequality_constraint(MinimaxConstraintFn, &cons[j], 1e-9);
    }
    opt.set_xtol_rel(1e-10);
    opt.set_maxeval(3000);
    std::vector<double> x(5);
    for (int k = 0; k < 4; ++k) x[k] = std::min(std::max(s0[k], b.lo[k]), b.hi[k]);
    x[4] = WorstViolation(m, active, FromX(x.data(), m.T)) + kMargin + 1;
    if (!std::isfinite(x[4])) x[4] = 1e3;
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {  // roundoff or a forced stop: keep the point reached
    }
    const double w = WorstViolation(m, active, FromX(x.data(), m.T));
    if (w < best.worst) {
      best.worst = w;
      std::copy(x.begin(), x.begin() + 4, best.x.begin());
    }
  }
  best.evaluations = st.evaluations;
  return best;
}

/// Minimises the certified peak command subject to the active requirements, from a feasible start.
SearchResult MinimisePeak(const Model& m, const std::array<bool, kNumReq>& active, const Bounds& b,
                          const std::array<double, 4>& start) {
  SearchState st{&m, active, 0};
  std::array<MinimaxConstraint, kNumReq> cons{};
  nlopt::opt opt(nlopt::LN_COBYLA, 4);
  opt.set_lower_bounds(std::vector<double>(b.lo.begin(), b.lo.end()));
  opt.set_upper_bounds(std::vector<double>(b.hi.begin(), b.hi.end()));
  opt.set_min_objective(PeakObjective, &st);
  for (int j = 0; j < kNumReq; ++j) {
    cons[j] = {&st, j};
    if (active[j]) opt.add_inequality_constraint(ConstraintFn, &cons[j], 1e-9);
  }
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(4000);
  std::vector<double> x(start.begin(), start.end());
  double f = 0;
  try {
    opt.optimize(x, f);
  } catch (const std::exception&) {
  }
  SearchResult r;
  r.evaluations = st.evaluations;
  const Gains g = FromX(x.data(), m.T);
  // COBYLA may end marginally outside; keep the feasible start then.
  const double w = WorstViolation(m, active, g);
  if (w + kMargin / 2 <= 0 && m.PeakCommand(g) <= m.PeakCommand(FromX(start.data(), m.T))) {
    std::copy(x.begin(), x.end(), r.x.begin());
    r.worst = w;
  } else {
    r.x = start;
    r.worst = WorstViolation(m, active, FromX(start.data(), m.T));
  }
  return r;
}

double RoundSignificant(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return std::strtod(buf, nullptr);
}

Gains Rounded(const Gains& g) {
  Gains r = g;
  r.a = RoundSignificant(g.a, 6);
  r.b = RoundSignificant(g.b, 6);
  r.h = RoundSignificant(g.h, 6);
  r.T_bar = RoundSignificant(*g.T_bar, 9);
  if (!(*r.T_bar > r.T)) r.T_bar = g.T_bar;
  return r;
}

/// The search box; T̄ − T defaults to [1e-4 T, 10 T] for the model's T (the
/// profile's bounds on T_bar are absolute and only apply at the profile's T).
Bounds SearchBounds(const RobotProfile& p, double T) {
  Bounds b;
  auto set = [&](int k, const std::optional<GainRange>& r, double lo, double hi) {
    b.lo[k] = std::log(r ? r->lo : lo);
    b.hi[k] = std::log(r ? r->hi : hi);
  };
  set(0, p.a_bounds, 1e-4, 1e2);
  set(1, p.b_bounds, 1e-4, 1e7);
  set(2, p.h_bounds, 0.5, 20);
  const bool given = p.T_bar_bounds && T == p.T;
  const double lo = given ? std::max(p.T_bar_bounds->lo - T, 1e-6 * T) : 1e-4 * T;
  const double hi = given ? p.T_bar_bounds->hi - T : 10 * T;
  b.lo[3] = std::log(lo);
  b.hi[3] = std::log(std::max(hi, lo));
  return b;
}

bool Feasible(const Model& m, const RobotProfile& p) {
  std::array<bool, kNumReq> all{};
  all.fill(true);
  return Minimax(m, all, SearchBounds(p, m.T)).worst <= 0;
}

/// Smallest factor f in [1, fmax] (log bisection) with make(f) feasible; 0 when none.
template <typename Make>
double SmallestFeasibleFactor(Make make, const RobotProfile& b, double fmax) {
  if (!Feasible(make(fmax), b)) return 0;
  double lo = 1, hi = fmax;
  for (int it = 0; it < 40 && hi / lo > 1.0001; ++it) {
    const double mid = std::sqrt(lo * hi);
    (Feasible(make(mid), b) ? hi : lo) = mid;
  }
  return hi;
}

/// The floating-point model of the requirements for a formation (its p0 and
/// γ), from the design's formulas at placeholder gains: every scalar it keeps
/// is gain-independent.
Model BuildModel(const Formation& file, const SpectrumResult& spectrum, const RobotProfile& profile, double gamma) {
  Formation f = file;
  f.gains = GainSpec{1.0, 1.0, 1.0, profile.T, 2 * profile.T};
  Model m;
  m.design = ComputeDesign(f, spectrum);
  m.cs = m.design.scalars;
  m.K = m.design.K;
  m.gamma = gamma;
  m.Phi = PeakFactor(m.design.scalars, gamma);
  int deg = 0;
  m.lambda_bar = LambdaMaxUpperBound(file, &deg).upper();
  m.deg = deg;
  m.c = hardware::WheelFactor<double>(profile);
  m.dt = profile.sample_period();
  m.q_limit = hardware::SampledGainLimit<double>(profile.delay_samples());
  m.limit = profile.speed_limit();
  m.eta = profile.noise_bound;
  m.tol = profile.final_error ? *profile.final_error : 0.01 * m.design.scalars.s_star;
  m.T = profile.T;
  return m;
}

/// The fewest leaders (the file's, then followers promoted in index order,
/// each placed at its target) that make every requirement feasible; 0 when
/// none up to n − 1 (or when n is too large to try, > 200 agents).
int LeadersNeeded(const Formation& file, const RobotProfile& profile, double gamma, const SpectrumOptions& so) {
  if (file.n() > 200) return 0;
  Formation g = file;
  VecX start = RequireInitial(file);
  std::vector<int> leaders = file.leaders;
  for (int i = 0; i < file.n() && static_cast<int>(leaders.size()) < file.n() - 1; ++i) {
    if (std::find(leaders.begin(), leaders.end(), i) != leaders.end()) continue;
    leaders.push_back(i);
    std::sort(leaders.begin(), leaders.end());
    start.segment(i * file.d, file.d) = file.target.segment(i * file.d, file.d);
    if (leaders.size() < 2) continue;
    g.leaders = leaders;
    g.initial = start;
    const Model m = BuildModel(g, ComputeSpectrum(g, so), profile, gamma);
    if (m.K > 0 && std::isfinite(m.K) && Feasible(m, profile)) return static_cast<int>(leaders.size());
  }
  return 0;
}

}  // namespace

void HardwareOptions::Validate() const {
  if (validate) validation.Validate();
  if (fixed) ValidateGains(GainSpec{fixed->a, fixed->b, fixed->h, fixed->T, fixed->T_bar}, std::nullopt);
}

int HardwareResult::ExitCode() const { return falsified ? 1 : certificate.ExitCode(); }

HardwareResult RunHardware(const Problem& problem, const RobotProfile& profile, const HardwareOptions& o) {
  o.Validate();
  const Formation& file = problem.formation();
  if (profile.unicycle() && file.d != 2)
    throw InputError(problem.source.path + ": model \"unicycle\" (profile) needs a planar formation: dimension is " +
                     std::to_string(file.d));
  const VecX& p0 = RequireInitial(file);
  const double gamma = RequireGamma(file);
  auto progress = [&](const std::string& what) {
    if (o.progress) o.progress(what);
  };

  HardwareResult res;
  res.gamma = gamma;
  progress("spectrum of B*");
  const SpectrumResult spectrum = ComputeSpectrum(file, o.spectrum);

  // The gain-independent scalars, from the design's formulas at placeholder gains.
  const Model m = BuildModel(file, spectrum, profile, gamma);
  const DesignResult& design = m.design;
  (void)p0;

  std::array<bool, kNumReq> all{};
  all.fill(true);
  const char* peak_name = profile.unicycle() ? "peak_wheel_speed" : "peak_speed";
  const char* gain_name = file.leader_follower() ? "gain_20" : "gain_9";
  const std::array<const char*, kNumReq> names{gain_name, peak_name, "sampled_data", "final_error", "noise_at_target"};

  Gains chosen;
  if (o.fixed) {
    chosen = *o.fixed;
    chosen.T = profile.T;
    res.searched = false;
    res.feasible = WorstViolation(m, all, chosen) <= 0;
  } else {
    progress("gain search (NLopt COBYLA)");
    res.searched = true;
    res.algorithm =
        "NLopt LN_COBYLA on x = (ln a, ln b, ln h, ln(T_bar - T)): minimax of the requirements' ln-ratios from 3 "
        "fixed starts, then minimise the peak command subject to every requirement (margin 1e-3 in ln), gains "
        "rounded to 6 significant digits and re-certified in interval arithmetic";
    if (!(m.K > 0) || !std::isfinite(m.K))
      throw InputError(problem.source.path + ": the rate constant K of the theorem is not positive (" + Num(m.K) +
                       "): no gain can meet the requirements (is the target rigid, and for a leaderless file is "
                       "theta(t0) != 0?)");
    const Bounds b = SearchBounds(profile, profile.T);
    SearchResult full = Minimax(m, all, b);
    res.evaluations += full.evaluations;
    res.feasible = full.worst <= 0;
    SearchResult offered = full;
    std::array<bool, kNumReq> active = all;
    if (res.feasible) {
      offered = MinimisePeak(m, all, b, full.x);
      res.evaluations += offered.evaluations;
    } else {
      // Relax the theorem's sufficient gain condition first, then whatever still fails.
      active[kGain] = false;
      SearchResult physical = Minimax(m, active, b);
      res.evaluations += physical.evaluations;
      res.relaxed.push_back(names[kGain]);
      if (physical.worst <= 0) {
        offered = MinimisePeak(m, active, b, physical.x);
        res.evaluations += offered.evaluations;
      } else {
        offered = physical;
        const auto r = m.G(FromX(physical.x.data(), m.T));
        for (int j = 1; j < kNumReq; ++j)
          if (r[j] > 0) res.relaxed.push_back(names[j]);
      }
      const auto r = m.G(FromX(offered.x.data(), m.T));
      for (int j = 0; j < kNumReq; ++j)
        if (r[j] + kMargin > 0) res.shortfalls.push_back({names[j], std::exp(r[j])});
      progress("what would make it feasible");
      auto add_fix = [&](const std::string& param, double current, double factor, bool larger,
                         const std::string& unit) {
        FeasibilityFix fx;
        fx.parameter = param;
        fx.current = current;
        fx.found = factor > 0;
        fx.needed = fx.found ? (larger ? current * factor : current / factor) : (larger ? kInf : 0);
        fx.text = fx.found ? param + " = " + Num(RoundSignificant(fx.needed, 4)) + unit + " (now " + Num(current) +
                                 unit + ") would make every requirement feasible"
                           : "no " + param + " in the searched range makes every requirement feasible";
        res.fixes.push_back(fx);
      };
      add_fix("T", profile.T,
              SmallestFeasibleFactor(
                  [&](double k) {
                    Model mk = m;
                    mk.T = m.T * k;
                    return mk;
                  },
                  profile, 1e4),
              true, " s");
      add_fix(profile.unicycle() ? "max_wheel_speed" : "max_speed", m.limit,
              SmallestFeasibleFactor(
                  [&](double k) {
                    Model mk = m;
                    mk.limit = m.limit * k;
                    return mk;
                  },
                  profile, 1e8),
              true, " m/s");
      add_fix("control_rate", profile.control_rate,
              SmallestFeasibleFactor(
                  [&](double k) {
                    Model mk = m;
                    mk.dt = m.dt / k;  // same latency in seconds: D grows with the rate
                    mk.q_limit = hardware::SampledGainLimit<double>(
                        static_cast<int>(std::ceil(profile.latency * profile.control_rate * k - 1e-9)));
                    return mk;
                  },
                  profile, 1e4),
              true, " Hz");
      {
        const int now = static_cast<int>(file.leaders.size());
        const int need = LeadersNeeded(file, profile, gamma, o.spectrum);
        FeasibilityFix fx;
        fx.parameter = "leaders";
        fx.current = now;
        fx.found = need > 0;
        fx.needed = fx.found ? need : kInf;
        fx.text = fx.found ? std::to_string(need) + " leaders (now " + std::to_string(now) +
                                 "; agents promoted in index order, each held at its target) would make every "
                                 "requirement feasible"
                           : "no number of leaders (agents promoted in index order, held at their targets) makes "
                             "every requirement feasible";
        res.fixes.push_back(fx);
      }
      add_fix("formation_scale", 1.0,
              SmallestFeasibleFactor([&](double k) { return m.Scaled(1.0 / k, !profile.final_error); }, profile, 1e6),
              false, "x");
    }
    chosen = Rounded(FromX(offered.x.data(), m.T));
  }
  res.gains = chosen;
  res.b_sharp_bounded = BSharp(0, chosen.h, design.scalars.lambda_w);
  res.b_sharp_c1 = BSharp(1, chosen.h, design.scalars.lambda_w);

  // Re-certify the offered gains, exactly as `certify` would.
  progress("certificate of the gains (interval arithmetic)");
  Formation fg = file;
  fg.gains = GainSpec{chosen.a, chosen.b, chosen.h, chosen.T, chosen.T_bar};
  ValidateGains(fg.gains, fg.gamma);
  CertifyOptions co;
  CertifyResult cert = Certify(fg, spectrum, co);
  res.certificate = CertifyHardware(fg, chosen, gamma, profile, std::move(cert));

  if (o.validate) {
    progress("validation on simulated robots");
    ValidationBounds vb;
    vb.final_error_tolerance = res.certificate.bounds.final_error_tolerance;
    vb.gamma = gamma;
    vb.command_bound_any_state = res.certificate.bounds.command_any_state.upper();
    const HardwareRequirement* peak = res.certificate.Find(peak_name);
    vb.command_bound_model = peak ? peak->lhs.upper() : kInf;
    res.validation = ValidateHardware(fg, chosen, profile, vb, o.validation);
    // A run above the bound the peak requirement certified falsifies it.
    res.falsified = res.validation->exceed_any_state_bound > 0 || res.validation->exceed_model_bound > 0;
  }
  return res;
}

}  // namespace bearing_cert::analysis
