// reports/trajectory_render.h on certificates built by hand, so every shape
// the renderer must handle is reached whatever the tube gives on the
// examples: infinite and NaN numbers never reach the JSON, an uncertified
// quantity carries no bounds, each schedule has its own keys, and the text
// prints enclosures rounded outward.
#include <cmath>
#include <limits>
#include <string>

#include <catch2/catch.hpp>

#include "reports/render.h"
#include "reports/trajectory_render.h"

namespace bc = bearing_cert;
using nlohmann::json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bc::TrajectoryCertificate Made(bool schedule23) {
  bc::TrajectoryCertificate t;
  t.schedule23 = schedule23;
  t.leaderless = true;
  t.retargeted = true;
  t.radius = 0.01;
  for (const char* n : {"collision_avoided", "converges", "input_bounded", "input_c1"})
    t.claims.push_back({n, bc::Verdict::kVerified, std::string("because ") + n});
  t.min_distance = {bc::Interval(0.5, 0.6), 0.55, true};
  t.peak_input = {bc::Interval(1.0, kInf), 1.5, true};   // an infinite upper bound
  t.peak_agent_input = {bc::Interval(0.0), 0.7, false};  // an estimate clamped into a range that proves nothing
  t.delta_at_T = {bc::Interval(0.01, 0.02), 0.015, true};
  t.basin.entered = !schedule23;
  t.basin.s = 3;
  t.basin.t = NAN;  // an estimate that is not finite
  t.basin.radius = bc::Interval(0.0, 0.1);
  t.basin.rate = bc::Interval(1.5, 1.6);
  t.basin.bh_kappa = bc::Interval(15.0, 16.0);
  t.steps = 2;
  t.completed = true;
  t.stop_reason = "done";
  bc::TubeSample s;
  s.s_lo = 0;
  s.s_hi = 1;
  s.delta_norm = bc::Interval(0.1, kInf);
  s.min_distance = bc::Interval(-kInf, 1.0);
  s.input_norm = bc::Interval(0.0, 2.0);
  s.radius = kInf;
  s.delta_norm_centre = NAN;
  t.samples = {s, s};
  t.conclusion = bc::Verdict::kVerified;
  return t;
}

// No number in j is NaN or infinite (nlohmann would print them as null, but
// a double inside the tree must be finite for every consumer).
void RequireFinite(const json& j) {
  if (j.is_number_float()) CHECK(std::isfinite(j.get<double>()));
  if (j.is_structured())
    for (const json& x : j) RequireFinite(x);
}

}  // namespace

TEST_CASE("trajectory JSON: no NaN or infinity, infinite bounds are null, uncertified means no bounds",
          "[reports][trajectory]") {
  for (bool schedule23 : {false, true}) {
    INFO(schedule23);
    const bc::TrajectoryCertificate t = Made(schedule23);
    const json j = bc::TrajectoryJson(t);
    RequireFinite(j);
    CHECK(j["schedule"] == (schedule23 ? "23" : "3"));
    CHECK(j["target"] == "p*'");
    CHECK(j["claims"].size() == 4);
    CHECK(j["min_distance"]["lower"] == 0.5);
    CHECK(j["min_distance"]["value"] == 0.55);
    CHECK(j["peak_input"]["upper"].is_null());  // +inf
    CHECK(j["peak_input"]["lower"] == 1.0);
    CHECK(j["peak_agent_input"]["certified"] == false);
    CHECK_FALSE(j["peak_agent_input"].contains("lower"));
    CHECK(j["peak_agent_input"]["value"].is_null());
    CHECK(j["peak_agent_input"].contains("note"));
    if (schedule23) {
      CHECK(j["basin"].is_null());
      CHECK(j["delta_at_T"]["upper"] == 0.02);
    } else {
      CHECK(j["delta_at_T"].is_null());
      CHECK(j["basin"]["entered"] == true);
      CHECK(j["basin"]["s"] == 3.0);
      CHECK(j["basin"]["t"].is_null());
      CHECK(j["basin"]["rate"]["lower"] == 1.5);
      CHECK(j["basin"]["rate"]["certified"] == true);
    }
    REQUIRE(j["tube"].size() == 2);
    const json& row = j["tube"][0];
    CHECK(row["delta_norm"][1].is_null());
    CHECK(row["min_distance"][0].is_null());
    CHECK(row["radius"].is_null());
    CHECK(row["delta_norm_centre"].is_null());
    CHECK_FALSE(row.contains("centre"));
    CHECK_FALSE(j.contains("timing"));
  }
}

TEST_CASE("trajectory JSON: a basin not entered is uncertified, with null s and t", "[reports][trajectory]") {
  bc::TrajectoryCertificate t = Made(false);
  t.basin.entered = false;
  t.completed = false;
  t.stop_reason = "s passed s_max";
  const json j = bc::TrajectoryJson(t);
  CHECK(j["basin"]["s"].is_null());
  for (const char* k : {"radius", "rate", "bh_kappa"}) {
    CHECK(j["basin"][k]["certified"] == false);
    CHECK_FALSE(j["basin"][k].contains("lower"));
    CHECK(j["basin"][k]["note"].get<std::string>().find("s passed s_max") != std::string::npos);
  }
}

TEST_CASE("trajectory text: verdicts, evidence, target, outward-rounded enclosures", "[reports][trajectory]") {
  bc::TrajectoryCertificate t = Made(false);
  t.min_distance = {bc::Interval(0.123456789012345, 0.123456789098765), 0.12345678905, true};
  const std::string text = bc::TrajectoryText(t);
  CHECK(text.find(bc::FormatEnclosure(t.min_distance.range)) != std::string::npos);
  CHECK(text.find("tube centre's estimate") != std::string::npos);
  CHECK(text.find("p*' = centroid(p0)") != std::string::npos);
  CHECK(text.find("p0 +/- 0.01") != std::string::npos);
  for (const auto& c : t.claims) CHECK(text.find(c.evidence) != std::string::npos);
  CHECK(text.find("nan") == std::string::npos);
}
