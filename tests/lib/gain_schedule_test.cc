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
