#include "analysis/hardware.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <limits>

#include <nlopt.hpp>

#include "lib/conditions.h"
#include "lib/design.h"
#include "lib/errors.h"
#include "lib/geometry.h"
#include "lib/gain_schedule.h"
#include "lib/hardware.h"
#include "lib/internal/format.h"
#include "analysis/simulate.h"
#include "verify/certify.h"
#include "verify/trajectory.h"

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

  /// The requirements the search must meet: all but those that hold for
  /// every gain (G = −inf): no bearing error (η = 0) for the noise, a start at
  /// the target (‖δ(t0)‖ = 0) for the final error.
  std::array<bool, kNumReq> Active() const {
    std::array<bool, kNumReq> a{};
    a.fill(true);
    a[kNoise] = eta > 0;
    a[kFinal] = cs.delta0 > 0;
    return a;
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

/// The ln-ratios of the requirements at some gains: the condition model
/// (Model::G) or the trajectory route's simulation model (TubeModel::G).
using Ratios = std::function<std::array<double, kNumReq>(const Gains&)>;

/// A point the search evaluated: x, the worst active ln-ratio and every ratio.
struct Visit {
  std::array<double, 4> x{};
  double worst = 0;
  std::array<double, kNumReq> ratios{};
};

struct SearchState {
  const Model* model = nullptr;
  std::array<bool, kNumReq> active{};
  int evaluations = 0;
  Ratios ratios;  ///< empty: model->G
  /// The last point's ratios: NLopt asks every constraint at one point in turn.
  std::array<double, 4> last_x{};
  std::array<double, kNumReq> last{};
  bool has_last = false;
  /// Every point evaluated (a simulation each on the trajectory route).
  std::vector<Visit>* visited = nullptr;

  std::array<double, kNumReq> At(const double* x) {
    std::array<double, 4> key{x[0], x[1], x[2], x[3]};
    if (has_last && key == last_x) return last;
    const Gains g = FromX(x, model->T);
    last = ratios ? ratios(g) : model->G(g);
    last_x = key;
    has_last = true;
    if (visited) {
      double worst = -kInf;
      for (int j = 0; j < kNumReq; ++j)
        if (active[j]) worst = std::max(worst, std::isnan(last[j]) ? kInf : last[j]);
      visited->push_back({key, worst, last});
    }
    return last;
  }
};

struct MinimaxConstraint {
  SearchState* s;
  int j;
};

/// A constraint value for NLopt: a requirement that holds for every gain
/// (ln 0 = −inf) is met by far; NaN or +inf is violated by far.
double ConstraintValue(double v) {
  if (v == -kInf) return -1e3;
  return std::isfinite(v) ? v : 1e300;
}

double MinimaxObjective(unsigned /*n*/, const double* x, double* /*grad*/, void* /*data*/) { return x[4]; }

double MinimaxConstraintFn(unsigned /*n*/, const double* x, double* /*grad*/, void* data) {
  auto* c = static_cast<MinimaxConstraint*>(data);
  ++c->s->evaluations;
  return ConstraintValue(c->s->At(x)[c->j] + kMargin - x[4]);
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
  return ConstraintValue(c->s->At(x)[c->j] + kMargin);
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

/// Minimax from the given starts on `ratios` (empty: the condition model),
/// each start limited to `maxeval` evaluations.
SearchResult MinimaxFrom(const Model& m, const std::array<bool, kNumReq>& active, const Bounds& b,
                         const std::vector<std::array<double, 4>>& starts, int maxeval, const Ratios& ratios = {},
                         std::vector<Visit>* visited = nullptr) {
  SearchState st;
  st.model = &m;
  st.active = active;
  st.ratios = ratios;
  st.visited = visited;
  std::array<MinimaxConstraint, kNumReq> cons{};
  SearchResult best;
  auto worst_at = [&](const double* x) {
    const auto r = st.At(x);
    double worst = -kInf;
    for (int j = 0; j < kNumReq; ++j)
      if (active[j]) worst = std::max(worst, std::isfinite(r[j]) || r[j] > 0 ? r[j] : -kInf);
    return std::isnan(worst) ? kInf : worst;
  };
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
    opt.set_maxeval(maxeval);
    std::vector<double> x(5);
    for (int k = 0; k < 4; ++k) x[k] = std::min(std::max(s0[k], b.lo[k]), b.hi[k]);
    x[4] = worst_at(x.data()) + kMargin + 1;
    if (!std::isfinite(x[4])) x[4] = 1e3;
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception&) {  // roundoff or a forced stop: keep the point reached
    }
    const double w = worst_at(x.data());
    if (w < best.worst) {
      best.worst = w;
      std::copy(x.begin(), x.begin() + 4, best.x.begin());
    }
  }
  best.evaluations = st.evaluations;
  return best;
}

/// The condition model's three fixed starts.
std::vector<std::array<double, 4>> FixedStarts(const Model& m) {
  const double b_need = std::log(4.0 / (m.K * 2.0));  // twice b_min at h = 2
  return {{std::log(0.2), b_need, std::log(2.0), std::log(0.1 * m.T)},
          {std::log(0.05), b_need, std::log(4.0), std::log(m.T)},
          {std::log(0.5), b_need, std::log(1.0), std::log(0.01 * m.T)}};
}

SearchResult Minimax(const Model& m, const std::array<bool, kNumReq>& active, const Bounds& b) {
  return MinimaxFrom(m, active, b, FixedStarts(m), 3000);
}

/// Minimises the certified peak command subject to the active requirements, from a feasible start.
SearchResult MinimisePeak(const Model& m, const std::array<bool, kNumReq>& active, const Bounds& b,
                          const std::array<double, 4>& start) {
  SearchState st;
  st.model = &m;
  st.active = active;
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

bool Feasible(const Model& m, const RobotProfile& p) { return Minimax(m, m.Active(), SearchBounds(p, m.T)).worst <= 0; }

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

/// SmallestFeasibleFactor for the model with change(model, factor) applied.
template <typename Change>
double FeasibleFactor(const Model& m, const RobotProfile& p, double fmax, Change change) {
  return SmallestFeasibleFactor(
      [&](double k) {
        Model mk = m;
        change(mk, k);
        return mk;
      },
      p, fmax);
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
  m.names = {file.leader_follower() ? "gain_20" : "gain_9", profile.unicycle() ? "peak_wheel_speed" : "peak_speed",
             "sampled_data", "final_error", "noise_at_target"};
  return m;
}

/// A formation, its spectrum and the search's model, for the target the
/// certificate is about: p* with leaders, p*' = centroid(p0) + (s0/s*)(p* −
/// centroid(p*)) leaderless (in double here: the model and the validation
/// are estimates; the certificate encloses p*', verify/certify.h).
struct Prepared {
  Formation model_file;     ///< the file, with the target p*' (double) when leaderless
  SpectrumResult spectrum;  ///< of the file's p* (the certificate's estimate)
  Model model;
};

Prepared Prepare(const Formation& file, const RobotProfile& profile, double gamma, const SpectrumOptions& so,
                 const SpectrumResult* spectrum) {
  Prepared pr;
  pr.spectrum = spectrum ? *spectrum : ComputeSpectrum(file, so);
  pr.model_file = file;
  if (!file.leader_follower())
    pr.model_file.target = RetargetedTarget<double>(file.d, file.target, RequireInitial(file));
  const bool moved = pr.model_file.target != file.target;
  pr.model = BuildModel(pr.model_file, moved ? ComputeSpectrum(pr.model_file, so) : pr.spectrum, profile, gamma);
  return pr;
}

/// The search's offer: the gains (rounded) and what it found about feasibility.
struct Offer {
  Gains gains;
  bool feasible = false;
  std::vector<std::string> relaxed;
  std::vector<SearchShortfall> shortfalls;
  int evaluations = 0;
};

Offer SearchGains(const Model& m, const RobotProfile& profile) {
  Offer o;
  const std::array<bool, kNumReq> all = m.Active();
  const Bounds b = SearchBounds(profile, m.T);
  const SearchResult full = Minimax(m, all, b);
  o.evaluations += full.evaluations;
  o.feasible = full.worst <= 0;
  SearchResult offered = full;
  if (o.feasible) {
    offered = MinimisePeak(m, all, b, full.x);
    o.evaluations += offered.evaluations;
  } else {
    // Relax the theorem's sufficient gain condition first, then whatever still fails.
    std::array<bool, kNumReq> active = all;
    active[kGain] = false;
    const SearchResult physical = Minimax(m, active, b);
    o.evaluations += physical.evaluations;
    o.relaxed.push_back(m.names[kGain]);
    if (physical.worst <= 0) {
      offered = MinimisePeak(m, active, b, physical.x);
      o.evaluations += offered.evaluations;
    } else {
      offered = physical;
      const auto r = m.G(FromX(physical.x.data(), m.T));
      for (int j = 1; j < kNumReq; ++j)
        if (active[j] && r[j] > 0) o.relaxed.push_back(m.names[j]);
    }
    const auto r = m.G(FromX(offered.x.data(), m.T));
    for (int j = 0; j < kNumReq; ++j)
      if (all[j] && r[j] + kMargin > 0) o.shortfalls.push_back({m.names[j], std::exp(r[j])});
  }
  o.gains = Rounded(FromX(offered.x.data(), m.T));
  return o;
}

/// The certificate of the gains, exactly as `certify` computes it (leaderless:
/// for p*', `certify --retarget`), plus the deployment's requirements.
/// With `tube`, the trajectory certificate decides collision, peak and final
/// error too (for the same gains, γ and start; leaderless it converges to p*'
/// by itself, so it gets the certificate without --retarget).
HardwareCertificate CertifyGains(const Formation& file, const SpectrumResult& spectrum, const RobotProfile& profile,
                                 double gamma, const Gains& g, bool tube = false) {
  Formation fg = file;
  fg.gains = GainSpec{g.a, g.b, g.h, g.T, g.T_bar};
  fg.gamma = gamma;
  ValidateGains(fg.gains, fg.gamma);
  CertifyOptions co;
  co.retarget = !file.leader_follower();
  CertifyResult cert = Certify(fg, spectrum, co);
  std::optional<TrajectoryCertificate> tc;
  if (tube) {
    TrajectoryOptions to;
    to.record = false;
    tc = ProveTrajectory(fg, co.retarget ? Certify(fg, spectrum, {}) : cert, to);
  }
  return CertifyHardware(fg, g, gamma, profile, std::move(cert), std::move(tc));
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

/// The trajectory route's floating-point model: the exact closed loop
/// simulated (analysis/simulate.h) gives the peak of max_i ‖u_i‖, ‖δ(t0+T)‖
/// and the minimum distance, the quantities the tube certifies; sampled data
/// and noise as Model::G. Slot kGain holds collision, ln(γ / min distance):
/// the gain condition is a premise of the condition route only.
struct TubeModel {
  const Model* m = nullptr;
  const Formation* file = nullptr;  ///< Prepared::model_file (p*' when leaderless)
  const SpectrumResult* spectrum = nullptr;
  int* simulations = nullptr;

  std::array<double, kNumReq> G(const Gains& g) const {
    std::array<double, kNumReq> r = m->G(g);
    // Far outside the closed-form requirements (sampled data, noise: the peak
    // is at least the noise term), a point is infeasible whatever the
    // simulation says, and its huge gains make the integration stiff: skip it.
    const double analytic = std::max(r[kSampled], r[kNoise]);
    if (analytic > 1) {
      r[kGain] = r[kPeak] = r[kFinal] = analytic;
      return r;
    }
    Formation f = *file;
    f.gains = GainSpec{g.a, g.b, g.h, g.T, g.T_bar};
    SimulateOptions so;
    so.post_time = 0;
    so.rtol = 1e-8;
    so.grid = 400;
    so.max_steps = 20000;  // a bounded cost; a stopped simulation counts as failed
    ++*simulations;
    SimulationResult sr;
    try {
      sr = Simulate(f, *spectrum, so);
    } catch (const InputError&) {
      sr.status = SimulationStatus::kFailed;
    }
    if (sr.status != SimulationStatus::kOk) {
      r[kGain] = r[kPeak] = r[kFinal] = kInf;
      return r;
    }
    double peak = 0;
    for (const TrajectoryRow& row : sr.rows)
      if (row.phase == "s")
        for (double u : row.u_agent) peak = std::max(peak, u);
    r[kGain] = std::log(m->gamma / sr.min_distance);
    r[kPeak] = std::log(m->c * (peak + Schedule(g).max_gain<double>() * m->deg * m->eta) / m->limit);
    if (m->cs.delta0 > 0) r[kFinal] = std::log(sr.delta_final / m->tol);
    return r;
  }
};

/// The trajectory route's search: a minimax of the simulation model's
/// ln-ratios (COBYLA, `maxeval` simulations per start) from the hint and one
/// fixed start of a nearly constant gain; up to `count` distinct points
/// visited, rounded: the best, then the feasible ones with the most
/// final-error and peak margin (only the best when none is feasible).
struct TubeSearch {
  std::vector<std::pair<Gains, double>> candidates;  ///< gains and worst ln-ratio, best first
  bool feasible = false;
  std::vector<SearchShortfall> shortfalls;  ///< at the best point (estimates)
};

TubeSearch SearchGainsTube(const Model& m, const Formation& model_file, const SpectrumResult& spectrum,
                           const RobotProfile& profile, const std::optional<Gains>& hint, int maxeval, int count,
                           int* simulations) {
  const TubeModel tm{&m, &model_file, &spectrum, simulations};
  const Ratios ratios = [&tm](const Gains& g) { return tm.G(g); };
  const std::array<bool, kNumReq> active = m.Active();
  const Bounds b = SearchBounds(profile, m.T);
  std::vector<std::array<double, 4>> starts;
  if (hint)
    starts.push_back({std::log(hint->a), std::log(hint->b), std::log(hint->h), std::log(*hint->T_bar - hint->T)});
  starts.push_back({std::log(0.5 / std::max(m.lambda_bar, 1e-300) / m.T * 10), std::log(1e-3), 0.0, std::log(m.T)});
  std::vector<Visit> visited;
  MinimaxFrom(m, active, b, starts, maxeval, ratios, &visited);
  std::stable_sort(visited.begin(), visited.end(), [](const Visit& x, const Visit& y) { return x.worst < y.worst; });
  TubeSearch ts;
  ts.feasible = !visited.empty() && visited.front().worst + kMargin <= 0 && std::isfinite(visited.front().worst);
  auto distinct = [&ts](const Gains& g) {
    for (const auto& [c, w] : ts.candidates)
      if (std::abs(std::log(c.a / g.a)) <= 1e-2 && std::abs(std::log(c.b / g.b)) <= 1e-2 &&
          std::abs(std::log(c.h / g.h)) <= 1e-2 && std::abs(std::log((*c.T_bar - c.T) / (*g.T_bar - g.T))) <= 1e-2)
        return false;
    return true;
  };
  if (!visited.empty() && std::isfinite(visited.front().worst)) {
    ts.candidates.push_back({Rounded(FromX(visited.front().x.data(), m.T)), visited.front().worst});
    // Then, among the feasible points, the one with the most final-error
    // margin, the one with the most peak margin, then the next best (bearing
    // noise eats into the final error and the peak first).
    for (int k = 0; ts.feasible && static_cast<int>(ts.candidates.size()) < count && k < 3; ++k) {
      const int key = k == 0 ? kFinal : k == 1 ? kPeak : -1;
      const Visit* pick = nullptr;
      for (const Visit& v : visited) {
        if (v.worst + kMargin > 0) break;
        if (!distinct(Rounded(FromX(v.x.data(), m.T)))) continue;
        if (key < 0) {
          pick = &v;
          break;
        }
        if (!pick || v.ratios[key] < pick->ratios[key]) pick = &v;
      }
      if (pick) ts.candidates.push_back({Rounded(FromX(pick->x.data(), m.T)), pick->worst});
    }
    const auto& r = visited.front().ratios;
    const std::array<const char*, kNumReq> names{"collision", m.names[kPeak], m.names[kSampled], m.names[kFinal],
                                                 m.names[kNoise]};
    for (int j = 0; j < kNumReq; ++j)
      if (active[j] && r[j] + kMargin > 0) ts.shortfalls.push_back({names[j], std::exp(r[j])});
  }
  return ts;
}

/// A fresh search and certificate for (file, profile), as `hardware` would
/// run them: the gains when every requirement is certified.
/// Every requirement the trajectory certificate decides (collision, peak,
/// final error) is verified by it, and the tube reached its end.
bool Reverified(const HardwareCertificate& hc) {
  if (!hc.trajectory || !hc.trajectory->completed) return false;
  int proved = 0;
  for (const HardwareRequirement& q : hc.requirements)
    if (q.trajectory) {
      if (q.trajectory->verdict != Verdict::kVerified) return false;
      ++proved;
    }
  return proved == 3;
}

/// The route a verified certificate rests on: the trajectory certificate when
/// some requirement needed it (or it made the hypotheses unneeded).
std::string RouteOf(const HardwareCertificate& hc) {
  for (const HardwareRequirement& q : hc.requirements)
    if (q.route == kRouteTrajectory || !q.needed) return kRouteTrajectory;
  return kRouteCondition;
}

/// The validation of `gains` (analysis/hardware_validation.h) against the
/// bounds the certificate `hc` used.
ValidationResult ValidateGains(const Prepared& pr, const RobotProfile& profile, double gamma, const Gains& gains,
                               const HardwareCertificate& hc, const ValidationOptions& options) {
  ValidationBounds vb;
  vb.final_error_tolerance = hc.bounds.final_error_tolerance;
  vb.gamma = gamma;
  vb.command_bound_any_state = hc.bounds.command_any_state.upper();
  // The bound the peak requirement's verdict rests on: the tube's when it proved it.
  const HardwareRequirement* peak = hc.Find(pr.model.names[kPeak]);
  vb.command_bound_model = !peak                             ? kInf
                           : peak->route == kRouteTrajectory ? peak->trajectory->lhs.upper()
                                                             : peak->lhs.upper();
  Formation fg = pr.model_file;  // the robots converge to p*' when leaderless
  fg.gains = GainSpec{gains.a, gains.b, gains.h, gains.T, gains.T_bar};
  return ValidateHardware(fg, gains, profile, vb, options);
}

/// The trajectory route for a prepared file: the simulation-based search,
/// the hardware certificate with the tube for each candidate (at most
/// `count`), and, with `validation`, the validation of every certified one;
/// the chosen candidate is the certified one with the highest validated
/// success (ties: the best estimate).
struct TubeChoice {
  TrajectoryRoute route;
  TubeSearch search;
  std::vector<HardwareCertificate> certificates;  ///< one per route.candidates
  std::vector<std::optional<ValidationResult>> validations;
  std::optional<size_t> chosen;
};

TubeChoice ChooseByTube(const Formation& file, const Prepared& pr, const RobotProfile& profile, double gamma,
                        const std::optional<Gains>& hint, int maxeval, int count, const ValidationOptions* validation) {
  TubeChoice tc;
  tc.route.ran = tc.route.searched = true;
  const auto t0 = std::chrono::steady_clock::now();
  tc.search =
      SearchGainsTube(pr.model, pr.model_file, pr.spectrum, profile, hint, maxeval, count, &tc.route.simulations);
  tc.route.search_seconds = Seconds(t0);
  tc.route.feasible = tc.search.feasible;
  for (const auto& [g, worst] : tc.search.candidates) {
    TubeCandidate c;
    c.gains = g;
    c.worst_ratio = worst;
    HardwareCertificate hc = CertifyGains(file, pr.spectrum, profile, gamma, g, true);
    c.tube_seconds = hc.trajectory ? hc.trajectory->seconds : 0;
    tc.route.tube_seconds += c.tube_seconds;
    c.verdict = hc.verdict;
    std::optional<ValidationResult> v;
    if (validation && hc.verdict == Verdict::kVerified) {
      const auto tv = std::chrono::steady_clock::now();
      v = ValidateGains(pr, profile, gamma, g, hc, *validation);
      tc.route.validation_seconds += Seconds(tv);
      c.success_rate = v->success_rate;
    }
    if (hc.verdict == Verdict::kVerified &&
        (!tc.chosen || c.success_rate.value_or(0) > tc.route.candidates[*tc.chosen].success_rate.value_or(0)))
      tc.chosen = tc.route.candidates.size();
    tc.route.candidates.push_back(c);
    tc.certificates.push_back(std::move(hc));
    tc.validations.push_back(std::move(v));
    if (tc.chosen && !validation) break;  // nothing to prefer it by: the best estimate certified
  }
  return tc;
}

/// Budgets of the trajectory route: the full run, and each fresh search of a fix.
constexpr int kTubeEvaluations = 250, kFixTubeEvaluations = 60;

/// A certified fix's gains: the route that proved them and whether the
/// trajectory certificate re-verifies them.
struct FixGains {
  Gains gains;
  std::string route;
  bool reverified = false;
};

/// A fresh search and certificate for (file, profile), as `hardware` would
/// run them without the validation (which, when on, may prefer another
/// certified candidate of the trajectory route): the gains when every
/// requirement is certified, by the condition route or, with `tube_search`,
/// by the trajectory route's search from the condition route's offer; with
/// `tube`, the gains are re-verified by the trajectory certificate.
std::optional<FixGains> CertifiedGains(const Formation& file, const RobotProfile& profile, double gamma,
                                       const SpectrumOptions& so, const SpectrumResult* spectrum, bool tube,
                                       bool tube_search, int candidates) {
  try {
    const Prepared pr = Prepare(file, profile, gamma, so, spectrum);
    if (!(pr.model.K > 0) || !std::isfinite(pr.model.K)) return std::nullopt;
    const Offer offer = SearchGains(pr.model, profile);
    HardwareCertificate hc = CertifyGains(file, pr.spectrum, profile, gamma, offer.gains, tube && offer.feasible);
    if (hc.verdict == Verdict::kVerified) {
      if (tube && !hc.trajectory) hc = CertifyGains(file, pr.spectrum, profile, gamma, offer.gains, true);
      return FixGains{offer.gains, RouteOf(hc), tube && Reverified(hc)};
    }
    if (!tube_search) return std::nullopt;
    const TubeChoice tc = ChooseByTube(file, pr, profile, gamma, offer.gains, kTubeEvaluations, candidates, nullptr);
    if (!tc.chosen) return std::nullopt;
    return FixGains{tc.route.candidates[*tc.chosen].gains, RouteOf(tc.certificates[*tc.chosen]),
                    Reverified(tc.certificates[*tc.chosen])};
  } catch (const InputError&) {  // a changed formation the certificate refuses as input
    return std::nullopt;
  }
}

/// The file with `count` leaders: its own, then agents promoted in index
/// order, each placed at its target.
Formation WithLeaders(const Formation& file, int count) {
  Formation g = file;
  VecX start = RequireInitial(file);
  std::vector<int> leaders = file.leaders;
  for (int i = 0; i < file.n() && static_cast<int>(leaders.size()) < count; ++i) {
    if (std::find(leaders.begin(), leaders.end(), i) != leaders.end()) continue;
    leaders.push_back(i);
    start.segment(i * file.d, file.d) = file.target.segment(i * file.d, file.d);
  }
  std::sort(leaders.begin(), leaders.end());
  g.leaders = leaders;
  g.initial = start;
  return g;
}

/// The fewest leaders (at least 2, at most n − 1) that make every requirement
/// feasible in floating point; 0 when none (or when n > 200: not tried).
int LeadersNeeded(const Formation& file, const RobotProfile& profile, double gamma, const SpectrumOptions& so) {
  if (file.n() > 200) return 0;
  for (int count = std::max<int>(2, static_cast<int>(file.leaders.size()) + 1); count <= file.n() - 1; ++count) {
    const Formation g = WithLeaders(file, count);
    const Model m = BuildModel(g, ComputeSpectrum(g, so), profile, gamma);
    if (m.K > 0 && std::isfinite(m.K) && Feasible(m, profile)) return count;
  }
  return 0;
}

/// Every coordinate of target and initial multiplied by `factor`.
Formation Scaled(const Formation& file, double factor) {
  Formation g = file;
  g.target *= factor;
  g.initial = RequireInitial(file) * factor;
  return g;
}

/// x rounded to 4 significant digits away from the current value (up for a
/// larger value, down for a smaller one).
double RoundOutward(double x, bool up) {
  const double q = std::pow(10.0, std::floor(std::log10(x)) - 3);
  return RoundSignificant((up ? std::ceil(x / q) : std::floor(x / q)) * q, 4);
}

/// Where the certified fixes start from, the floating-point estimate, and
/// what applying a value means: the changed formation and profile, or none
/// when the value leaves the range the profile parser accepts.
struct FixSpec {
  std::string parameter, unit;
  double current = 0;
  double estimate = 0;  ///< from the floating-point search; 0 when none in range
  bool larger = true;   ///< the fix increases the parameter
  bool integer = false;
  std::function<std::optional<std::pair<Formation, RobotProfile>>(double)> apply;
  bool same_spectrum = true;  ///< the formation does not change
  /// The trajectory route's estimate (simulation model; 0 when none or not tried).
  double tube_estimate = 0;
};

/// Outward steps from the estimate: the first value whose fresh search
/// certifies every requirement is the fix (at most kOutward.size() searches).
constexpr std::array<double, 5> kOutward{1, 1.02, 1.1, 1.5, 3};

/// Outward steps on the trajectory route (each a simulation search and up to two tubes).
constexpr std::array<double, 3> kTubeOutward{1, 1.02, 1.1};

FeasibilityFix CertifiedFix(const FixSpec& s, double gamma, const SpectrumOptions& so, const SpectrumResult& spectrum,
                            bool tube, int candidates) {
  FeasibilityFix fx;
  fx.parameter = s.parameter;
  fx.current = s.current;
  fx.tube_estimate = s.tube_estimate;
  fx.needed = s.larger ? kInf : 0;
  // From `estimate` outward, `steps` values: the first one certified is the fix.
  auto outward = [&](double estimate, auto steps, bool tube_search) {
    double last = 0;
    for (size_t k = 0; k < steps.size(); ++k) {
      const double v = s.integer ? estimate + static_cast<double>(k)
                                 : RoundOutward(s.larger ? estimate * steps[k] : estimate / steps[k], s.larger);
      if (v == last) continue;
      last = v;
      const auto changed = s.apply(v);
      if (!changed) return false;
      ++fx.attempts;
      const auto g = CertifiedGains(changed->first, changed->second, gamma, so, s.same_spectrum ? &spectrum : nullptr,
                                    tube, tube_search, candidates);
      if (!g) continue;
      fx.found = true;
      fx.needed = v;
      fx.gains = g->gains;
      fx.route = g->route;
      fx.reverified = g->reverified;
      fx.text = s.parameter + " = " + Num(v) + s.unit + " (now " + Num(s.current) + s.unit +
                "): a fresh search certifies every requirement (" + g->route + ") with a = " + Num(fx.gains.a) +
                ", b = " + Num(fx.gains.b) + ", h = " + Num(fx.gains.h) + ", T_bar = " + Num(*fx.gains.T_bar) +
                (tube ? g->reverified ? ", re-verified by the trajectory certificate"
                                      : ", NOT re-verified by the trajectory certificate"
                      : "");
      return true;
    }
    return false;
  };
  const bool tube_first =
      tube && s.tube_estimate > 0 && (s.estimate <= 0 || s.larger == (s.tube_estimate < s.estimate));
  if (tube_first && outward(s.tube_estimate, kTubeOutward, true)) return fx;
  if (s.estimate > 0 && outward(s.estimate, kOutward, false)) {
    if (tube_first)
      fx.text += "; the trajectory route's estimate " + Num(s.tube_estimate) + s.unit + " and " +
                 std::to_string(kTubeOutward.size() - 1) + " values outward certified no value";
    return fx;
  }
  fx.text = s.estimate > 0 || s.tube_estimate > 0
                ? "no certified " + s.parameter + ": " + std::to_string(fx.attempts) +
                      " fresh searches from the floating-point estimate" +
                      (s.tube_estimate > 0 ? "s " + Num(s.tube_estimate) + s.unit + " (trajectory route) and " : " ") +
                      (s.estimate > 0 ? Num(s.estimate) + s.unit : std::string("none")) +
                      " (condition route) outward certified no value"
                : "no " + s.parameter + " in the searched range is feasible in floating point";
  return fx;
}

/// The trajectory route's estimate of a fix: the smallest factor in [1, fmax]
/// (log bisection, 6 steps) at which its simulation search finds a feasible
/// point with the model changed; 0 when none at fmax.
template <typename Change>
double TubeFeasibleFactor(const Prepared& pr, const RobotProfile& profile, double fmax, Change change,
                          const std::optional<Gains>& hint, int* sims) {
  auto feasible = [&](double k) {
    Model mk = pr.model;
    change(mk, k);
    RobotProfile pk = profile;
    pk.T = mk.T;
    std::optional<Gains> start = hint;
    if (start) {
      start->T_bar = mk.T + (*start->T_bar - start->T);
      start->T = mk.T;
    }
    const TubeSearch ts = SearchGainsTube(mk, pr.model_file, pr.spectrum, pk, start, kFixTubeEvaluations, 1, sims);
    return ts.feasible;
  };
  if (!feasible(fmax)) return 0;
  double lo = 1, hi = fmax;
  for (int it = 0; it < 6; ++it) {
    const double mid = std::sqrt(lo * hi);
    (feasible(mid) ? hi : lo) = mid;
  }
  return hi;
}

/// One certified fix per parameter (T, the speed limit, the control rate,
/// the number of leaders, the formation's scale), or none.
std::vector<FeasibilityFix> CertifiedFixes(const Formation& file, const RobotProfile& profile, const Prepared& pr,
                                           double gamma, const SpectrumOptions& so, bool tube,
                                           const std::optional<Gains>& hint, int candidates, int* sims) {
  const Model& m = pr.model;
  const SpectrumResult& spectrum = pr.spectrum;
  using Changed = std::optional<std::pair<Formation, RobotProfile>>;
  auto profile_with = [&](auto set) {
    return [&file, &profile, set](double v) -> Changed {
      RobotProfile p = profile;
      if (!set(p, v)) return std::nullopt;
      return std::make_pair(file, p);
    };
  };
  std::vector<FixSpec> specs;
  specs.push_back({"T", " s", profile.T,
                   profile.T * FeasibleFactor(m, profile, 1e4, [](Model& mk, double k) { mk.T *= k; }), true, false,
                   profile_with([](RobotProfile& p, double v) {
                     p.T = v;  // the parser's rules for T and for bounds.T_bar
                     return v <= 1e9 && v * p.control_rate <= 1e9 && (!p.T_bar_bounds || p.T_bar_bounds->hi > v);
                   }),
                   true});
  specs.push_back({profile.unicycle() ? "max_wheel_speed" : "max_speed", " m/s", m.limit,
                   m.limit * FeasibleFactor(m, profile, 1e8, [](Model& mk, double k) { mk.limit *= k; }), true, false,
                   profile_with([](RobotProfile& p, double v) {
                     (p.unicycle() ? p.max_wheel_speed : p.max_speed) = v;
                     return v <= 1e6;
                   }),
                   true});
  specs.push_back({"control_rate", " Hz", profile.control_rate,
                   profile.control_rate * FeasibleFactor(m, profile, 1e4,
                                                         [&](Model& mk, double k) {
                                                           mk.dt /=
                                                               k;  // same latency in seconds: D grows with the rate
                                                           mk.q_limit = hardware::SampledGainLimit<double>(
                                                               DelaySamples(profile.latency, profile.control_rate * k));
                                                         }),
                   true, false, profile_with([](RobotProfile& p, double v) {
                     p.control_rate = v;
                     return v <= 1e6 && p.latency * v <= 1e6 && p.T * v <= 1e9;
                   }),
                   true});
  specs.push_back({"leaders", "", static_cast<double>(file.leaders.size()),
                   static_cast<double>(LeadersNeeded(file, profile, gamma, so)), true, true,
                   [&](double v) -> Changed {
                     if (v > file.n() - 1) return std::nullopt;
                     return std::make_pair(WithLeaders(file, static_cast<int>(v)), profile);
                   },
                   false});
  specs.push_back({"formation_scale", "x", 1.0,
                   [&] {
                     const double k = SmallestFeasibleFactor(
                         [&](double f) { return m.Scaled(1.0 / f, !profile.final_error); }, profile, 1e6);
                     return k > 0 ? 1.0 / k : 0.0;
                   }(),
                   false, false, [&](double v) -> Changed { return std::make_pair(Scaled(file, v), profile); }, false});
  if (tube) {  // the trajectory route's estimates, for the two parameters it is sensitive to
    specs[0].tube_estimate = profile.T * TubeFeasibleFactor(
                                             pr, profile, 16, [](Model& mk, double k) { mk.T *= k; }, hint, sims);
    specs[1].tube_estimate = m.limit * TubeFeasibleFactor(
                                           pr, profile, 16, [](Model& mk, double k) { mk.limit *= k; }, hint, sims);
  }
  std::vector<FeasibilityFix> fixes;
  for (const FixSpec& s : specs) {
    FeasibilityFix fx = CertifiedFix(s, gamma, so, spectrum, tube, candidates);
    if (s.parameter == "leaders" && fx.found)
      fx.text = std::to_string(static_cast<int>(fx.needed)) + " leaders (now " + Num(s.current) +
                "; agents promoted in index order, each held at its target)" + fx.text.substr(fx.text.find(':'));
    if (s.parameter == "formation_scale" && fx.found)
      fx.text += " (every coordinate of target and initial multiplied by " + Num(fx.needed) + ")";
    fixes.push_back(fx);
  }
  return fixes;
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
  if (!file.leader_follower() && !(Scale<double>(file.d, p0) > 0))
    throw InputError(problem.source.path +
                     ": initial: every agent is at one point (s(t0) = 0): a leaderless formation is certified for "
                     "p*' = centroid(p0) + (s0/s*)(p* - centroid(p*)), which needs s0 > 0");
  auto progress = [&](const std::string& what) {
    if (o.progress) o.progress(what);
  };

  HardwareResult res;
  res.gamma = gamma;
  res.retargeted = !file.leader_follower();
  progress("spectrum of B*");
  const Prepared pr = Prepare(file, profile, gamma, o.spectrum, nullptr);
  const Model& m = pr.model;

  Gains chosen;
  std::optional<Offer> offer;
  if (o.fixed) {
    chosen = *o.fixed;
    chosen.T = profile.T;
    res.searched = false;
    res.feasible = WorstViolation(m, m.Active(), chosen) <= 0;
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
    offer = SearchGains(m, profile);
    res.evaluations = offer->evaluations;
    res.feasible = offer->feasible;
    res.relaxed = offer->relaxed;
    res.shortfalls = offer->shortfalls;
    chosen = offer->gains;
  }

  // Re-certify the offered gains, exactly as `certify` would (leaderless: `certify --retarget`), and by the tube.
  progress(o.trajectory ? "certificate of the gains (interval arithmetic, trajectory certificate)"
                        : "certificate of the gains (interval arithmetic)");
  res.trajectory.ran = o.trajectory;
  // An infeasible offer (the gain condition relaxed) goes to the trajectory
  // route's own search; the tube re-verifies the gains finally emitted.
  res.certificate =
      CertifyGains(file, pr.spectrum, profile, gamma, chosen, o.trajectory && (res.feasible || !res.searched));
  std::optional<ValidationResult> validation;

  // The trajectory route's search, when the condition route's gains are not certified.
  if (o.trajectory && res.searched && res.certificate.verdict != Verdict::kVerified) {
    progress("trajectory route: simulation search, tube certificate of the best candidates");
    TubeChoice tc = ChooseByTube(file, pr, profile, gamma, chosen, kTubeEvaluations, o.trajectory_candidates,
                                 o.validate ? &o.validation : nullptr);
    res.trajectory = tc.route;
    const bool offer_tube = tc.chosen || (!res.feasible && !tc.certificates.empty());
    if (offer_tube) {
      const size_t k = tc.chosen.value_or(0);
      res.trajectory.chosen = true;
      chosen = tc.route.candidates[k].gains;
      res.certificate = std::move(tc.certificates[k]);
      validation = std::move(tc.validations[k]);
      res.feasible = tc.search.feasible;
      res.algorithm += "; trajectory route: COBYLA minimax of the simulated requirements (" +
                       std::to_string(res.trajectory.simulations) +
                       " simulations of the exact model), its best points (at most " +
                       std::to_string(o.trajectory_candidates) +
                       ") rounded and certified by the trajectory certificate, the certified one with the highest "
                       "validated success chosen";
      res.relaxed.clear();
      res.shortfalls = tc.search.shortfalls;
      if (!tc.chosen)
        for (const SearchShortfall& sf : tc.search.shortfalls) res.relaxed.push_back(sf.requirement);
    }
  }
  if (o.trajectory && !res.certificate.trajectory)
    res.certificate = CertifyGains(file, pr.spectrum, profile, gamma, chosen, true);
  if (o.trajectory && !res.trajectory.chosen && res.certificate.trajectory)
    res.trajectory.tube_seconds += res.certificate.trajectory->seconds;
  res.gains = chosen;
  res.b_sharp_bounded = BSharp(0, chosen.h, m.design.scalars.lambda_w);
  res.b_sharp_c1 = BSharp(1, chosen.h, m.design.scalars.lambda_w);
  {
    // What bearing errors could add to the final error (an estimate): near the
    // target the deviation from the exact trajectory obeys e' <= -k lambda_w e +
    // k ||w||, ||w|| <= sqrt(m) deg_max eta, so e(t0+T) <= ||w||/lambda_w (1 -
    // exp(-lambda_w int k)), int k = a T + b h ln(T_bar/(T_bar - T)).
    int moving = 0;
    for (bool l : file.leader_mask()) moving += l ? 0 : 1;
    const double lw = m.design.scalars.lambda_w;
    const double w = std::sqrt(static_cast<double>(moving)) * m.deg * m.eta;
    const double k_int =
        chosen.a * chosen.T + chosen.b * chosen.h * std::log(*chosen.T_bar / (*chosen.T_bar - chosen.T));
    res.final_error_noise_estimate = lw > 0 ? w / lw * -std::expm1(-lw * k_int) : w * k_int;
  }
  res.trajectory.reverified = Reverified(res.certificate);
  if (res.searched && !res.feasible) {
    progress("certified fixes (a fresh search and certificate per value)");
    const auto tf = std::chrono::steady_clock::now();
    res.fixes = CertifiedFixes(file, profile, pr, gamma, o.spectrum, o.trajectory,
                               res.trajectory.chosen ? std::optional<Gains>(chosen) : std::nullopt,
                               o.trajectory_candidates, &res.trajectory.simulations);
    res.trajectory.fixes_seconds = Seconds(tf);
  }

  if (o.validate) {
    progress("validation on simulated robots");
    if (!validation) validation = ValidateGains(pr, profile, gamma, chosen, res.certificate, o.validation);
    res.validation = std::move(validation);
    // A run above the bound the peak requirement certified falsifies it.
    res.falsified = res.validation->exceed_any_state_bound > 0 || res.validation->exceed_model_bound > 0;
  }
  return res;
}

}  // namespace bearing_cert::analysis
