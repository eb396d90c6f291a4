// Tests of lib/robot_profile.h: the bundled profiles, the defaults, every field,
// and every rule of the profile format as a one-line InputError that starts
// with the source name and names the key and the rule.
#include "lib/robot_profile.h"

#include <cmath>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "lib/errors.h"
#include "lib/hardware.h"

using namespace bearing_cert;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

json Unicycle() {
  return json::parse(R"({"model": "unicycle", "look_ahead": 0.05, "wheel_track": 0.08, "max_wheel_speed": 0.2,
                         "control_rate": 80, "bearing_noise": 0.005, "T": 35})");
}
json SingleIntegrator() {
  return json::parse(R"({"model": "single-integrator", "max_speed": 8, "control_rate": 100,
                         "bearing_noise": 0.002, "T": 60})");
}

RobotProfile Parse(const json& j) { return ParseRobotProfile(j.dump(), "in.json"); }

// The message of the InputError thrown for text (fails the test if none).
std::string ErrorOf(const std::string& text, const std::string& source = "in.json") {
  try {
    ParseRobotProfile(text, source);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("wrong exception type: " << e.what());
  }
  FAIL("no InputError for: " << text);
  return "";
}

std::string LoadErrorOf(const std::string& path) {
  try {
    LoadRobotProfile(path);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("wrong exception type: " << e.what());
  }
  FAIL("no InputError for: " << path);
  return "";
}

bool OneLine(const std::string& s) { return s.find('\n') == std::string::npos && s.find('\r') == std::string::npos; }
bool StartsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

TEST_CASE("the bundled profiles load", "[robot_profile]") {
  SECTION("mona: a unicycle") {
    const ProfileSource s = LoadRobotProfile(BC_SOURCE_DIR "/examples/mona.profile.json");
    CHECK(s.path == BC_SOURCE_DIR "/examples/mona.profile.json");
    CHECK(s.sha256.size() == 64);
    const RobotProfile& p = s.profile;
    CHECK(p.model == RobotModel::kUnicycle);
    CHECK(p.unicycle());
    CHECK_THAT(p.name, Contains("mona"));
    CHECK(p.look_ahead == 0.05);
    CHECK(p.wheel_track == 0.08);
    CHECK(p.max_wheel_speed == 0.2);
    CHECK(p.speed_limit() == 0.2);
    CHECK(p.max_speed == 0);
    CHECK(p.control_rate == 80);
    CHECK(p.sample_period() == 0.0125);
    CHECK(p.bearing_noise == 0.005);
    CHECK(p.noise_bound == 4 * 0.005);
    CHECK_FALSE(p.noise_bound_given);
    CHECK(p.latency == 0.0125);
    CHECK(p.delay_samples() == 1);
    CHECK(p.T == 35);
    CHECK_FALSE(p.final_error);
    CHECK_FALSE(p.a_bounds);
    CHECK_FALSE(p.b_bounds);
    CHECK_FALSE(p.h_bounds);
    CHECK_FALSE(p.T_bar_bounds);
  }
  SECTION("quadrotor: a single integrator") {
    const ProfileSource s = LoadRobotProfile(BC_SOURCE_DIR "/examples/quadrotor.profile.json");
    const RobotProfile& p = s.profile;
    CHECK(p.model == RobotModel::kSingleIntegrator);
    CHECK_FALSE(p.unicycle());
    CHECK(p.max_speed == 8);
    CHECK(p.speed_limit() == 8);
    CHECK(p.look_ahead == 0);
    CHECK(p.wheel_track == 0);
    CHECK(p.max_wheel_speed == 0);
    CHECK(p.control_rate == 100);
    CHECK(p.bearing_noise == 0.002);
    CHECK(p.noise_bound == 0.008);
    CHECK(p.latency == 0.01);
    CHECK(p.delay_samples() == 1);
    CHECK(p.T == 60);
  }
  SECTION("the hash is of the bytes") {
    const ProfileSource a = LoadRobotProfile(BC_SOURCE_DIR "/examples/mona.profile.json");
    const ProfileSource b = LoadRobotProfile(BC_SOURCE_DIR "/examples/quadrotor.profile.json");
    CHECK(a.sha256 != b.sha256);
    CHECK(a.sha256 == LoadRobotProfile(BC_SOURCE_DIR "/examples/mona.profile.json").sha256);
  }
}

TEST_CASE("profile defaults", "[robot_profile]") {
  const RobotProfile p = Parse(SingleIntegrator());
  CHECK(p.name.empty());
  CHECK(p.noise_bound == 4 * 0.002);  // 4 σ when absent
  CHECK_FALSE(p.noise_bound_given);
  CHECK(p.latency == 0);  // 0 when absent
  CHECK(p.delay_samples() == 0);
  CHECK_FALSE(p.final_error.has_value());  // 1 % of s* is decided later
  CHECK_FALSE(p.a_bounds.has_value());
  CHECK_FALSE(p.T_bar_bounds.has_value());
  json zero = SingleIntegrator();
  zero["bearing_noise"] = 0;
  CHECK(Parse(zero).noise_bound == 0);  // exact bearings
  CHECK(std::string(ToString(RobotModel::kUnicycle)) == "unicycle");
  CHECK(std::string(ToString(RobotModel::kSingleIntegrator)) == "single-integrator");
}

TEST_CASE("every profile field is parsed", "[robot_profile]") {
  json j = Unicycle();
  j["name"] = "full";
  j["noise_bound"] = 0.03;
  j["latency"] = 0.02;
  j["final_error"] = 0.01;
  j["bounds"] = json::parse(R"({"a": [0.01, 1], "b": [0.1, 10], "h": [1, 4], "T_bar": [35.1, 40]})");
  const RobotProfile p = Parse(j);
  CHECK(p.name == "full");
  CHECK(p.model == RobotModel::kUnicycle);
  CHECK(p.look_ahead == 0.05);
  CHECK(p.wheel_track == 0.08);
  CHECK(p.max_wheel_speed == 0.2);
  CHECK(p.control_rate == 80);
  CHECK(p.bearing_noise == 0.005);
  CHECK(p.noise_bound == 0.03);
  CHECK(p.noise_bound_given);
  CHECK(p.latency == 0.02);
  CHECK(p.delay_samples() == 2);  // 1.6 periods
  CHECK(p.T == 35);
  REQUIRE(p.final_error);
  CHECK(*p.final_error == 0.01);
  REQUIRE(p.a_bounds);
  CHECK(p.a_bounds->lo == 0.01);
  CHECK(p.a_bounds->hi == 1);
  REQUIRE(p.b_bounds);
  CHECK(p.b_bounds->lo == 0.1);
  CHECK(p.b_bounds->hi == 10);
  REQUIRE(p.h_bounds);
  CHECK(p.h_bounds->lo == 1);
  CHECK(p.h_bounds->hi == 4);
  REQUIRE(p.T_bar_bounds);
  CHECK(p.T_bar_bounds->lo == 35.1);
  CHECK(p.T_bar_bounds->hi == 40);

  SECTION("limits that are allowed") {
    json k = SingleIntegrator();
    k["noise_bound"] = 1.5707;  // just below π/2
    CHECK(Parse(k).noise_bound == 1.5707);
    k["bearing_noise"] = 0.39;  // just below π/8
    CHECK(Parse(k).bearing_noise == 0.39);
    k["latency"] = 0;
    CHECK(Parse(k).delay_samples() == 0);
    k["bounds"] = json::parse(R"({"a": [2, 2], "T_bar": [1, 61]})");  // lo = hi; T_bar's lo may be <= T
    CHECK(Parse(k).a_bounds->lo == 2);
    k["bounds"] = json::object();  // an empty bounds object sets nothing
    CHECK_FALSE(Parse(k).a_bounds);
  }
}

TEST_CASE("bad profiles: one-line messages that name the key and the rule", "[robot_profile]") {
  struct Bad {
    const char* what;
    std::string text;
    std::string expected;
  };
  auto with = [](json j, const std::string& key, const json& value) {
    j[key] = value;
    return j.dump();
  };
  auto without = [](json j, const std::string& key) {
    j.erase(key);
    return j.dump();
  };
  auto bounds = [&](const json& b) { return with(Unicycle(), "bounds", b); };
  const json U = Unicycle(), S = SingleIntegrator();
  const std::vector<Bad> table{
      {"missing model", without(U, "model"), "in.json: model: is missing: give \"unicycle\" or \"single-integrator\""},
      {"unknown model", with(U, "model", "car"),
       "in.json: model: \"car\": must be \"unicycle\" or \"single-integrator\""},
      {"model not a string", with(U, "model", 1), "in.json: model: 1: must be \"unicycle\""},
      {"unknown key", with(U, "speed", 1), "in.json: speed: unknown key: allowed keys are name, model"},
      {"unknown key, unprintable",
       with(U,
            "sp\x01"
            "eed",
            1),
       "in.json: \"sp\\u0001eed\": unknown key"},
      {"name not a string", with(U, "name", 3), "in.json: name: 3: must be a string"},
      {"missing look_ahead", without(U, "look_ahead"), "in.json: look_ahead: is missing: a unicycle needs"},
      {"missing wheel_track", without(U, "wheel_track"), "in.json: wheel_track: is missing"},
      {"missing max_wheel_speed", without(U, "max_wheel_speed"), "in.json: max_wheel_speed: is missing"},
      {"missing max_speed", without(S, "max_speed"), "in.json: max_speed: is missing: a single integrator needs"},
      {"missing control_rate", without(U, "control_rate"), "in.json: control_rate: is missing"},
      {"missing bearing_noise", without(U, "bearing_noise"), "in.json: bearing_noise: is missing"},
      {"missing T", without(U, "T"), "in.json: T: is missing: give the required settling time"},
      {"negative look_ahead", with(U, "look_ahead", -0.05), "in.json: look_ahead: -0.05: must be > 0"},
      {"zero look_ahead", with(U, "look_ahead", 0), "in.json: look_ahead: 0: must be > 0"},
      {"zero wheel_track", with(U, "wheel_track", 0), "in.json: wheel_track: 0: must be > 0"},
      {"negative max_wheel_speed", with(U, "max_wheel_speed", -1), "in.json: max_wheel_speed: -1: must be > 0"},
      {"zero max_speed", with(S, "max_speed", 0), "in.json: max_speed: 0: must be > 0"},
      {"zero control_rate", with(U, "control_rate", 0), "in.json: control_rate: 0: must be > 0"},
      {"negative control_rate", with(U, "control_rate", -80), "in.json: control_rate: -80: must be > 0"},
      {"negative bearing_noise", with(U, "bearing_noise", -0.01), "in.json: bearing_noise: -0.01: must be >= 0"},
      {"negative latency", with(U, "latency", -0.01), "in.json: latency: -0.01: must be >= 0"},
      {"zero T", with(U, "T", 0), "in.json: T: 0: must be > 0"},
      {"negative T", with(U, "T", -35), "in.json: T: -35: must be > 0"},
      {"zero final_error", with(U, "final_error", 0), "in.json: final_error: 0: must be > 0"},
      {"negative noise_bound", with(U, "noise_bound", -0.1), "in.json: noise_bound: -0.1: must be >= 0"},
      {"NaN as a string", with(U, "bearing_noise", "NaN"), "in.json: bearing_noise: \"NaN\": must be a number"},
      {"Infinity as a string", with(U, "T", "Infinity"), "in.json: T: \"Infinity\": must be a number"},
      {"number as a string", with(U, "look_ahead", "0.05"), "in.json: look_ahead: \"0.05\": must be a number"},
      {"null value", with(U, "control_rate", nullptr), "in.json: control_rate: null: must be a number"},
      {"bool value", with(U, "latency", true), "in.json: latency: true: must be a number"},
      {"array value", with(U, "wheel_track", json::array({0.08})), "in.json: wheel_track: [0.08]: must be a number"},
      {"NaN literal", R"({"model": "unicycle", "look_ahead": NaN})", "in.json:1:"},
      {"number overflow", R"({"model": "unicycle", "look_ahead": 1e999})", "number overflow"},
      {"max_speed on a unicycle", with(U, "max_speed", 1),
       "in.json: max_speed: applies to model \"single-integrator\"; a unicycle gives max_wheel_speed"},
      {"look_ahead on a single integrator", with(S, "look_ahead", 0.05),
       "in.json: look_ahead: applies to model \"unicycle\" only"},
      {"wheel_track on a single integrator", with(S, "wheel_track", 0.08),
       "in.json: wheel_track: applies to model \"unicycle\" only"},
      {"max_wheel_speed on a single integrator", with(S, "max_wheel_speed", 1),
       "in.json: max_wheel_speed: applies to model \"unicycle\" only"},
      {"noise_bound = pi/2", with(U, "noise_bound", M_PI / 2),
       "in.json: noise_bound: 1.5707963267948966: must be < pi/2 rad"},
      {"noise_bound > pi/2", with(U, "noise_bound", 2), "in.json: noise_bound: 2: must be < pi/2 rad"},
      {"bearing_noise = pi/8", with(U, "bearing_noise", M_PI / 8),
       "in.json: bearing_noise: 0.39269908169872414: must be < pi/8 rad"},
      {"bearing_noise too large", with(U, "bearing_noise", 0.5), "in.json: bearing_noise: 0.5: must be < pi/8 rad"},
      {"latency of 10^6 periods", with(U, "latency", 1e5),
       "in.json: latency: 100000.0: is more than 10^6 control periods"},
      {"T of 10^9 periods", with(U, "T", 1e8), "in.json: T: 100000000.0: is more than 10^9 control periods"},
      {"bounds not an object", bounds(json::array({1, 2})),
       "in.json: bounds: [1,2]: must be an object with keys a, b, h, T_bar"},
      {"bound not an array", bounds({{"a", 1}}), "in.json: bounds.a: 1: must be an array [lo, hi] of two numbers"},
      {"bound of one number", bounds({{"b", {1}}}), "in.json: bounds.b: [1]: must be an array [lo, hi] of two numbers"},
      {"bound of three numbers", bounds({{"h", {1, 2, 3}}}), "in.json: bounds.h: [1,2,3]: must be an array [lo, hi]"},
      {"bound not numbers", bounds({{"a", {"x", 2}}}), "in.json: bounds.a[0]: \"x\": must be a number"},
      {"bound zero", bounds({{"a", {0, 2}}}), "in.json: bounds.a[0]: 0: must be > 0"},
      {"bound negative hi", bounds({{"b", {1, -2}}}), "in.json: bounds.b[1]: -2: must be > 0"},
      {"bound lo > hi", bounds({{"b", {2, 1}}}), "in.json: bounds.b: [2,1]: must have lo <= hi"},
      {"unknown bound key", bounds({{"k", {1, 2}}}), "in.json: bounds.k: unknown key: allowed keys are a, b, h, T_bar"},
      {"T_bar bound <= T", bounds({{"T_bar", {30, 35}}}), "in.json: bounds.T_bar: [30,35]: must allow T_bar > T = 35"},
      {"T_bar bound below T", bounds({{"T_bar", {1, 2}}}), "in.json: bounds.T_bar: [1,2]: must allow T_bar > T = 35"},
      {"duplicate key", R"({"model": "unicycle", "model": "unicycle"})",
       "in.json:1:23: model: duplicate key: each key may appear only once"},
      {"duplicate bound key", R"({"bounds": {"a": [1, 2], "a": [1, 2]}})", "in.json:1:26: bounds.a: duplicate key"},
      {"malformed JSON", R"({"model": "unicycle",)", "in.json:1:22: malformed JSON"},
      {"trailing garbage", Unicycle().dump() + " x", "malformed JSON"},
      {"empty file", "", "in.json: the file is empty"},
      {"whitespace only", " \n\t ", "in.json: the file is empty"},
      {"non-object: array", "[1, 2]", "in.json: (top level): [1,2]: must be a JSON object"},
      {"non-object: number", "3", "in.json: (top level): 3: must be a JSON object"},
      {"non-object: string", "\"unicycle\"", "in.json: (top level): \"unicycle\": must be a JSON object"},
      {"deep nesting", R"({"bounds": {"a": [[[[[[[[1]]]]]]]]}})",
       "in.json: JSON nested deeper than 8 levels: not a robot profile"},
  };
  for (const Bad& b : table) {
    INFO(b.what << ": " << b.text);
    const std::string msg = ErrorOf(b.text);
    CHECK_THAT(msg, Contains(b.expected));
    CHECK(OneLine(msg));
    CHECK(StartsWith(msg, "in.json"));
  }
}

TEST_CASE("the source name starts every message", "[robot_profile]") {
  CHECK(StartsWith(ErrorOf("", "robots/a.json"), "robots/a.json: "));
  CHECK(StartsWith(ErrorOf("{", "robots/a.json"), "robots/a.json:1:"));
  CHECK(StartsWith(ErrorOf("{}", "robots/a.json"), "robots/a.json: model: is missing"));
}

TEST_CASE("profile files that cannot be read", "[robot_profile]") {
  SECTION("a directory") {
    const std::string msg = LoadErrorOf(BC_SOURCE_DIR "/examples");
    CHECK_THAT(msg, Contains("is a directory, not a robot profile"));
    CHECK(StartsWith(msg, BC_SOURCE_DIR "/examples: "));
    CHECK(OneLine(msg));
  }
  SECTION("a missing file") {
    const std::string path = BC_SOURCE_DIR "/examples/does_not_exist.profile.json";
    const std::string msg = LoadErrorOf(path);
    CHECK_THAT(msg, Contains("cannot read the robot profile"));
    CHECK(StartsWith(msg, path + ": "));
    CHECK(OneLine(msg));
  }
  SECTION("a bad file names its path") {
    const std::string path = BC_SOURCE_DIR "/tests/bad_inputs/empty.json";
    const std::string msg = LoadErrorOf(path);
    CHECK(msg == path + ": the file is empty: expected a JSON object");
  }
}

TEST_CASE("an accepted profile gives finite derived quantities, or is refused", "[robot_profile]") {
  // Every field is finite and positive, yet Δt = 1/control_rate and the wheel
  // factor sqrt(1 + (W/2ℓ)²) can overflow; the hardware command then prints inf
  // (and JSON null). A formation file bounds its numbers for the same reason
  // (|coordinate| <= 1e150, edge lengths >= 1e-140). Either answer is fine here:
  // an InputError naming the field, or finite values.
  struct Extreme {
    const char* what;
    json profile;
  };
  json sub = SingleIntegrator(), tiny_rate = SingleIntegrator(), wide = Unicycle(), short_arm = Unicycle();
  sub["control_rate"] = 5e-324;
  tiny_rate["control_rate"] = 1e-310;
  wide["look_ahead"] = 1e-320;
  wide["wheel_track"] = 1e300;
  short_arm["look_ahead"] = 1e-300;
  const std::vector<Extreme> cases{{"subnormal control_rate", sub},
                                   {"control_rate 1e-310", tiny_rate},
                                   {"W/(2l) = 5e319", wide},
                                   {"W/(2l) = 4e298", short_arm}};
  for (const Extreme& c : cases) {
    INFO(c.what << ": " << c.profile.dump());
    RobotProfile p;
    try {
      p = Parse(c.profile);
    } catch (const InputError& e) {
      CHECK(OneLine(e.what()));
      CHECK(StartsWith(e.what(), "in.json: "));
      continue;
    }
    CHECK(std::isfinite(p.sample_period()));
    CHECK(std::isfinite(hardware::WheelFactor<double>(p)));
  }
}
