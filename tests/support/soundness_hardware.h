// The soundness harness for robot profiles and the hardware requirements
// (issue 21): random profiles at the extremes (rates from 1e-3 to 1e6 Hz,
// latencies on and next to whole periods, noise 0, limits at the edge of
// the parser's range), random gains of schedule (23) on small formations
// (leaderless ones certified for the retargeted target p*', as `hardware`
// does), each certified by CertifyHardware — no gain search, so that a case
// costs milliseconds. Every certified bound is checked against its exact or
// 50-digit value (tests/support/high_precision.h), the delay D against an
// exact-rational reference, and no requirement may be verified when its
// exact value fails it.
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gmpxx.h>
#include <nlohmann/json.hpp>
#include <rapidcheck.h>

#include "lib/errors.h"
#include "lib/formation_io.h"
#include "lib/robot_profile.h"
#include "lib/spectrum.h"
#include "tests/support/high_precision.h"
#include "verify/certify.h"
#include "verify/hardware.h"

namespace bc_test {

/// A formation, a robot profile (as the JSON text the parser read) and gains.
struct HardwareCase {
  bearing_cert::Formation f;
  std::string profile_json;
  bearing_cert::RobotProfile profile;
  bearing_cert::Gains gains;
  std::string kind;
};

inline void showValue(const HardwareCase& c, std::ostream& os) {
  os.precision(17);
  os << "kind " << c.kind << "\nprofile " << c.profile_json << "\ngains a = " << c.gains.a << ", b = " << c.gains.b
     << ", h = " << c.gains.h << ", T = " << c.gains.T << ", T_bar = " << *c.gains.T_bar << "\n"
     << bearing_cert::FormationToJson(c.f);
}

namespace hardware_internal {

using bearing_cert::Edge;
using bearing_cert::Formation;
using bearing_cert::VecX;

/// A log-uniform double in [lo, hi].
inline rc::Gen<double> LogUniform(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange(0, 1 << 20), [lo, hi](int k) {
    return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * (k / double(1 << 20)));
  });
}

inline std::vector<Edge> Complete(int n) {
  std::vector<Edge> e;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) e.push_back({i, j});
  return e;
}

/// Small rigid targets: a square, a triangle with two leaders, the six
/// robots' hexagon with two leaders, a tetrahedron.
inline Formation Base(int which) {
  Formation f;
  switch (which) {
    case 0:
      f.d = 2;
      f.target = (VecX(8) << 0, 0, 1, 0, 1, 1, 0, 1).finished();
      f.edges = Complete(4);
      break;
    case 1:
      f.d = 2;
      f.target = (VecX(6) << 0, 0, 1, 0, 0.5, 0.8).finished();
      f.edges = Complete(3);
      f.leaders = {0, 1};
      break;
    case 2: {
      f.d = 2;
      f.target = VecX(12);
      for (int i = 0; i < 6; ++i) {
        f.target[2 * i] = 0.75 * std::cos(i * M_PI / 3);
        f.target[2 * i + 1] = 0.75 * std::sin(i * M_PI / 3);
      }
      for (int i = 0; i < 6; ++i) f.edges.push_back({i, (i + 1) % 6});
      f.edges.push_back({0, 3});
      f.edges.push_back({1, 4});
      f.edges.push_back({2, 5});
      f.leaders = {0, 1};
      break;
    }
    default:
      f.d = 3;
      f.target = (VecX(12) << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1).finished();
      f.edges = Complete(4);
      break;
  }
  f.name = "hardware-harness";
  return f;
}

}  // namespace hardware_internal

inline rc::Gen<HardwareCase> GenHardwareCase() {
  using namespace hardware_internal;
  return rc::gen::exec([] {
    HardwareCase c;
    Formation f = Base(*rc::gen::inRange(0, 4));
    const int d = f.d, n = f.n();
    // The start: the target moved a little (leaders stay), and, leaderless,
    // also scaled and shifted so that p*' is far from p*.
    const double spread = *rc::gen::element(1e-6, 1e-3, 0.05, 0.2);
    const std::vector<bool> leader = f.leader_mask();
    VecX p0 = f.target;
    for (int i = 0; i < n; ++i)
      if (!leader[i])
        for (int k = 0; k < d; ++k) p0[i * d + k] += spread * (*rc::gen::inRange(-1000, 1001) / 1000.0);
    if (!f.leader_follower() && *rc::gen::arbitrary<bool>()) {
      const double s = *LogUniform(1e-3, 1e3), shift = *rc::gen::element(0.0, 0.1, 1e3);
      for (Eigen::Index i = 0; i < p0.size(); ++i) p0[i] = s * p0[i] + shift;
    }
    f.initial = p0;
    f.gamma = 1e-3 * *LogUniform(1e-3, 1.0);

    // The profile, at the extremes of the parser's ranges.
    nlohmann::json p;
    const bool unicycle = d == 2 && *rc::gen::arbitrary<bool>();
    p["model"] = unicycle ? "unicycle" : "single-integrator";
    const double limit = *rc::gen::element(1e-9, 1e6, *LogUniform(1e-9, 1e6));
    if (unicycle) {
      p["look_ahead"] = *rc::gen::element(1e-6, 1e3, *LogUniform(1e-6, 1e3));
      p["wheel_track"] = *rc::gen::element(1e-6, 1e3, *LogUniform(1e-6, 1e3));
      p["max_wheel_speed"] = limit;
    } else {
      p["max_speed"] = limit;
    }
    const double rate = *rc::gen::element(1e-3, 1e6, 80.0, 100.0, *LogUniform(1e-3, 1e6));
    p["control_rate"] = rate;
    // Latency: none, a whole number of periods, or next to one by an offset
    // around the 1e-9 of the rule (and the old relative rule's 1e-9·N).
    const int mode = *rc::gen::inRange(0, 4);
    if (mode > 0) {
      const double N = *rc::gen::element(0.0, 1.0, 2.0, 7.0, 500000.0, 999999.0);
      const double off = mode == 1 ? 0.0
                         : mode == 2
                             ? *rc::gen::element(1e-9, -1e-9, 0.9e-9, -0.9e-9, 1.1e-9, -1.1e-9, 4e-4, -4e-4, 1e-12)
                             : *rc::gen::element(0.5, 0.25, 1e-6);
      const double latency = (N + off) / rate;
      if (latency >= 0 && latency * rate <= 1e6) p["latency"] = latency;
    }
    p["bearing_noise"] = *rc::gen::element(0.0, 0.0, 1e-9, 0.002, 0.39);
    if (*rc::gen::arbitrary<bool>()) p["noise_bound"] = *rc::gen::element(0.0, 1e-12, 0.01, 1.57);
    const double T = *rc::gen::element(1e-6, 1.0, 35.0, *LogUniform(1e-6, 1e9));
    RC_PRE(T * rate <= 1e9);
    p["T"] = T;
    if (*rc::gen::arbitrary<bool>()) p["final_error"] = *LogUniform(1e-9, 1e3);
    c.profile_json = p.dump();
    try {
      c.profile = bearing_cert::ParseRobotProfile(c.profile_json, "harness.profile.json");
    } catch (const bearing_cert::InputError&) {
      RC_DISCARD("not a valid profile");
    }

    // Gains of schedule (23), T from the profile.
    c.gains.a = *LogUniform(1e-4, 1e2);
    c.gains.b = *LogUniform(1e-4, 1e6);
    c.gains.h = *LogUniform(0.5, 20.0);
    c.gains.T = T;
    c.gains.T_bar = T * (1 + *LogUniform(1e-4, 10.0));
    RC_PRE(*c.gains.T_bar > T);
    f.gains = bearing_cert::GainSpec{c.gains.a, c.gains.b, c.gains.h, c.gains.T, c.gains.T_bar};
    c.f = f;
    c.kind = std::string(f.leader_follower() ? "leaders" : "leaderless (p*')") + ", " + (unicycle ? "unicycle" : "SI") +
             ", latency mode " + std::to_string(mode) + (c.profile.bearing_noise == 0 ? ", noise 0" : "");
    return c;
  });
}

namespace hardware_internal {

/// D by the rule, on the exact rationals: the whole number within the
/// double nearest 1e-9 of latency·rate, else its ceiling.
inline long ExactDelay(double latency, double rate) {
  const mpq_class x = mpq_class(latency) * mpq_class(rate), tol(1e-9);
  mpz_class fl;
  mpz_fdiv_q(fl.get_mpz_t(), x.get_num_mpz_t(), x.get_den_mpz_t());
  if (x - mpq_class(fl) <= tol) return fl.get_si();
  return fl.get_si() + 1;  // within tol above: fl + 1; otherwise the ceiling, also fl + 1
}

inline bool In(const bearing_cert::Interval& iv, const Big& x) {
  const Big slack = abs(x) * Big(1e-40) + Big(1e-300);
  return Big(iv.lower()) - slack <= x && x <= Big(iv.upper()) + slack;
}

inline std::string Show(const bearing_cert::Interval& iv) {
  std::ostringstream os;
  os.precision(17);
  os << "[" << iv.lower() << ", " << iv.upper() << "]";
  return os.str();
}

}  // namespace hardware_internal

/// Every violation of a case (empty: sound).
inline std::vector<std::string> HardwareViolations(const HardwareCase& hc) {
  namespace bc = bearing_cert;
  using bc::Verdict;
  using hardware_internal::In;
  using hardware_internal::Show;
  std::vector<std::string> bad;
  const bc::Formation& f = hc.f;
  const bc::RobotProfile& pr = hc.profile;
  const int d = f.d, n = f.n();
  const bool lf = f.leader_follower();
  bc::HardwareCertificate hw;
  try {
    const bc::SpectrumResult s = bc::ComputeSpectrum(f);
    bc::CertifyOptions co;
    co.retarget = !lf;
    hw = bc::CertifyHardware(f, hc.gains, *f.gamma, pr, bc::Certify(f, s, co));
  } catch (const std::exception& e) {
    bad.push_back(std::string("unexpected error: ") + e.what());
    return bad;
  }
  const bc::HardwareBounds& B = hw.bounds;
  auto check_in = [&](const char* what, const bc::Interval& iv, const Big& x) {
    if (!In(iv, x)) bad.push_back(std::string(what) + " " + Show(iv) + " misses its 50-digit value " + Str(x));
  };

  // The delay, exactly.
  const long D = hardware_internal::ExactDelay(pr.latency, pr.control_rate);
  if (B.delay_samples != D)
    bad.push_back("delay D = " + std::to_string(B.delay_samples) + ", the exact rule gives " + std::to_string(D));

  // The target certified for: p* with leaders, p*' leaderless.
  const std::vector<Big> p0 = ToBig(*f.initial), ps = ToBig(f.target);
  const Big rho = lf ? Big(1) : HpScale(d, p0) / HpScale(d, ps);
  const std::vector<Big> pt = lf ? ps : HpNormalisedStart(d, ps, p0);  // centroid(p0) + rho (p* - centroid(p*))
  const bc::CertifyResult& cert = hw.certificate;
  if (cert.retargeted != !lf) bad.push_back("retargeted is " + std::to_string(cert.retargeted));
  if (!lf) check_in("s0/s*", cert.retarget_scale, rho);

  // Bounds of the deployment.
  const Big a(hc.gains.a), b(hc.gains.b), h(hc.gains.h), T(hc.gains.T), Tb(*hc.gains.T_bar);
  const Big kmax = a + b * h / (Tb - T);
  check_in("k_max", B.k_max, kmax);
  Big c = 1;
  if (pr.unicycle()) {
    const Big r = Big(pr.wheel_track) / (2 * Big(pr.look_ahead));
    c = sqrt(1 + r * r);
  }
  check_in("wheel factor", B.wheel_factor, c);
  const std::vector<bool> leader = f.leader_mask();
  std::vector<Big> all(n, Big(0)), moving(n, Big(0));
  std::vector<int> degree(n, 0);
  for (const bc::Edge& e : f.edges) {
    Big ee = 0;
    for (int k = 0; k < d; ++k) ee += (pt[e.j * d + k] - pt[e.i * d + k]) * (pt[e.j * d + k] - pt[e.i * d + k]);
    const Big w = 1 / sqrt(ee);
    all[e.i] += w;
    all[e.j] += w;
    ++degree[e.i];
    ++degree[e.j];
    if (!leader[e.j]) moving[e.i] += w;
    if (!leader[e.i]) moving[e.j] += w;
  }
  Big lambda_bar = 0;
  int deg = 0;
  for (int i = 0; i < n; ++i)
    if (!leader[i]) {
      lambda_bar = std::max(lambda_bar, all[i] + moving[i]);
      deg = std::max(deg, degree[i]);
    }
  check_in("lambda_max bound (Gershgorin, of the certified target)", B.lambda_max, lambda_bar);
  if (B.degree_max != deg) bad.push_back("deg_max " + std::to_string(B.degree_max) + " != " + std::to_string(deg));
  const Big dt = 1 / Big(pr.control_rate), eta(pr.noise_bound), limit(pr.speed_limit());
  check_in("sample period", B.sample_period, dt);
  check_in("command_any_state", B.command_any_state, c * kmax * deg);
  check_in("noise_command", B.noise_command, c * kmax * deg * eta);

  // The certificate's scalars for the certified target.
  Big dd = 0;
  for (size_t i = 0; i < p0.size(); ++i) dd += (p0[i] - pt[i]) * (p0[i] - pt[i]);
  const Big delta0 = sqrt(dd), s_t = HpScale(d, pt);
  check_in("||delta(t0)|| (to the certified target)", cert.scalars.delta0, delta0);
  check_in("s of the certified target", cert.scalars.s_star, s_t);
  check_in("d*_min of the certified target", cert.scalars.dmin, HpMinDistance(d, pt));
  const Big tol = pr.final_error ? Big(*pr.final_error) : s_t / 100;
  if (Big(B.final_error_tolerance) > tol)
    bad.push_back("final_error tolerance " + Str(Big(B.final_error_tolerance)) + " above 1 % of s = " + Str(tol));

  // No requirement verified when its exact value fails it.
  for (const bc::HardwareRequirement& q : hw.requirements) {
    if (q.verdict != Verdict::kVerified) continue;
    if (q.name == "sampled_data") {
      const Big lhs = dt * kmax * lambda_bar, rhs = D == 0 ? Big(2) : 1 / Big(D);
      check_in("sampled_data lhs", q.lhs, lhs);
      check_in("sampled_data rhs", q.rhs, rhs);
      if (!(lhs < rhs)) bad.push_back("sampled_data verified, but exactly " + Str(lhs) + " >= " + Str(rhs));
    } else if (q.name == "noise_at_target") {
      if (!(c * kmax * deg * eta <= limit)) bad.push_back("noise_at_target verified, but exactly it exceeds the limit");
    } else if (q.name == "peak_speed" || q.name == "peak_wheel_speed") {
      const bool any_state =
          q.lhs.lower() == B.command_any_state.lower() && q.lhs.upper() == B.command_any_state.upper();
      if (any_state && !(c * kmax * deg <= limit))
        bad.push_back(q.name + " verified on the any-state bound, but exactly it exceeds the limit");
      if (q.lhs.upper() > limit) bad.push_back(q.name + " verified with its bound above the limit");
    } else if (q.name == "centroid" || q.name == "scale") {
      if (lf) bad.push_back(q.name + " verified with leaders");
    }
  }
  // A refuted noise requirement: one bearing off by eta drives c k_max sin(eta) > limit.
  if (const bc::HardwareRequirement* q = hw.Find("noise_at_target"))
    if (q->verdict == Verdict::kRefuted && !(c * kmax * sin(eta) > limit))
      bad.push_back("noise_at_target refuted, but exactly c k_max sin(eta) <= limit");
  return bad;
}

}  // namespace bc_test
