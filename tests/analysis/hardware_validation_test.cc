// analysis/hardware_validation.h: the sampled-data model against independent
// forward-Euler references and the continuous-time simulation, the unicycle
// step, saturation, noise draws, falsification counts and determinism.
#include <algorithm>
#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "analysis/hardware_validation.h"
#include "analysis/simulate.h"
#include "lib/control_law.h"
#include "lib/errors.h"
#include "lib/formation_io.h"
#include "lib/gain_schedule.h"
#include "lib/hardware.h"
#include "lib/spectrum.h"

namespace bc = bearing_cert;
namespace an = bearing_cert::analysis;

namespace {

bc::Formation Example(const char* name) { return bc::LoadFormation(std::string(BC_SOURCE_DIR) + "/examples/" + name); }

/// A noiseless single integrator without latency and (effectively) without a speed limit.
bc::RobotProfile IdealIntegrator(double rate, double T) {
  bc::RobotProfile p;
  p.model = bc::RobotModel::kSingleIntegrator;
  p.max_speed = 1e9;
  p.control_rate = rate;
  p.T = T;
  return p;
}

/// The Mona robots of examples/mona.profile.json (noise bound 4σ).
bc::RobotProfile Mona() {
  bc::RobotProfile p;
  p.model = bc::RobotModel::kUnicycle;
  p.look_ahead = 0.05;
  p.wheel_track = 0.08;
  p.max_wheel_speed = 0.2;
  p.control_rate = 80;
  p.bearing_noise = 0.005;
  p.noise_bound = 0.02;
  p.latency = 0.0125;
  p.T = 35;
  return p;
}

/// Forward Euler of the exact-bearing law with the cancellation-free kernel,
/// on the validation's time grid, with the controller D samples late.
double EulerReferenceFinalError(const bc::Formation& f, const bc::Gains& g, double rate, int D) {
  const bc::FeedbackKernel kernel(f);
  const bc::Schedule sch(g);
  const int N = static_cast<int>(std::ceil(g.T * rate - 1e-9));
  const double dt = 1.0 / rate;
  std::vector<bc::VecX> history;
  bc::VecX delta = *f.initial - f.target;
  bc::VecX F(delta.size());
  for (int k = 0; k < N; ++k) {
    history.push_back(delta);
    const double t = k * dt;
    const double step = k == N - 1 ? g.T - t : dt;
    kernel.Eval(history[std::max(0, k - D)].data(), F.data());
    delta += step * sch.gain(t) * F;
  }
  return delta.norm();
}

bool SameRun(const an::ValidationRun& a, const an::ValidationRun& b) {
  return a.seed == b.seed && a.final_error == b.final_error && a.min_distance == b.min_distance &&
         a.peak_command == b.peak_command && a.saturated_samples == b.saturated_samples && a.success == b.success;
}

/// Every field but the wall time and the thread count.
void CheckIdentical(const an::ValidationResult& a, const an::ValidationResult& b) {
  CHECK(a.runs == b.runs);
  CHECK(a.seed == b.seed);
  CHECK(a.success_rate == b.success_rate);
  CHECK(a.max_final_error == b.max_final_error);
  CHECK(a.min_distance == b.min_distance);
  CHECK(a.peak_command == b.peak_command);
  CHECK(a.runs_hitting_limit == b.runs_hitting_limit);
  CHECK(a.saturated_samples == b.saturated_samples);
  CHECK(a.exceed_any_state_bound == b.exceed_any_state_bound);
  CHECK(a.exceed_model_bound == b.exceed_model_bound);
  REQUIRE(a.outcomes.size() == b.outcomes.size());
  for (size_t r = 0; r < a.outcomes.size(); ++r) {
    INFO("run " << r);
    CHECK(SameRun(a.outcomes[r], b.outcomes[r]));
  }
  CHECK(a.worst_t == b.worst_t);
  CHECK(a.worst_command == b.worst_command);
  CHECK(a.worst_applied == b.worst_applied);
  CHECK(a.worst_seed == b.worst_seed);
  CHECK(a.worst_run == b.worst_run);
  CHECK(a.samples == b.samples);
  CHECK(a.delay_samples == b.delay_samples);
  CHECK(a.sample_period == b.sample_period);
}

/// Variance of N(0, σ²) truncated to [−c, c].
double TruncatedVariance(double sigma, double c) {
  const double beta = c / sigma;
  const double phi = std::exp(-0.5 * beta * beta) / std::sqrt(2 * M_PI);
  const double mass = std::erf(beta / std::sqrt(2.0));  // 2Φ(β) − 1
  return sigma * sigma * (1 - 2 * beta * phi / mass);
}

}  // namespace

TEST_CASE("Validation: bad inputs are InputErrors", "[analysis][hardware_validation]") {
  const bc::Formation six = Example("six_robots.json");
  const bc::Gains g = bc::ResolveGains(six);
  an::ValidationBounds bounds;
  an::ValidationOptions o;
  o.runs = 0;
  CHECK_THROWS_AS(o.Validate(), bc::InputError);
  o.runs = 100001;
  CHECK_THROWS_AS(o.Validate(), bc::InputError);
  o.runs = 2;
  o.threads = -1;
  CHECK_THROWS_AS(an::ValidateHardware(six, g, Mona(), bounds, o), bc::InputError);
  o.threads = 1025;
  CHECK_THROWS_AS(o.Validate(), bc::InputError);
  o.threads = 1;
  CHECK_NOTHROW(an::ValidateHardware(six, g, Mona(), bounds, o));

  // A unicycle needs the plane.
  bc::Formation cube = Example("cube_leaders_near.json");
  bc::Gains gc = bc::ResolveGains(cube);
  gc.T_bar = 60.5;
  bc::RobotProfile mona60 = Mona();
  mona60.T = gc.T;
  CHECK_THROWS_AS(an::ValidateHardware(cube, gc, mona60, bounds, o), bc::InputError);
  CHECK_NOTHROW(an::ValidateHardware(cube, gc, IdealIntegrator(10, gc.T), bounds, o));
  // No initial, no T_bar, a T other than the profile's.
  bc::Formation no_initial = six;
  no_initial.initial.reset();
  CHECK_THROWS_AS(an::ValidateHardware(no_initial, g, Mona(), bounds, o), bc::InputError);
  bc::Gains g3 = g;
  g3.T_bar.reset();
  CHECK_THROWS_AS(an::ValidateHardware(six, g3, Mona(), bounds, o), bc::InputError);
  bc::RobotProfile other_T = Mona();
  other_T.T = 30;
  CHECK_THROWS_AS(an::ValidateHardware(six, g, other_T, bounds, o), bc::InputError);
  bc::RobotProfile no_rate = Mona();
  no_rate.control_rate = 0;
  CHECK_THROWS_AS(an::ValidateHardware(six, g, no_rate, bounds, o), bc::InputError);
  an::ValidationBounds nan_bounds;
  nan_bounds.gamma = std::nan("");
  CHECK_THROWS_AS(an::ValidateHardware(six, g, Mona(), nan_bounds, o), bc::InputError);
}

TEST_CASE("Truncated normal: inside the bound, with the truncated law's spread", "[analysis][hardware_validation]") {
  std::mt19937_64 rng(7);
  CHECK(an::DrawTruncatedNormal(rng, 0.0, 0.1) == 0.0);
  CHECK(an::DrawTruncatedNormal(rng, 0.1, 0.0) == 0.0);
  CHECK_THROWS_AS(an::DrawTruncatedNormal(rng, -1.0, 0.1), bc::InputError);
  CHECK_THROWS_AS(an::DrawTruncatedNormal(rng, 0.1, std::nan("")), bc::InputError);
  // Both samplers: from the normal (bound ≥ σ) and from the uniform (bound < σ).
  for (const auto& [sigma, bound] : {std::pair{0.005, 0.02}, std::pair{0.01, 0.012}, std::pair{1.0, 0.1}}) {
    INFO("sigma " << sigma << " bound " << bound);
    const int n = 40000;
    double s1 = 0, s2 = 0, largest = 0;
    for (int k = 0; k < n; ++k) {
      const double x = an::DrawTruncatedNormal(rng, sigma, bound);
      largest = std::max(largest, std::abs(x));
      s1 += x;
      s2 += x * x;
    }
    CHECK(largest <= bound);
    CHECK(largest > 0.9 * bound);
    const double var = TruncatedVariance(sigma, bound);
    CHECK(std::abs(s1 / n) < 5 * std::sqrt(var / n));
    CHECK(s2 / n == Approx(var).epsilon(0.03));
  }
}

TEST_CASE("PerturbBearing: a unit vector at angle |theta| <= bound from g", "[analysis][hardware_validation]") {
  const double sigma = 0.05, bound = 0.1;
  for (const int d : {2, 3}) {
    INFO("d = " << d);
    std::mt19937_64 rng(11);
    double largest = 0;
    double sum_perp[3] = {0, 0, 0};
    for (int k = 0; k < 5000; ++k) {
      double g[3] = {0.6, -0.8, 0.0};
      if (d == 3) {
        g[0] = 2.0 / 7;
        g[1] = 3.0 / 7;
        g[2] = -6.0 / 7;
      }
      // θ is the first draw: the same stream gives the angle that must be found.
      std::mt19937_64 copy = rng;
      const double theta = an::DrawTruncatedNormal(copy, sigma, bound);
      double out[3] = {0, 0, 0};
      an::PerturbBearing(rng, d, g, sigma, bound, out);
      double dot = 0, nn = 0;
      for (int c = 0; c < d; ++c) {
        dot += out[c] * g[c];
        nn += out[c] * out[c];
      }
      const double cx = g[1] * out[2] - g[2] * out[1], cy = g[2] * out[0] - g[0] * out[2],
                   cz = g[0] * out[1] - g[1] * out[0];
      const double angle = std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot);
      CHECK(std::sqrt(nn) == Approx(1.0).epsilon(1e-15));
      CHECK(angle == Approx(std::abs(theta)).margin(1e-14));
      if (d == 2) CHECK(std::copysign(1.0, cz) == std::copysign(1.0, theta));  // turned in the plane by θ
      largest = std::max(largest, angle);
      for (int c = 0; c < d; ++c) sum_perp[c] += out[c] - dot * g[c];
    }
    CHECK(largest <= bound + 1e-15);
    // The turns spread symmetrically around g.
    for (int c = 0; c < d; ++c) CHECK(std::abs(sum_perp[c] / 5000) < 2e-3);
  }
  std::mt19937_64 rng(1);
  const double g1[1] = {-1.0};
  double o1[1] = {0};
  an::PerturbBearing(rng, 1, g1, sigma, bound, o1);
  CHECK(o1[0] == -1.0);
}

TEST_CASE("StepUnicycle: exact arc, the hand point follows u to O(dt^2), saturation keeps the curvature",
          "[analysis][hardware_validation]") {
  const bc::RobotProfile prof = Mona();
  const double ux = 0.03, uy = -0.05;
  an::UnicyclePose start;
  start.x = 0.3;
  start.y = -0.2;
  start.phi = 2.0;
  double px0 = 0, py0 = 0;
  start.HandPoint(prof.look_ahead, &px0, &py0);
  double previous = 0;
  for (const double dt : {0.04, 0.02, 0.01, 0.005}) {
    INFO("dt = " << dt);
    an::UnicyclePose pose = start;
    const an::UnicycleCommand c = an::StepUnicycle(prof, ux, uy, dt, &pose);
    CHECK(!c.saturated);
    CHECK(c.applied == c.commanded);
    double px = 0, py = 0;
    pose.HandPoint(prof.look_ahead, &px, &py);
    const double err = std::hypot(px - (px0 + dt * ux), py - (py0 + dt * uy));
    CHECK(err < 5 * dt * dt * std::hypot(ux, uy) * std::hypot(ux, uy) / prof.look_ahead);
    if (previous > 0) CHECK(previous / err == Approx(4.0).epsilon(0.05));  // second order
    previous = err;
    // The exact arc: the instantaneous centre of rotation stays put, the heading turns by ω dt.
    const auto [v, w] = bc::hardware::HandPointToUnicycle(ux, uy, start.phi, prof.look_ahead);
    const double R = v / w;
    CHECK(pose.phi == Approx(start.phi + w * dt).epsilon(1e-15));
    CHECK(pose.x - R * std::sin(pose.phi) == Approx(start.x - R * std::sin(start.phi)).epsilon(1e-13));
    CHECK(pose.y + R * std::cos(pose.phi) == Approx(start.y + R * std::cos(start.phi)).epsilon(1e-13));
    // The commanded wheel speed is the larger wheel of WheelSpeeds.
    const auto [l, r] = bc::hardware::WheelSpeeds(v, w, prof.wheel_track);
    CHECK(c.commanded == std::max(std::abs(l), std::abs(r)));
  }
  // Straight ahead: u along the heading, a straight line of length ‖u‖ dt.
  {
    an::UnicyclePose pose;
    pose.phi = 0.0;
    const an::UnicycleCommand c = an::StepUnicycle(prof, 0.1, 0.0, 0.5, &pose);
    CHECK(pose.x == 0.05);
    CHECK(pose.y == 0.0);
    CHECK(pose.phi == 0.0);
    CHECK(c.commanded == Approx(0.1).epsilon(1e-15));
  }
  // Saturation: both wheels scaled, so ω/v (the curvature) is unchanged.
  {
    bc::RobotProfile slow = prof;
    slow.max_wheel_speed = 1e-3;
    an::UnicyclePose free_pose = start, slow_pose = start;
    const double dt = 0.0125;
    const an::UnicycleCommand cf = an::StepUnicycle(prof, ux, uy, dt, &free_pose);
    const an::UnicycleCommand cs = an::StepUnicycle(slow, ux, uy, dt, &slow_pose);
    CHECK(cs.saturated);
    CHECK(cs.commanded == cf.commanded);
    CHECK(cs.applied == Approx(1e-3).epsilon(1e-14));
    CHECK(cs.applied <= 1e-3 * (1 + 1e-15));
    const double turn_ratio = (slow_pose.phi - start.phi) / (free_pose.phi - start.phi);
    const double path_ratio = std::hypot(slow_pose.x - start.x, slow_pose.y - start.y) /
                              std::hypot(free_pose.x - start.x, free_pose.y - start.y);
    CHECK(turn_ratio == Approx(1e-3 / cf.commanded).epsilon(1e-12));
    CHECK(path_ratio == Approx(turn_ratio).epsilon(1e-4));  // a shorter piece of the same circle
  }
}

TEST_CASE("Validation of an ideal integrator: the forward-Euler references, then the continuous-time limit",
          "[analysis][hardware_validation]") {
  const bc::Formation f = Example("six_robots.json");
  const bc::Gains g = bc::ResolveGains(f);
  REQUIRE(g.T_bar);
  an::ValidationBounds bounds;
  bounds.final_error_tolerance = 1.0;
  bounds.gamma = 0.15;
  an::ValidationOptions o;
  o.runs = 3;
  o.threads = 2;
  // At the paper's 80 Hz, with and without latency: the same model as the
  // cancellation-free kernel (exact bearings need no noise draw: every run equal).
  // A latency beyond T: the controller sees the start only, u = k(t) F(δ(0)).
  for (const auto& [latency, D_expected] : {std::pair{0.0, 0}, std::pair{0.03, 3}, std::pair{40.0, 3200}}) {
    INFO("latency " << latency);
    bc::RobotProfile p = IdealIntegrator(80, g.T);
    p.latency = latency;
    const int D = p.delay_samples();
    CHECK(D == D_expected);
    const an::ValidationResult r = an::ValidateHardware(f, g, p, bounds, o);
    CHECK(r.samples == 2800);
    CHECK(r.delay_samples == D);
    const double reference = EulerReferenceFinalError(f, g, 80, D);
    for (const an::ValidationRun& run : r.outcomes) {
      CHECK(run.final_error == Approx(reference).epsilon(1e-9));
      CHECK(run.saturated_samples == 0);
      CHECK(run.final_error == r.outcomes[0].final_error);
    }
    CHECK(r.runs_hitting_limit == 0);
    if (D < r.samples) {
      CHECK(r.success_rate == 1.0);
      CHECK(r.min_distance > 0.15);
      CHECK(r.max_final_error < (*f.initial - f.target).norm());  // V does not increase
    }
    REQUIRE(r.worst_t.size() == 2800);
    CHECK(r.worst_t.back() == 2799 * (1.0 / 80));
    CHECK(r.worst_command == r.worst_applied);
    CHECK(*std::max_element(r.worst_command.begin(), r.worst_command.end()) == r.peak_command);
  }
  // The sampled system tends to the continuous one as the rate grows: error O(Δt).
  const bc::SpectrumResult spectrum = bc::ComputeSpectrum(f);
  an::SimulateOptions so;
  so.record = false;
  so.post_time = 0;
  const an::SimulationResult cont = an::Simulate(f, spectrum, so);
  o.runs = 1;
  const double e1 = an::ValidateHardware(f, g, IdealIntegrator(1000, g.T), bounds, o).outcomes[0].final_error;
  const double e2 = an::ValidateHardware(f, g, IdealIntegrator(2000, g.T), bounds, o).outcomes[0].final_error;
  INFO("continuous " << cont.delta_final << ", 1 kHz " << e1 << ", 2 kHz " << e2);
  CHECK(std::abs(e2 - cont.delta_final) < 1e-2 * cont.delta_final);
  CHECK(std::abs(e1 - cont.delta_final) / std::abs(e2 - cont.delta_final) == Approx(2.0).epsilon(0.1));
}

TEST_CASE("Validation of the Mona robots on six_robots.json: the any-state bound holds, a small one is falsified",
          "[analysis][hardware_validation]") {
  const bc::Formation f = Example("six_robots.json");
  const bc::Gains g = bc::ResolveGains(f);
  const bc::RobotProfile prof = Mona();
  // For every state and bearing error: ‖Σ_j P_ĝ g*‖ ≤ deg and wheel ≤ ‖u‖·WheelFactor.
  std::vector<int> degree(f.n(), 0);
  for (const bc::Edge& e : f.edges) ++degree[e.i], ++degree[e.j];
  int max_follower_degree = 0;
  for (const int i : f.followers()) max_follower_degree = std::max(max_follower_degree, degree[i]);
  const double any_state =
      bc::Schedule(g).max_gain<double>() * max_follower_degree * bc::hardware::WheelFactor<double>(prof);
  an::ValidationBounds bounds;
  // The §VI gains from the file's start end 0.0139 from p* even without noise
  // (the ideal-integrator case above), above the profile default 1 % of s* = 0.0075.
  bounds.final_error_tolerance = 0.02;
  bounds.gamma = 0.15;
  bounds.command_bound_any_state = any_state;
  an::ValidationOptions o;
  o.runs = 64;
  o.seed = 2024;
  const an::ValidationResult r = an::ValidateHardware(f, g, prof, bounds, o);
  INFO("success " << r.success_rate << ", max final error " << r.max_final_error << ", min distance " << r.min_distance
                  << ", peak " << r.peak_command << " of " << any_state << ", " << r.elapsed_s << " s on " << r.threads
                  << " threads");
  CHECK(r.runs == 64);
  CHECK(r.samples == 2800);
  CHECK(r.delay_samples == 1);
  CHECK(r.exceed_any_state_bound == 0);
  CHECK(r.exceed_model_bound == 0);  // infinite by default
  CHECK(r.peak_command <= any_state);
  CHECK(r.runs_hitting_limit == 0);
  CHECK(r.success_rate == 1.0);
  CHECK(r.min_distance > 0.15);
  for (int k = 0; k < 64; ++k) {
    const an::ValidationRun& run = r.outcomes[k];
    CHECK(run.seed == an::ValidationRunSeed(o.seed, k));
    CHECK(std::isfinite(run.final_error));
    CHECK(run.peak_command <= r.peak_command);
  }
  CHECK(r.outcomes[0].final_error != r.outcomes[1].final_error);  // the noise differs between runs
  CHECK(r.worst_seed == r.outcomes[r.worst_run].seed);
  CHECK(r.outcomes[r.worst_run].peak_command == r.peak_command);
  CHECK(*std::max_element(r.worst_command.begin(), r.worst_command.end()) == r.peak_command);

  // A bound below every run's peak is falsified in every run; one between them in some.
  double lowest = r.peak_command;
  for (const an::ValidationRun& run : r.outcomes) lowest = std::min(lowest, run.peak_command);
  an::ValidationBounds tight = bounds;
  tight.command_bound_any_state = 0.5 * lowest;
  tight.command_bound_model = 0.5 * (lowest + r.peak_command);
  const an::ValidationResult rt = an::ValidateHardware(f, g, prof, tight, o);
  CHECK(rt.exceed_any_state_bound == 64);
  CHECK(rt.exceed_model_bound >= 1);
  CHECK(rt.exceed_model_bound < 64);
  // The bounds only count: the runs are the same.
  for (int k = 0; k < 64; ++k) CHECK(SameRun(rt.outcomes[k], r.outcomes[k]));
  // A tolerance below every final error: no success.
  an::ValidationBounds strict = bounds;
  strict.final_error_tolerance = 0;
  CHECK(an::ValidateHardware(f, g, prof, strict, o).success_rate == 0.0);
}

TEST_CASE("Validation: a tiny speed limit saturates every run, the applied speed never exceeds it",
          "[analysis][hardware_validation]") {
  const bc::Formation f = Example("six_robots.json");
  const bc::Gains g = bc::ResolveGains(f);
  an::ValidationBounds bounds;
  bounds.final_error_tolerance = 0.0075;
  bounds.gamma = 0.15;
  an::ValidationOptions o;
  o.runs = 8;
  bc::RobotProfile slow = Mona();
  slow.max_wheel_speed = 1e-3;
  bc::RobotProfile crawl = IdealIntegrator(80, g.T);
  crawl.max_speed = 1e-3;
  crawl.bearing_noise = 0.005;
  crawl.noise_bound = 0.02;
  for (const bc::RobotProfile& p : {slow, crawl}) {
    INFO(bc::ToString(p.model));
    const an::ValidationResult r = an::ValidateHardware(f, g, p, bounds, o);
    CHECK(r.runs_hitting_limit == 8);
    CHECK(r.peak_command > 1e-3);
    CHECK(r.success_rate == 0.0);  // 35 s at 1 mm/s do not reach the target
    long total = 0;
    for (const an::ValidationRun& run : r.outcomes) {
      CHECK(run.saturated_samples > 0);
      CHECK(run.saturated_samples <= 4L * r.samples);  // four followers
      total += run.saturated_samples;
    }
    CHECK(r.saturated_samples == total);
    CHECK(*std::max_element(r.worst_applied.begin(), r.worst_applied.end()) <= 1e-3 * (1 + 1e-12));
    for (size_t k = 0; k < r.worst_t.size(); ++k) CHECK(r.worst_applied[k] <= r.worst_command[k]);
  }
}

TEST_CASE("Validation results do not depend on the thread count (2D unicycles, 3D integrators)",
          "[analysis][hardware_validation]") {
  const bc::Formation six = Example("six_robots.json");
  const bc::Formation cube = Example("cube_leaders_near.json");
  bc::Gains gc = bc::ResolveGains(cube);
  gc.T_bar = 62;
  bc::RobotProfile quad = IdealIntegrator(100, gc.T);
  quad.max_speed = 8;
  quad.bearing_noise = 0.002;
  quad.noise_bound = 0.008;
  quad.latency = 0.01;
  an::ValidationBounds bounds;
  bounds.final_error_tolerance = 0.02;
  bounds.gamma = 1.0;
  an::ValidationOptions o;
  o.runs = 6;
  o.seed = 99;
  o.threads = 1;
  const an::ValidationResult c1 = an::ValidateHardware(cube, gc, quad, bounds, o);
  o.threads = 2;
  const an::ValidationResult c2 = an::ValidateHardware(cube, gc, quad, bounds, o);
  o.threads = 5;
  const an::ValidationResult c5 = an::ValidateHardware(cube, gc, quad, bounds, o);
  CHECK(c1.threads == 1);
  CHECK(c2.threads == 2);
  CheckIdentical(c1, c2);
  CheckIdentical(c1, c5);
  CHECK(c1.min_distance > 1.0);
  CHECK(std::isfinite(c1.max_final_error));

  bounds.gamma = 0.15;
  bounds.final_error_tolerance = 0.0075;
  o.threads = 1;
  const an::ValidationResult u1 = an::ValidateHardware(six, bc::ResolveGains(six), Mona(), bounds, o);
  o.threads = 3;
  const an::ValidationResult u3 = an::ValidateHardware(six, bc::ResolveGains(six), Mona(), bounds, o);
  CheckIdentical(u1, u3);
  // Another seed, other runs.
  o.seed = 100;
  const an::ValidationResult other = an::ValidateHardware(six, bc::ResolveGains(six), Mona(), bounds, o);
  CHECK(other.outcomes[0].seed != u1.outcomes[0].seed);
  CHECK(other.outcomes[0].final_error != u1.outcomes[0].final_error);
}
