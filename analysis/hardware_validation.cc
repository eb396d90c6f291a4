#include "analysis/hardware_validation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include "analysis/internal/numeric.h"
#include "lib/errors.h"
#include "lib/gain_schedule.h"
#include "lib/hardware.h"

namespace bearing_cert::analysis {

using internal::Fmt;

void ValidationOptions::Validate() const {
  if (runs < 1 || runs > 100000) throw InputError("--runs = " + std::to_string(runs) + ": must be in [1, 100000]");
  if (threads < 0 || threads > 1024)
    throw InputError("--threads = " + std::to_string(threads) + ": must be in [0, 1024]");
}

std::uint64_t ValidationRunSeed(std::uint64_t seed, int run) {
  // A constant of its own, so validation streams are not the campaign's (SampleSeed).
  return internal::SplitMix64(internal::SplitMix64(seed ^ 0x5851f42d4c957f2dULL) ^
                              (0xd1b54a32d192ed03ULL * static_cast<std::uint64_t>(run + 1)));
}

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

/// Uniform on [0, 1): the top 53 bits.
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// N(0, 1) by Box–Muller (one value per two draws).
double StandardNormal(std::mt19937_64& rng) {
  const double u1 = 1.0 - Uniform01(rng);  // (0, 1]
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

void CheckPositive(const char* key, double x) {
  if (!(std::isfinite(x) && x > 0))
    throw InputError(std::string("profile: ") + key + " = " + Fmt(x, 17) + ": must be finite and > 0");
}

void CheckProfile(const RobotProfile& p) {
  CheckPositive("control_rate", p.control_rate);
  CheckPositive("T", p.T);
  if (p.unicycle()) {
    CheckPositive("look_ahead", p.look_ahead);
    CheckPositive("wheel_track", p.wheel_track);
    CheckPositive("max_wheel_speed", p.max_wheel_speed);
  } else {
    CheckPositive("max_speed", p.max_speed);
  }
  if (!(std::isfinite(p.bearing_noise) && p.bearing_noise >= 0))
    throw InputError("profile: bearing_noise = " + Fmt(p.bearing_noise, 17) + ": must be finite and >= 0");
  if (!(p.noise_bound >= 0 && p.noise_bound < M_PI / 2))
    throw InputError("profile: noise_bound = " + Fmt(p.noise_bound, 17) + ": must be in [0, pi/2)");
  if (!(std::isfinite(p.latency) && p.latency >= 0))
    throw InputError("profile: latency = " + Fmt(p.latency, 17) + ": must be finite and >= 0");
  if (!(p.latency * p.control_rate <= 1e6))
    throw InputError("profile: latency = " + Fmt(p.latency, 17) + ": must be at most 10^6 control periods");
  const double n = std::ceil(p.T * p.control_rate - 1e-9);
  if (!(n >= 1 && n <= 1e9))
    throw InputError("profile: T * control_rate = " + Fmt(p.T * p.control_rate, 17) + ": must give 1 to 1e9 samples");
}

void CheckBounds(const ValidationBounds& b) {
  auto nonneg = [](const char* key, double x) {
    if (!(x >= 0)) throw InputError(std::string("validation: ") + key + " = " + Fmt(x, 17) + ": must be >= 0");
  };
  nonneg("final_error_tolerance", b.final_error_tolerance);
  nonneg("gamma", b.gamma);
  nonneg("command_bound_any_state", b.command_bound_any_state);
  nonneg("command_bound_model", b.command_bound_model);
}

/// One directed measurement: agent `from` (a follower) measures `to`.
struct Measurement {
  int from = 0, to = 0;
};

/// Everything the runs share, read-only.
struct Setup {
  int d = 0, n = 0;
  RobotProfile profile;
  Schedule schedule;
  VecX target, initial;
  std::vector<char> moves;
  std::vector<int> movers;
  std::vector<Measurement> measurements;  // per edge: (i, j), then (j, i); followers only
  std::vector<double> gstar;              // g*_{from,to} of each measurement, d entries each
  int N = 0, D = 0;
  double dt = 0, T = 0;
};

/// The per-sample figures of the worst run.
struct Trace {
  std::vector<double> t, command, applied;
};

ValidationRun SimulateRun(const Setup& s, std::uint64_t seed, Trace* trace) {
  const int d = s.d, n = s.n, dn = d * n;
  const RobotProfile& prof = s.profile;
  const double sigma = prof.bearing_noise, eta = prof.noise_bound;
  std::mt19937_64 rng(seed);
  ValidationRun run;
  run.seed = seed;

  std::vector<double> p(s.initial.data(), s.initial.data() + dn);
  std::vector<UnicyclePose> pose;
  if (prof.unicycle()) {
    pose.resize(n);
    for (int i = 0; i < n; ++i) {
      const double phi = kTwoPi * Uniform01(rng);
      pose[i].phi = phi;
      pose[i].x = p[2 * i] - prof.look_ahead * std::cos(phi);
      pose[i].y = p[2 * i + 1] - prof.look_ahead * std::sin(phi);
    }
  }
  // Ring of the last D + 1 samples' positions; with D >= N only sample 0 is ever used.
  const bool whole_run = s.D >= s.N;
  const int slots = whole_run ? 1 : s.D + 1;
  std::vector<double> ring(static_cast<size_t>(slots) * dn);
  std::vector<double> sum(dn), g(d), ghat(d);
  double min_d2 = std::numeric_limits<double>::infinity();
  auto track_distance = [&]() {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        double dd = 0;
        for (int c = 0; c < d; ++c) {
          const double x = p[j * d + c] - p[i * d + c];
          dd += x * x;
        }
        if (dd < min_d2) min_d2 = dd;
      }
  };
  if (trace) {
    trace->t.resize(s.N);
    trace->command.resize(s.N);
    trace->applied.resize(s.N);
  }
  double peak = 0;
  for (int k = 0; k < s.N; ++k) {
    const double t = k * s.dt;
    const double step = k == s.N - 1 ? s.T - t : s.dt;
    track_distance();
    if (k == 0 || !whole_run) std::copy(p.begin(), p.end(), ring.begin() + static_cast<std::ptrdiff_t>(k % slots) * dn);
    const double* q = ring.data() + static_cast<std::ptrdiff_t>(std::max(0, k - s.D) % slots) * dn;
    const double gain = s.schedule.gain(t);

    std::fill(sum.begin(), sum.end(), 0.0);
    for (size_t w = 0; w < s.measurements.size(); ++w) {
      const Measurement& mm = s.measurements[w];
      const double* gstar = &s.gstar[w * d];
      double nn = 0;
      for (int c = 0; c < d; ++c) {
        g[c] = q[mm.to * d + c] - q[mm.from * d + c];
        nn += g[c] * g[c];
      }
      nn = std::sqrt(nn);
      if (!(nn > 0) || !std::isfinite(nn)) continue;  // no bearing to a robot at distance 0
      for (int c = 0; c < d; ++c) g[c] /= nn;
      PerturbBearing(rng, d, g.data(), sigma, eta, ghat.data());
      double dot = 0;
      for (int c = 0; c < d; ++c) dot += ghat[c] * gstar[c];
      double* si = &sum[mm.from * d];
      for (int c = 0; c < d; ++c) si[c] += gstar[c] - ghat[c] * dot;  // P_ĝ g*
    }

    double k_command = 0, k_applied = 0;
    for (const int i : s.movers) {
      double* u = &sum[i * d];
      for (int c = 0; c < d; ++c) u[c] *= -gain;
      double command = 0, applied = 0;
      if (prof.unicycle()) {
        const UnicycleCommand uc = StepUnicycle(prof, u[0], u[1], step, &pose[i]);
        pose[i].HandPoint(prof.look_ahead, &p[2 * i], &p[2 * i + 1]);
        command = uc.commanded;
        applied = uc.applied;
        if (uc.saturated) ++run.saturated_samples;
      } else {
        double uu = 0;
        for (int c = 0; c < d; ++c) uu += u[c] * u[c];
        command = std::sqrt(uu);
        double scale = 1;
        if (command > prof.max_speed) {
          scale = prof.max_speed / command;
          ++run.saturated_samples;
        }
        for (int c = 0; c < d; ++c) p[i * d + c] += step * (scale * u[c]);
        applied = command > prof.max_speed ? prof.max_speed : command;
      }
      if (std::isnan(command)) command = std::numeric_limits<double>::infinity();
      k_command = std::max(k_command, command);
      k_applied = std::max(k_applied, applied);
    }
    peak = std::max(peak, k_command);
    if (trace) {
      trace->t[k] = t;
      trace->command[k] = k_command;
      trace->applied[k] = k_applied;
    }
  }
  track_distance();
  run.min_distance = std::sqrt(min_d2);
  double ee = 0;
  for (int q = 0; q < dn; ++q) {
    const double e = p[q] - s.target[q];
    ee += e * e;
  }
  run.final_error = std::sqrt(ee);
  run.peak_command = peak;
  return run;
}

}  // namespace

double DrawTruncatedNormal(std::mt19937_64& rng, double sigma, double bound) {
  if (!(sigma >= 0) || !(bound >= 0))
    throw InputError("DrawTruncatedNormal: sigma = " + Fmt(sigma, 17) + ", bound = " + Fmt(bound, 17) +
                     ": must be >= 0");
  if (sigma == 0 || bound == 0) return 0;
  if (bound >= sigma) {
    for (;;) {
      const double x = sigma * StandardNormal(rng);
      if (std::abs(x) <= bound) return x;
    }
  }
  for (;;) {
    const double x = bound * (2.0 * Uniform01(rng) - 1.0);
    const double r = x / sigma;
    if (Uniform01(rng) < std::exp(-0.5 * r * r)) return x;
  }
}

void PerturbBearing(std::mt19937_64& rng, int d, const double* g, double sigma, double bound, double* out) {
  if (d < 1 || d > 64) throw InputError("PerturbBearing: d = " + std::to_string(d) + ": must be in [1, 64]");
  const double theta = DrawTruncatedNormal(rng, sigma, bound);
  if (theta == 0 || d == 1) {
    std::copy(g, g + d, out);
    return;
  }
  const double c = std::cos(theta), sn = std::sin(theta);
  if (d == 2) {
    out[0] = c * g[0] - sn * g[1];
    out[1] = c * g[1] + sn * g[0];
    return;
  }
  double w[64];
  for (;;) {
    double gw = 0;
    for (int q = 0; q < d; ++q) {
      w[q] = StandardNormal(rng);
      gw += w[q] * g[q];
    }
    double ww = 0;
    for (int q = 0; q < d; ++q) {
      w[q] -= gw * g[q];
      ww += w[q] * w[q];
    }
    if (ww > 1e-6) {
      const double inv = 1.0 / std::sqrt(ww);
      for (int q = 0; q < d; ++q) out[q] = c * g[q] + sn * (w[q] * inv);
      return;
    }
  }
}

void UnicyclePose::HandPoint(double look_ahead, double* px, double* py) const {
  *px = x + look_ahead * std::cos(phi);
  *py = y + look_ahead * std::sin(phi);
}

UnicycleCommand StepUnicycle(const RobotProfile& profile, double ux, double uy, double dt, UnicyclePose* pose) {
  const double W = profile.wheel_track;
  const auto [v0, w0] = hardware::HandPointToUnicycle(ux, uy, pose->phi, profile.look_ahead);
  auto [left, right] = hardware::WheelSpeeds(v0, w0, W);
  UnicycleCommand out;
  out.commanded = std::max(std::abs(left), std::abs(right));
  out.applied = out.commanded;
  if (out.commanded > profile.max_wheel_speed) {
    const double scale = profile.max_wheel_speed / out.commanded;
    left *= scale;
    right *= scale;
    out.applied = std::max(std::abs(left), std::abs(right));
    out.saturated = true;
  }
  const double v = 0.5 * (left + right), omega = (right - left) / W;
  const double turn = omega * dt;
  if (std::abs(turn) < 1e-12) {
    pose->x += v * dt * std::cos(pose->phi);
    pose->y += v * dt * std::sin(pose->phi);
  } else {
    // The arc's chord: (v/ω)(sin(φ+a) − sin φ, cos φ − cos(φ+a)) = v dt · sinc(a/2) · (cos, sin)(φ + a/2),
    // written without the cancellation of the difference form.
    const double half = 0.5 * turn;
    const double chord = v * dt * (std::sin(half) / half);
    pose->x += chord * std::cos(pose->phi + half);
    pose->y += chord * std::sin(pose->phi + half);
  }
  pose->phi += turn;
  return out;
}

ValidationResult ValidateHardware(const Formation& f, const Gains& gains, const RobotProfile& profile,
                                  const ValidationBounds& bounds, const ValidationOptions& options) {
  options.Validate();
  CheckProfile(profile);
  CheckBounds(bounds);
  const VecX& initial = RequireInitial(f);
  if (profile.unicycle() && f.d != 2)
    throw InputError("validation: a unicycle profile needs a planar formation (dimension 2), got dimension " +
                     std::to_string(f.d));
  if (f.d < 1 || f.d > 64) throw InputError("validation: dimension " + std::to_string(f.d) + ": must be in [1, 64]");
  if (!gains.T_bar) throw InputError("validation: the gains need T_bar (schedule (23)): a bounded gain on hardware");
  if (gains.T != profile.T)
    throw InputError("validation: gains T = " + Fmt(gains.T, 17) +
                     " differs from the profile's T = " + Fmt(profile.T, 17));
  if (!(*gains.T_bar > gains.T)) throw InputError("validation: T_bar = " + Fmt(*gains.T_bar, 17) + ": must be > T");

  Setup s;
  s.d = f.d;
  s.n = f.n();
  s.profile = profile;
  s.schedule = Schedule(gains, 0.0);
  s.target = f.target;
  s.initial = initial;
  s.T = gains.T;
  s.dt = profile.sample_period();
  s.N = static_cast<int>(std::ceil(gains.T * profile.control_rate - 1e-9));
  s.D = profile.delay_samples();
  const std::vector<bool> leader = f.leader_mask();
  s.moves.assign(s.n, 1);
  for (int i = 0; i < s.n; ++i) {
    if (f.leader_follower() && leader[i]) s.moves[i] = 0;
    if (s.moves[i]) s.movers.push_back(i);
  }
  for (const Edge& e : f.edges) {
    double diff[64], nn = 0;
    for (int c = 0; c < s.d; ++c) {
      diff[c] = f.target[e.j * s.d + c] - f.target[e.i * s.d + c];
      nn += diff[c] * diff[c];
    }
    nn = std::sqrt(nn);
    if (!(nn > 0)) throw InputError("validation: edge with coincident target points");
    for (int dir = 0; dir < 2; ++dir) {
      Measurement mm;
      mm.from = dir == 0 ? e.i : e.j;
      mm.to = dir == 0 ? e.j : e.i;
      if (!s.moves[mm.from]) continue;
      for (int c = 0; c < s.d; ++c) s.gstar.push_back((dir == 0 ? diff[c] : -diff[c]) / nn);
      s.measurements.push_back(mm);
    }
  }

  ValidationResult res;
  res.runs = options.runs;
  res.seed = options.seed;
  const int wanted =
      options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  res.threads = std::min(wanted, options.runs);
  res.samples = s.N;
  res.delay_samples = s.D;
  res.sample_period = s.dt;
  res.outcomes.resize(options.runs);

  const auto t_start = std::chrono::steady_clock::now();
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&]() {
    for (;;) {
      const int r = next.fetch_add(1);
      if (r >= options.runs) return;
      try {
        res.outcomes[r] = SimulateRun(s, ValidationRunSeed(options.seed, r), nullptr);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < res.threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  // Reductions in run order.
  int successes = 0;
  res.min_distance = std::numeric_limits<double>::infinity();
  for (int r = 0; r < options.runs; ++r) {
    ValidationRun& o = res.outcomes[r];
    o.success = o.final_error <= bounds.final_error_tolerance && o.min_distance > bounds.gamma;
    if (o.success) ++successes;
    if (r == 0 || !(o.final_error <= res.max_final_error)) res.max_final_error = o.final_error;
    if (r == 0 || !(o.min_distance >= res.min_distance)) res.min_distance = o.min_distance;
    if (r == 0 || o.peak_command > res.peak_command) {
      res.peak_command = o.peak_command;
      res.worst_run = r;
      res.worst_seed = o.seed;
    }
    if (o.saturated_samples > 0) ++res.runs_hitting_limit;
    res.saturated_samples += o.saturated_samples;
    if (o.peak_command > bounds.command_bound_any_state) ++res.exceed_any_state_bound;
    if (o.peak_command > bounds.command_bound_model) ++res.exceed_model_bound;
  }
  res.success_rate = static_cast<double>(successes) / options.runs;
  // The worst run again, sampled (deterministic: the same seed gives the same run).
  Trace trace;
  SimulateRun(s, res.worst_seed, &trace);
  res.worst_t = std::move(trace.t);
  res.worst_command = std::move(trace.command);
  res.worst_applied = std::move(trace.applied);
  res.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace bearing_cert::analysis
