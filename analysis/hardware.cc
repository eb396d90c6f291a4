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
#include "lib/geometry.h"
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

struct SearchState {
  const Model* model = nullptr;
  std::array<bool, kNumReq> active{};
  int evaluations = 0;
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
  return ConstraintValue(c->s->model->G(FromX(x, c->s->model->T))[c->j] + kMargin - x[4]);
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
  return ConstraintValue(c->s->model->G(FromX(x, c->s->model->T))[c->j] + kMargin);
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
HardwareCertificate CertifyGains(const Formation& file, const SpectrumResult& spectrum, const RobotProfile& profile,
                                 double gamma, const Gains& g) {
  Formation fg = file;
  fg.gains = GainSpec{g.a, g.b, g.h, g.T, g.T_bar};
  ValidateGains(fg.gains, fg.gamma);
  CertifyOptions co;
  co.retarget = !file.leader_follower();
  return CertifyHardware(fg, g, gamma, profile, Certify(fg, spectrum, co));
}

/// A fresh search and certificate for (file, profile), as `hardware` would
/// run them: the gains when every requirement is certified.
std::optional<Gains> CertifiedGains(const Formation& file, const RobotProfile& profile, double gamma,
                                    const SpectrumOptions& so, const SpectrumResult* spectrum) {
  try {
    const Prepared pr = Prepare(file, profile, gamma, so, spectrum);
    if (!(pr.model.K > 0) || !std::isfinite(pr.model.K)) return std::nullopt;
    const Offer offer = SearchGains(pr.model, profile);
    if (!offer.feasible) return std::nullopt;
    if (CertifyGains(file, pr.spectrum, profile, gamma, offer.gains).verdict != Verdict::kVerified) return std::nullopt;
    return offer.gains;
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
};

/// Outward steps from the estimate: the first value whose fresh search
/// certifies every requirement is the fix (at most kOutward.size() searches).
constexpr std::array<double, 5> kOutward{1, 1.02, 1.1, 1.5, 3};

FeasibilityFix CertifiedFix(const FixSpec& s, double gamma, const SpectrumOptions& so, const SpectrumResult& spectrum) {
  FeasibilityFix fx;
  fx.parameter = s.parameter;
  fx.current = s.current;
  fx.needed = s.larger ? kInf : 0;
  if (s.estimate > 0) {
    double last = 0;
    for (size_t k = 0; k < kOutward.size(); ++k) {
      const double v = s.integer
                           ? s.estimate + static_cast<double>(k)
                           : RoundOutward(s.larger ? s.estimate * kOutward[k] : s.estimate / kOutward[k], s.larger);
      if (v == last) continue;
      last = v;
      const auto changed = s.apply(v);
      if (!changed) break;
      ++fx.attempts;
      const auto g = CertifiedGains(changed->first, changed->second, gamma, so, s.same_spectrum ? &spectrum : nullptr);
      if (!g) continue;
      fx.found = true;
      fx.needed = v;
      fx.gains = *g;
      fx.text = s.parameter + " = " + Num(v) + s.unit + " (now " + Num(s.current) + s.unit +
                "): a fresh search certifies every requirement with a = " + Num(g->a) + ", b = " + Num(g->b) +
                ", h = " + Num(g->h) + ", T_bar = " + Num(*g->T_bar);
      return fx;
    }
  }
  fx.text = s.estimate > 0 ? "no certified " + s.parameter + ": " + std::to_string(fx.attempts) +
                                 " fresh searches from the floating-point estimate " + Num(s.estimate) + s.unit +
                                 " outward certified no value"
                           : "no " + s.parameter + " in the searched range is feasible in floating point";
  return fx;
}

/// One certified fix per parameter (T, the speed limit, the control rate,
/// the number of leaders, the formation's scale), or none.
std::vector<FeasibilityFix> CertifiedFixes(const Formation& file, const RobotProfile& profile, const Model& m,
                                           double gamma, const SpectrumOptions& so, const SpectrumResult& spectrum) {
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
  std::vector<FeasibilityFix> fixes;
  for (const FixSpec& s : specs) {
    FeasibilityFix fx = CertifiedFix(s, gamma, so, spectrum);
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
    const Offer offer = SearchGains(m, profile);
    res.evaluations = offer.evaluations;
    res.feasible = offer.feasible;
    res.relaxed = offer.relaxed;
    res.shortfalls = offer.shortfalls;
    chosen = offer.gains;
  }
  res.gains = chosen;
  res.b_sharp_bounded = BSharp(0, chosen.h, m.design.scalars.lambda_w);
  res.b_sharp_c1 = BSharp(1, chosen.h, m.design.scalars.lambda_w);

  // Re-certify the offered gains, exactly as `certify` would (leaderless: `certify --retarget`).
  progress("certificate of the gains (interval arithmetic)");
  res.certificate = CertifyGains(file, pr.spectrum, profile, gamma, chosen);
  if (res.searched && !res.feasible) {
    progress("certified fixes (a fresh search and certificate per value)");
    res.fixes = CertifiedFixes(file, profile, m, gamma, o.spectrum, pr.spectrum);
  }

  if (o.validate) {
    progress("validation on simulated robots");
    ValidationBounds vb;
    vb.final_error_tolerance = res.certificate.bounds.final_error_tolerance;
    vb.gamma = gamma;
    vb.command_bound_any_state = res.certificate.bounds.command_any_state.upper();
    const HardwareRequirement* peak = res.certificate.Find(m.names[kPeak]);
    vb.command_bound_model = peak ? peak->lhs.upper() : kInf;
    Formation fg = pr.model_file;  // the robots converge to p*' when leaderless
    fg.gains = GainSpec{chosen.a, chosen.b, chosen.h, chosen.T, chosen.T_bar};
    res.validation = ValidateHardware(fg, chosen, profile, vb, o.validation);
    // A run above the bound the peak requirement certified falsifies it.
    res.falsified = res.validation->exceed_any_state_bound > 0 || res.validation->exceed_model_bound > 0;
  }
  return res;
}

}  // namespace bearing_cert::analysis
