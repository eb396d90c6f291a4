// `hardware` end to end on the bundled files: the certified cube with a
// quadrotor profile (every requirement verified, certify agrees, validation
// stays inside the certified bound), the infeasible six-robot Mona case (not
// certified, with fixes), and the ROS 2 parameters file read back by yaml-cpp.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

#include "analysis/hardware.h"
#include "lib/formation_io.h"
#include "lib/problem.h"
#include "lib/sha256.h"
#include "reports/hardware_render.h"
#include "verify/certify.h"
#include "verify/trajectory.h"

namespace bc = bearing_cert;
namespace an = bearing_cert::analysis;

namespace {

std::string Path(const std::string& name) { return std::string(BC_SOURCE_DIR) + "/examples/" + name; }

struct Run {
  bc::Problem problem;
  bc::ProfileSource profile;
  an::HardwareResult result;
};

// `hardware` on two bundled files; `trajectory` false: the condition route
// alone (--no-trajectory), what the tests of that route are about.
Run HardwareOn(const std::string& formation, const std::string& profile, int runs, bool trajectory = false) {
  Run r{bc::ResolveProblem(bc::LoadSource(Path(formation)), {}, bc::Needs::kTarget),
        bc::LoadRobotProfile(Path(profile)),
        {}};
  an::HardwareOptions o;
  o.trajectory = trajectory;
  o.validate = runs > 0;
  o.validation.runs = std::max(runs, 1);
  o.validation.threads = 2;
  r.result = an::RunHardware(r.problem, r.profile.profile, o);
  return r;
}

}  // namespace

TEST_CASE("hardware: the cube with leaders and a quadrotor profile is fully certified", "[hardware_render]") {
  const Run run = HardwareOn("cube_leaders_near.json", "quadrotor.profile.json", 16);
  const an::HardwareResult& r = run.result;
  REQUIRE(r.searched);
  CHECK(r.feasible);
  CHECK(r.relaxed.empty());
  CHECK(r.certificate.verdict == bc::Verdict::kVerified);
  for (const bc::HardwareRequirement& q : r.certificate.requirements) {
    INFO(q.name << ": " << q.note);
    CHECK(q.verdict == bc::Verdict::kVerified);
    if (q.relation == "<=" || q.relation == "<") CHECK(q.margin.lower() > 0);
  }
  CHECK(r.ExitCode() == 0);
  REQUIRE(r.gains.T_bar);
  CHECK(r.gains.T == run.profile.profile.T);
  CHECK(*r.gains.T_bar > r.gains.T);

  // `certify` with those gains verifies Theorem 4's hypotheses.
  bc::Formation f = run.problem.formation();
  f.gains = bc::GainSpec{r.gains.a, r.gains.b, r.gains.h, r.gains.T, r.gains.T_bar};
  const bc::CertifyResult cert = bc::Certify(f, bc::ComputeSpectrum(f));
  CHECK(cert.conclusion == bc::Verdict::kVerified);

  // The validation never exceeds a certified bound, and succeeds.
  REQUIRE(r.validation);
  const an::ValidationResult& v = *r.validation;
  CHECK_FALSE(r.falsified);
  CHECK(v.exceed_model_bound == 0);
  CHECK(v.exceed_any_state_bound == 0);
  const bc::HardwareRequirement* peak = r.certificate.Find("peak_speed");
  REQUIRE(peak);
  CHECK(v.peak_command <= peak->lhs.upper());
  CHECK(v.min_distance > r.gamma);
  CHECK(v.max_final_error <= r.certificate.bounds.final_error_tolerance);
  CHECK(v.success_rate == 1.0);
}

TEST_CASE("hardware: the six Mona robots are infeasible, with numbers and fixes", "[hardware_render]") {
  const Run run = HardwareOn("six_robots.json", "mona.profile.json", 8);
  const an::HardwareResult& r = run.result;
  CHECK_FALSE(r.feasible);
  REQUIRE_FALSE(r.relaxed.empty());
  CHECK(r.relaxed.front() == "gain_20");
  CHECK(r.certificate.verdict != bc::Verdict::kVerified);
  CHECK(r.ExitCode() != 0);
  bool gain_short = false;
  for (const an::SearchShortfall& s : r.shortfalls)
    if (s.requirement == "gain_20") gain_short = s.ratio > 1;
  CHECK(gain_short);
  // A longer T is what makes it feasible (the latency fixes the sampled-data
  // limit per second, so neither the rate, the wheel limit nor the scale does).
  bool t_fix = false;
  for (const an::FeasibilityFix& x : r.fixes)
    if (x.parameter == "T") t_fix = x.found && x.needed > run.profile.profile.T;
  CHECK(t_fix);
  // The text says so.
  const std::string text = bc::HardwareText(run.problem.formation(), run.profile, r);
  CHECK(text.find("NOT certified") != std::string::npos);
  CHECK(text.find("fix: T = ") != std::string::npos);
}

TEST_CASE("hardware: the ROS 2 parameters file parses with the gains and the certificate's hash", "[hardware_render]") {
  const Run run = HardwareOn("cube_leaders_near.json", "quadrotor.profile.json", 2);
  const an::HardwareResult& r = run.result;
  const nlohmann::json j = bc::HardwareJson(run.problem.formation(), run.profile, r);
  const std::string sha = j.at("certificate_sha256").get<std::string>();
  CHECK(sha.size() == 64);
  const std::string text = bc::Ros2ParamsYaml(r, run.profile.profile, "formation_controller", sha,
                                              run.problem.source.sha256, run.profile.sha256);
  const YAML::Node root = YAML::Load(text);
  REQUIRE(root.IsMap());
  REQUIRE(root.size() == 1);
  const YAML::Node params = root["formation_controller"]["ros__parameters"];
  REQUIRE(params.IsMap());
  CHECK(params["a"].as<double>() == r.gains.a);  // bit for bit: 17 digits
  CHECK(params["b"].as<double>() == r.gains.b);
  CHECK(params["h"].as<double>() == r.gains.h);
  CHECK(params["T"].as<double>() == r.gains.T);
  CHECK(params["T_bar"].as<double>() == *r.gains.T_bar);
  CHECK(params["control_rate"].as<double>() == run.profile.profile.control_rate);
  CHECK(params["certified"].as<bool>());
  CHECK(params["verdict"].as<std::string>() == "verified");
  CHECK(params["certificate_sha256"].as<std::string>() == sha);
  CHECK(params["formation_sha256"].as<std::string>() == run.problem.source.sha256);
  CHECK(params["profile_sha256"].as<std::string>() == run.profile.sha256);
  // The hash is of the object without its own key.
  nlohmann::json without = j;
  without.erase("certificate_sha256");
  CHECK(bc::Sha256Hex(without.dump()) == sha);
}

namespace {

// A bundled profile with one JSON key changed, parsed as a file would be.
bc::RobotProfile EditedProfile(const std::string& name, const std::string& key, const nlohmann::json& value) {
  nlohmann::json p;
  std::ifstream in(Path(name));
  in >> p;
  p[key] = value;
  return bc::ParseRobotProfile(p.dump(), name + " (edited)");
}

an::HardwareResult RunNoValidation(const bc::Problem& problem, const bc::RobotProfile& profile,
                                   bool trajectory = true) {
  an::HardwareOptions o;
  o.validate = false;
  o.trajectory = trajectory;
  return an::RunHardware(problem, profile, o);
}

// Applies a printed fix as a user would (the profile's key, or the formation
// file) and runs `hardware` again.
an::HardwareResult Applied(const bc::Problem& problem, const std::string& profile_name, const an::FeasibilityFix& x,
                           bool trajectory = true) {
  bc::Problem q = problem;
  bc::Formation& f = q.source.formation;
  bc::RobotProfile p = bc::LoadRobotProfile(Path(profile_name)).profile;
  if (x.parameter == "T" || x.parameter == "max_wheel_speed" || x.parameter == "max_speed" ||
      x.parameter == "control_rate") {
    p = EditedProfile(profile_name, x.parameter, x.needed);
  } else if (x.parameter == "leaders") {
    std::vector<int> leaders = f.leaders;
    bc::VecX p0 = *f.initial;
    for (int i = 0; i < f.n() && static_cast<double>(leaders.size()) < x.needed; ++i)
      if (std::find(leaders.begin(), leaders.end(), i) == leaders.end()) {
        leaders.push_back(i);
        p0.segment(i * f.d, f.d) = f.target.segment(i * f.d, f.d);
      }
    std::sort(leaders.begin(), leaders.end());
    f.leaders = leaders;
    f.initial = p0;
  } else if (x.parameter == "formation_scale") {
    f.target *= x.needed;
    f.initial = *f.initial * x.needed;
  } else {
    FAIL("unknown fix parameter " << x.parameter);
  }
  return RunNoValidation(q, p, trajectory);
}

}  // namespace

TEST_CASE("hardware: bearing_noise 0 gives gains at least as good as 0.002, and they certify (issue 21, item 7)",
          "[hardware_render]") {
  const bc::Problem problem =
      bc::ResolveProblem(bc::LoadSource(Path("cube_leaders_near.json")), {}, bc::Needs::kTarget);
  const an::HardwareResult noisy =
      RunNoValidation(problem, EditedProfile("quadrotor.profile.json", "bearing_noise", 0.002), false);
  const an::HardwareResult exact =
      RunNoValidation(problem, EditedProfile("quadrotor.profile.json", "bearing_noise", 0), false);
  REQUIRE(noisy.certificate.verdict == bc::Verdict::kVerified);
  CHECK(exact.feasible);
  CHECK(exact.relaxed.empty());
  CHECK(exact.fixes.empty());
  CHECK(exact.certificate.verdict == bc::Verdict::kVerified);
  const bc::HardwareRequirement* p0 = exact.certificate.Find("peak_speed");
  const bc::HardwareRequirement* p2 = noisy.certificate.Find("peak_speed");
  REQUIRE(p0);
  REQUIRE(p2);
  CHECK(p0->lhs.upper() <= p2->lhs.upper());
  // The noise-0.002 gains also certify on the noise-0 profile (nothing to lose).
  an::HardwareOptions o;
  o.validate = false;
  o.trajectory = false;
  o.fixed = noisy.gains;
  CHECK(an::RunHardware(problem, EditedProfile("quadrotor.profile.json", "bearing_noise", 0), o).certificate.verdict ==
        bc::Verdict::kVerified);
}

TEST_CASE("hardware: every printed fix, applied, certifies every requirement (issue 21, item 8)", "[hardware_render]") {
  struct Pair {
    const char* formation;
    const char* profile;
  };
  for (const Pair& c : {Pair{"six_robots.json", "mona.profile.json"}, Pair{"cube.json", "quadrotor.profile.json"}}) {
    INFO(c.formation << " + " << c.profile);
    const bc::Problem problem = bc::ResolveProblem(bc::LoadSource(Path(c.formation)), {}, bc::Needs::kTarget);
    const bc::ProfileSource ps = bc::LoadRobotProfile(Path(c.profile));
    const an::HardwareResult r = RunNoValidation(problem, ps.profile, false);  // the condition route's fixes
    const std::string text = bc::HardwareText(problem.formation(), ps, r);
    CHECK(text.find("  fix: ") == std::string::npos);  // only certified fixes are printed
    int found = 0;
    for (const an::FeasibilityFix& x : r.fixes) {
      if (!x.found) {
        CHECK(text.find("certified fix: " + x.parameter + " ") == std::string::npos);
        continue;
      }
      ++found;
      INFO(x.text);
      CHECK(text.find("certified fix: ") != std::string::npos);
      const an::HardwareResult again = Applied(problem, c.profile, x, false);
      CHECK(again.certificate.verdict == bc::Verdict::kVerified);
      CHECK(again.gains.a == x.gains.a);
      CHECK(again.gains.b == x.gains.b);
      CHECK(again.gains.h == x.gains.h);
      CHECK(*again.gains.T_bar == *x.gains.T_bar);
    }
    if (std::string(c.formation) == "six_robots.json") CHECK(found > 0);  // a longer T does it
  }
}

namespace {

// The trajectory route's side of a requirement, or nullptr.
const bc::TubeDecision* TubeOf(const an::HardwareResult& r, const std::string& name) {
  const bc::HardwareRequirement* q = r.certificate.Find(name);
  return q && q->trajectory ? &*q->trajectory : nullptr;
}

// The trajectory certificate run afresh on the emitted gains (not the one
// `hardware` kept): collision, the peak with the noise term and the final
// error against the profile, each proved by the tube.
void CheckReverifies(const bc::Problem& problem, const bc::RobotProfile& profile, const an::HardwareResult& r) {
  bc::Formation f = problem.formation();
  f.gains = bc::GainSpec{r.gains.a, r.gains.b, r.gains.h, r.gains.T, r.gains.T_bar};
  const bc::CertifyResult cert = bc::Certify(f, bc::ComputeSpectrum(f));
  bc::TrajectoryOptions to;
  to.record = false;
  const bc::TrajectoryCertificate tc = bc::ProveTrajectory(f, cert, to);
  REQUIRE(tc.completed);
  REQUIRE(tc.min_distance.certified);
  CHECK(tc.min_distance.range.lower() > r.gamma);
  REQUIRE(tc.peak_agent_input.certified);
  const bc::HardwareBounds& B = r.certificate.bounds;
  const bc::Interval command = B.wheel_factor * tc.peak_agent_input.range + B.noise_command;
  CHECK(command.upper() <= profile.speed_limit());
  REQUIRE(tc.delta_at_T.certified);
  CHECK(tc.delta_at_T.range.upper() <= B.final_error_tolerance);
}

}  // namespace

TEST_CASE("hardware: a requirement proved only by the trajectory certificate is reported as such",
          "[hardware_render][trajectory]") {
  // Six Mona robots with twice the settling time: the condition bounds prove
  // neither the gain condition nor the final error for any gains the search
  // offers ((20) needs b ~ 1e3), the tube can.
  const bc::Problem problem = bc::ResolveProblem(bc::LoadSource(Path("six_robots.json")), {}, bc::Needs::kTarget);
  const bc::ProfileSource ps = bc::LoadRobotProfile(Path("mona.profile.json"));
  const bc::RobotProfile profile = EditedProfile("mona.profile.json", "T", 2 * ps.profile.T);
  const an::HardwareResult r = RunNoValidation(problem, profile);
  const std::string text = bc::HardwareText(problem.formation(), ps, r);
  const nlohmann::json j = bc::HardwareJson(problem.formation(), ps, r);
  INFO(text);
  REQUIRE(r.trajectory.ran);
  REQUIRE(r.certificate.trajectory);
  int tube_only = 0;
  for (size_t k = 0; k < r.certificate.requirements.size(); ++k) {
    const bc::HardwareRequirement& q = r.certificate.requirements[k];
    const nlohmann::json& jq = j.at("requirements").at(k);
    CHECK(jq.at("name") == q.name);
    // The route named is the one whose verdict is verified, the condition bound first.
    if (q.verdict == bc::Verdict::kVerified && q.condition_verdict != bc::Verdict::kVerified) {
      ++tube_only;
      REQUIRE(q.trajectory);
      CHECK(q.trajectory->verdict == bc::Verdict::kVerified);
      CHECK(q.route == bc::kRouteTrajectory);
      CHECK(jq.at("route") == bc::kRouteTrajectory);
      CHECK(text.find(q.name + " [proved by the trajectory certificate]") != std::string::npos);
    } else if (q.condition_verdict == bc::Verdict::kVerified) {
      CHECK(q.route == bc::kRouteCondition);
    } else {
      CHECK(q.route.empty());
      CHECK(jq.at("route").is_null());
    }
    // A verified trajectory side clears its limit with the tube's own numbers.
    if (q.trajectory && q.trajectory->verdict == bc::Verdict::kVerified) CHECK(q.trajectory->margin.lower() >= 0);
  }
  if (r.certificate.verdict == bc::Verdict::kVerified) {
    CHECK(tube_only > 0);
    CHECK(r.trajectory.reverified);
    CheckReverifies(problem, profile, r);
    // The hypotheses the condition route needs are then not needed, and say so.
    const bc::HardwareRequirement* gain = r.certificate.Find("gain_20");
    REQUIRE(gain);
    if (gain->verdict != bc::Verdict::kVerified) CHECK_FALSE(gain->needed);
  } else {
    // Not certified: some needed physical requirement is not, with the tube's numbers printed.
    bool named = false;
    for (const bc::HardwareRequirement& q : r.certificate.requirements)
      if (q.needed && !q.hypothesis && q.verdict != bc::Verdict::kVerified && q.trajectory)
        named = named || text.find("not met: " + q.name) != std::string::npos;
    CHECK(named);
  }
}

TEST_CASE(
    "hardware: six Mona robots at T = 35 s, either certified and re-verified or a named requirement with the "
    "tube's numbers, and fixes that certify when applied",
    "[hardware_render][trajectory]") {
  const bc::Problem problem = bc::ResolveProblem(bc::LoadSource(Path("six_robots.json")), {}, bc::Needs::kTarget);
  const bc::ProfileSource ps = bc::LoadRobotProfile(Path("mona.profile.json"));
  const an::HardwareResult r = RunNoValidation(problem, ps.profile);
  const std::string text = bc::HardwareText(problem.formation(), ps, r);
  INFO(text);
  REQUIRE(r.certificate.trajectory);
  if (r.certificate.verdict == bc::Verdict::kVerified) {
    CHECK(r.trajectory.reverified);
    CheckReverifies(problem, ps.profile, r);
    return;
  }
  CHECK(r.ExitCode() != 0);
  CHECK(text.find("NOT certified") != std::string::npos);
  // Which requirement fails, with the tube's certified enclosure: a finite,
  // certified range that does not clear the limit.
  int named = 0;
  for (const char* name : {"collision", "peak_wheel_speed", "final_error"}) {
    const bc::HardwareRequirement* q = r.certificate.Find(name);
    REQUIRE(q);
    const bc::TubeDecision* t = TubeOf(r, name);
    REQUIRE(t);
    if (q->verdict == bc::Verdict::kVerified) continue;
    ++named;
    CHECK(std::isfinite(t->lhs.upper()));
    CHECK(t->margin.lower() < 0);
    CHECK(text.find("not met: " + std::string(name) + ", in the tube's certified numbers: ") != std::string::npos);
  }
  CHECK(named > 0);
  // The tube's final error is the exact model's: a refutation means its lower end exceeds the tolerance.
  const bc::TubeDecision* fe = TubeOf(r, "final_error");
  if (fe->verdict == bc::Verdict::kRefuted) CHECK(fe->lhs.lower() > r.certificate.bounds.final_error_tolerance);
  // Every certified fix, applied, certifies again with the same gains (a rerun of `hardware` without validation).
  int found = 0;
  for (const an::FeasibilityFix& x : r.fixes) {
    if (!x.found) continue;
    ++found;
    INFO(x.text);
    CHECK_FALSE(x.route.empty());
    if (x.route == bc::kRouteTrajectory) CHECK(x.reverified);
    if (x.parameter != "T") continue;  // one rerun (each costs a search and a tube); the condition route's: above
    const an::HardwareResult again = Applied(problem, "mona.profile.json", x);
    CHECK(again.certificate.verdict == bc::Verdict::kVerified);
    CHECK(again.gains.a == x.gains.a);
    CHECK(again.gains.b == x.gains.b);
    CHECK(again.gains.h == x.gains.h);
    CHECK(*again.gains.T_bar == *x.gains.T_bar);
  }
  CHECK(found > 0);
}

TEST_CASE("hardware: the six robots started halfway to the target are certified at T = 35 s by the trajectory route",
          "[hardware_render][trajectory]") {
  // The paper's hexagon with a Mona-like robot at the profile's own T: the
  // condition bounds prove neither the peak wheel speed nor the final error
  // for any gains ((20) is short by a factor of about 180), the tube proves
  // both with a few per cent of margin; the emitted gains re-verify afresh.
  const bc::Problem problem = bc::ResolveProblem(bc::LoadSource(Path("six_robots_near.json")), {}, bc::Needs::kTarget);
  const bc::ProfileSource ps = bc::LoadRobotProfile(Path("mona.profile.json"));
  const an::HardwareResult r = RunNoValidation(problem, ps.profile);
  const std::string text = bc::HardwareText(problem.formation(), ps, r);
  INFO(text);
  REQUIRE(r.certificate.verdict == bc::Verdict::kVerified);
  CHECK(r.ExitCode() == 0);
  CHECK(r.trajectory.reverified);
  CheckReverifies(problem, ps.profile, r);
  for (const char* name : {"peak_wheel_speed", "final_error"}) {
    const bc::HardwareRequirement* q = r.certificate.Find(name);
    REQUIRE(q);
    CHECK(q->condition_verdict != bc::Verdict::kVerified);
    CHECK(q->route == bc::kRouteTrajectory);
    REQUIRE(q->trajectory);
    CHECK(q->trajectory->margin.lower() > 0);
    // The headline carries the numbers that proved it: the tube's.
    CHECK(text.find(std::string(name) + " [proved by the trajectory certificate]: " + q->trajectory->lhs_label) !=
          std::string::npos);
  }
}
