// Tests of lib/gain_schedule.h: μ and μ̇/μ of (3) and (23) at chosen times.
#include "lib/gain_schedule.h"

#include <cmath>

#include <catch2/catch.hpp>

using bearing_cert::Gains;
using bearing_cert::Schedule;

namespace {

Schedule Paper3() {  // §V: a = 0.2, b = 5, h = 5, T = 4; here t0 = 1
  Schedule s;
  s.g.a = 0.2;
  s.g.b = 5;
  s.g.h = 5;
  s.g.T = 4;
  s.t0 = 1;
  return s;
}

Schedule Paper23() {  // §VI: a = 0.12, b = 0.3, h = 2, T = 35, T̄ = 35.4; t0 = 0
  Schedule s;
  s.g.a = 0.12;
  s.g.b = 0.3;
  s.g.h = 2;
  s.g.T = 35;
  s.g.T_bar = 35.4;
  s.t0 = 0;
  return s;
}

}  // namespace

TEST_CASE("schedule (3): μ = T^h/(t0+T−t)^h, μ̇/μ = h/(t0+T−t)", "[lib][gain_schedule]") {
  const Schedule s = Paper3();
  CHECK(s.horizon() == 4);
  // At t0: μ = 1, μ̇/μ = h/T = 5/4.
  CHECK(s.mu(1.0) == 1.0);
  CHECK(s.mu_dot_over_mu(1.0) == 1.25);
  // Half-way (t = 3): μ = (4/2)^5 = 32, μ̇/μ = 5/2.
  CHECK(s.mu(3.0) == Approx(32.0).epsilon(1e-15));
  CHECK(s.mu_dot_over_mu(3.0) == 2.5);
  CHECK(s.gain(3.0) == Approx(0.2 + 5 * 2.5).epsilon(1e-15));
  // t = 4.6: t0 + T − t = 0.4: μ = 10^5, μ̇/μ = 12.5.
  CHECK(s.mu(4.6) == Approx(1e5).epsilon(1e-12));
  CHECK(s.mu_dot_over_mu(4.6) == Approx(12.5).epsilon(1e-13));
  // At and after t0 + T: μ = 1, μ̇ = 0; before t0: μ = 1, μ̇ = 0.
  CHECK(s.mu(5.0) == 1.0);
  CHECK(s.mu_dot_over_mu(5.0) == 0.0);
  CHECK(s.mu(9.0) == 1.0);
  CHECK(s.mu(0.5) == 1.0);
  CHECK(s.mu_dot_over_mu(0.5) == 0.0);
  CHECK(s.gain(7.0) == 0.2);
}

TEST_CASE("schedule (23): finite gain, μ constant after t0 + T", "[lib][gain_schedule]") {
  const Schedule s = Paper23();
  CHECK(s.horizon() == 35.4);
  CHECK(s.mu(0.0) == 1.0);
  CHECK(s.mu_dot_over_mu(0.0) == Approx(2 / 35.4).epsilon(1e-15));
  // t = 10: μ = (35.4/25.4)^2, μ̇/μ = 2/25.4.
  CHECK(s.mu(10.0) == Approx(std::pow(35.4 / 25.4, 2)).epsilon(1e-14));
  CHECK(s.mu_dot_over_mu(10.0) == Approx(2 / 25.4).epsilon(1e-14));
  // Just before T the gain is large but finite: μ̇/μ → h/(T̄ − T) = 2/0.4 = 5.
  CHECK(s.mu_dot_over_mu(35.0 - 1e-9) == Approx(5.0).epsilon(1e-8));
  CHECK(s.gain(35.0 - 1e-9) == Approx(0.12 + 0.3 * 5).epsilon(1e-8));
  // At and after T: μ frozen at (35.4/0.4)^2 = 88.5² = 7832.25, μ̇ = 0.
  CHECK(s.mu(35.0) == Approx(7832.25).epsilon(1e-12));
  CHECK(s.mu(100.0) == Approx(7832.25).epsilon(1e-12));
  CHECK(s.mu_dot_over_mu(35.0) == 0.0);
  CHECK(s.gain(50.0) == 0.12);
}

TEST_CASE("μ̇/μ is the derivative of ln μ", "[lib][gain_schedule]") {
  for (const Schedule& s : {Paper3(), Paper23()}) {
    for (double frac : {0.1, 0.5, 0.9}) {
      const double t = s.t0 + frac * s.g.T;
      const double hstep = 1e-5;
      const double fd = (std::log(s.mu(t + hstep)) - std::log(s.mu(t - hstep))) / (2 * hstep);
      INFO("t = " << t);
      CHECK(s.mu_dot_over_mu(t) == Approx(fd).epsilon(1e-8));
    }
  }
}

TEST_CASE("the s = ln μ form agrees with μ in t", "[lib][gain_schedule][s_form]") {
  for (const Schedule& s : {Paper3(), Paper23()}) {
    const double H = s.horizon();
    for (double frac : {0.0, 1e-6, 0.1, 0.5, 0.9, 0.999}) {
      const double tau = frac * s.g.T;
      const double t = s.t0 + tau;
      const double sv = s.s_of_tau(tau);
      INFO("T_bar " << s.hardware() << ", tau = " << tau);
      // s = ln μ(t), and τ(s) inverts it.
      CHECK(sv == Approx(std::log(s.mu(t))).epsilon(1e-13).margin(1e-15));
      CHECK(s.tau_of_s(sv) == Approx(tau).epsilon(1e-14).margin(1e-300));
      // t0+T − t, ln(μ̇/μ), c = dt/ds·k = k/(μ̇/μ) and ln k at s.
      CHECK(s.t_remaining_of_s(sv) == Approx(s.g.T - tau).epsilon(1e-12));
      CHECK(s.log_mu_dot_over_mu_of_s(sv) == Approx(std::log(s.mu_dot_over_mu(t))).epsilon(1e-13));
      CHECK(s.c_of_s(sv) == Approx(s.gain(t) / s.mu_dot_over_mu(t)).epsilon(1e-13));
      CHECK(s.log_gain_of_s(sv) == Approx(std::log(s.gain(t))).epsilon(1e-13));
      // dτ/ds = 1/(μ̇/μ).
      const double ds = 1e-6;
      const double dtau = (s.tau_of_s(sv + ds) - s.tau_of_s(sv > ds ? sv - ds : 0.0)) / (sv > ds ? 2 * ds : ds);
      CHECK(dtau == Approx(std::exp(-s.log_mu_dot_over_mu_of_s(sv))).epsilon(1e-6));
    }
    // At t0: s = 0, τ = 0, the gain is initial_gain = a + bh/H.
    CHECK(s.s_of_tau(0.0) == 0.0);
    CHECK(s.tau_of_s(0.0) == 0.0);
    CHECK(s.initial_gain<double>() == s.g.a + s.g.b * s.g.h / H);
    CHECK(s.initial_gain<double>() == Approx(s.gain(s.t0)).epsilon(1e-15));
  }
}

TEST_CASE("the s-form ends: s_T, y_min and the largest gain", "[lib][gain_schedule][s_form]") {
  const Schedule s3 = Paper3();
  CHECK(std::isinf(s3.s_at_T()));
  CHECK(std::isinf(s3.max_gain<double>()));
  CHECK(s3.y_min<double>() == 0.0);
  // Under (3) the time left keeps its relative precision where t itself has none:
  // at s = 200, t0+T − t = T e^{−s/h} ≈ 1.7e-17, far below the ulp of t ≈ 5.
  CHECK(s3.t_remaining_of_s(200.0) == Approx(4 * std::exp(-40.0)).epsilon(1e-14));
  CHECK(s3.t_remaining_of_s(200.0) > 0);
  CHECK(s3.tau_of_s(200.0) == 4.0);  // rounded to T: why t_remaining_of_s exists

  const Schedule s23 = Paper23();
  // s_T = ln μ(t0+T) = h ln(T̄/(T̄ − T)) = 2 ln 88.5.
  CHECK(s23.s_at_T() == Approx(2 * std::log(88.5)).epsilon(1e-14));
  CHECK(s23.tau_of_s(s23.s_at_T()) == Approx(35.0).epsilon(1e-14));
  CHECK(std::abs(s23.t_remaining_of_s(s23.s_at_T())) <= 1e-13);
  CHECK(s23.y_min<double>() == Approx(1 - 35 / 35.4).epsilon(1e-15));
  // a + bh/(T̄ − T) = 0.12 + 0.3·2/0.4 = 1.62, the gain just before T.
  CHECK(s23.max_gain<double>() == Approx(1.62).epsilon(1e-14));
  CHECK(std::exp(s23.log_gain_of_s(s23.s_at_T())) == Approx(1.62).epsilon(1e-12));
}
