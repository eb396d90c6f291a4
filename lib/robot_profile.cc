#include "lib/robot_profile.h"

#include <cmath>
#include <set>

#include <gmpxx.h>

#include "lib/errors.h"
#include "lib/internal/format.h"
#include "lib/internal/strict_json.h"
#include "lib/sha256.h"

namespace bearing_cert {
namespace {

using internal::json;

constexpr long long kMaxProfileBytes = 1 << 20;
constexpr int kMaxProfileDepth = 8;

class ProfileParser {
 public:
  explicit ProfileParser(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& msg) const {
    throw InputError(source_ + ": " + key + ": " + msg);
  }
  [[noreturn]] void Fail(const std::string& key, const json& v, const std::string& rule) const {
    Fail(key, internal::ShowJson(v) + ": " + rule);
  }

  double Number(const std::string& key, const json& v) const {
    if (!v.is_number()) Fail(key, v, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(key, v, "must be a finite number");
    return x;
  }
  double Positive(const std::string& key, const json& v) const {
    const double x = Number(key, v);
    if (!(x > 0)) Fail(key, v, "must be > 0");
    return x;
  }
  double NonNegative(const std::string& key, const json& v) const {
    const double x = Number(key, v);
    if (!(x >= 0)) Fail(key, v, "must be >= 0");
    return x;
  }

  // A positive value within a physical range, so that every derived quantity
  // (sample period, wheel factor, k_max · Δt) stays a finite double.
  double InRange(const std::string& key, const json& v, double lo, double hi, const char* unit) const {
    const double x = Positive(key, v);
    if (x < lo || x > hi) Fail(key, v, "must be in [" + internal::Num(lo) + ", " + internal::Num(hi) + "] " + unit);
    return x;
  }

  const json& Required(const json& root, const char* key, const char* why) const {
    if (!root.contains(key)) Fail(key, std::string("is missing: ") + why);
    return root[key];
  }

  GainRange Range(const std::string& key, const json& v) const {
    if (!v.is_array() || v.size() != 2) Fail(key, v, "must be an array [lo, hi] of two numbers");
    GainRange r{InRange(key + "[0]", v[0], 1e-12, 1e12, "(the search works within these)"),
                InRange(key + "[1]", v[1], 1e-12, 1e12, "(the search works within these)")};
    if (!(r.lo <= r.hi)) Fail(key, v, "must have lo <= hi");
    return r;
  }

  RobotProfile Parse(const json& root) const {
    if (!root.is_object()) Fail("(top level)", root, "must be a JSON object");
    static const std::set<std::string> kKeys{
        "name",          "model",       "look_ahead", "wheel_track", "max_wheel_speed", "max_speed", "control_rate",
        "bearing_noise", "noise_bound", "latency",    "T",           "final_error",     "bounds"};
    for (auto it = root.begin(); it != root.end(); ++it)
      if (!kKeys.count(it.key()))
        Fail(internal::PrintableKey(it.key()),
             "unknown key: allowed keys are name, model, look_ahead, wheel_track, max_wheel_speed, max_speed, "
             "control_rate, bearing_noise, noise_bound, latency, T, final_error, bounds");
    RobotProfile p;
    if (root.contains("name")) {
      if (!root["name"].is_string()) Fail("name", root["name"], "must be a string");
      p.name = root["name"].get<std::string>();
    }
    const json& model = Required(root, "model", "give \"unicycle\" or \"single-integrator\"");
    if (model == "unicycle") {
      p.model = RobotModel::kUnicycle;
    } else if (model == "single-integrator") {
      p.model = RobotModel::kSingleIntegrator;
    } else {
      Fail("model", model, "must be \"unicycle\" or \"single-integrator\"");
    }
    const char* unicycle_only[] = {"look_ahead", "wheel_track", "max_wheel_speed"};
    if (p.unicycle()) {
      p.look_ahead = InRange("look_ahead", Required(root, "look_ahead", "a unicycle needs the hand-point distance (m)"),
                             1e-6, 1e3, "m");
      p.wheel_track =
          InRange("wheel_track", Required(root, "wheel_track", "a unicycle needs the wheel track (m)"), 1e-6, 1e3, "m");
      p.max_wheel_speed =
          InRange("max_wheel_speed", Required(root, "max_wheel_speed", "a unicycle needs its wheel speed limit (m/s)"),
                  1e-9, 1e6, "m/s");
      if (root.contains("max_speed"))
        Fail("max_speed", "applies to model \"single-integrator\"; a unicycle gives max_wheel_speed");
    } else {
      p.max_speed = InRange("max_speed", Required(root, "max_speed", "a single integrator needs its speed limit (m/s)"),
                            1e-9, 1e6, "m/s");
      for (const char* k : unicycle_only)
        if (root.contains(k)) Fail(k, "applies to model \"unicycle\" only");
    }
    p.control_rate =
        InRange("control_rate", Required(root, "control_rate", "give the control rate (Hz)"), 1e-3, 1e6, "Hz");
    p.bearing_noise = NonNegative("bearing_noise",
                                  Required(root, "bearing_noise", "give the bearing noise's standard deviation (rad)"));
    if (p.bearing_noise >= M_PI / 8)
      Fail("bearing_noise", root["bearing_noise"],
           "must be < pi/8 rad (the default bound 4 sigma must stay below pi/2)");
    if (root.contains("noise_bound")) {
      p.noise_bound = NonNegative("noise_bound", root["noise_bound"]);
      if (!(p.noise_bound < M_PI / 2)) Fail("noise_bound", root["noise_bound"], "must be < pi/2 rad");
      p.noise_bound_given = true;
    } else {
      p.noise_bound = 4 * p.bearing_noise;
    }
    p.latency = root.contains("latency") ? NonNegative("latency", root["latency"]) : 0.0;
    p.T = InRange("T", Required(root, "T", "give the required settling time T (s)"), 1e-6, 1e9, "s");
    if (p.latency * p.control_rate > 1e6)
      Fail("latency", root["latency"], "is more than 10^6 control periods: check its unit (s)");
    if (p.T * p.control_rate > 1e9)
      Fail("T", root["T"], "is more than 10^9 control periods: check its unit (s) and control_rate (Hz)");
    if (root.contains("final_error")) p.final_error = Positive("final_error", root["final_error"]);
    if (root.contains("bounds")) {
      const json& b = root["bounds"];
      if (!b.is_object()) Fail("bounds", b, "must be an object with keys a, b, h, T_bar");
      for (auto it = b.begin(); it != b.end(); ++it) {
        const std::string key = "bounds." + internal::PrintableKey(it.key());
        if (it.key() != "a" && it.key() != "b" && it.key() != "h" && it.key() != "T_bar")
          Fail(key, "unknown key: allowed keys are a, b, h, T_bar");
        const GainRange r = Range(key, it.value());
        if (it.key() == "a") {
          p.a_bounds = r;
        } else if (it.key() == "b") {
          p.b_bounds = r;
        } else if (it.key() == "h") {
          p.h_bounds = r;
        } else if (it.key() == "T_bar") {
          if (!(r.hi > p.T)) Fail(key, it.value(), "must allow T_bar > T = " + internal::Num(p.T));
          p.T_bar_bounds = r;
        } else {
          Fail(key, "unknown key: allowed keys are a, b, h, T_bar");
        }
      }
    }
    return p;
  }

 private:
  std::string source_;
};

}  // namespace

int DelaySamples(double latency, double rate) {
  const mpq_class x = mpq_class(latency) * mpq_class(rate);  // exact: no rounding
  mpz_class nearest, up;
  const mpq_class half = x + mpq_class(1, 2);
  mpz_fdiv_q(nearest.get_mpz_t(), half.get_num_mpz_t(), half.get_den_mpz_t());  // floor(x + 1/2)
  mpz_cdiv_q(up.get_mpz_t(), x.get_num_mpz_t(), x.get_den_mpz_t());             // ceil(x)
  const mpq_class off = abs(x - mpq_class(nearest));
  const mpz_class& D = off <= mpq_class(kWholePeriodTolerance) ? nearest : up;
  return static_cast<int>(D.get_si());
}

int RobotProfile::delay_samples() const { return DelaySamples(latency, control_rate); }

RobotProfile ParseRobotProfile(const std::string& text, const std::string& source) {
  return ProfileParser(source).Parse(internal::ParseStrictJson(text, source, kMaxProfileDepth, "a robot profile"));
}

ProfileSource LoadRobotProfile(const std::string& path) {
  ProfileSource s;
  s.path = path;
  const std::string bytes = internal::ReadInputBytes(path, kMaxProfileBytes, "robot profile");
  s.sha256 = Sha256Hex(bytes);
  s.profile = ParseRobotProfile(bytes, path);
  return s;
}

const char* ToString(RobotModel m) { return m == RobotModel::kUnicycle ? "unicycle" : "single-integrator"; }

}  // namespace bearing_cert
