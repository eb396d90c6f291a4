#include "reports/hardware_render.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "analysis/json_contract.h"
#include "lib/format.h"
#include "lib/sha256.h"
#include "reports/render.h"

namespace bearing_cert {
namespace {

using nlohmann::json;

json Enc(const Interval& x) {
  const double mid = std::isfinite(x.lower()) && std::isfinite(x.upper()) ? 0.5 * (x.lower() + x.upper()) : x.upper();
  return Quantity(mid, &x);
}

std::string Num(double x) { return FormatNumber(x, 6); }

// A double as a YAML float scalar that reads back to the same double and that
// a ROS 2 parameter parser types as a double: the shortest round-trip digits,
// with a decimal point in the mantissa ("60.0", "1.0e-05").
std::string YamlDouble(double x) {
  std::string s = FormatNumber(x, 0);
  const size_t e = s.find('e');
  const std::string mantissa = s.substr(0, e);
  if (mantissa.find('.') == std::string::npos) s.insert(e == std::string::npos ? s.size() : e, ".0");
  return s;
}

// Which target the certificate is about: the file's p*, or p*' (leaderless).
json RetargetJson(const CertifyResult& c) {
  json t = {{"retargeted", c.retargeted}, {"certified_for", c.retargeted ? "p*'" : "p*"}};
  if (c.retargeted) {
    t["scale_ratio"] = Enc(c.retarget_scale);
    t["note"] = c.retarget_note;
  }
  return t;
}

json Tube(const TubeValue& v) {
  json j = Enc(v.range);
  j["value"] = v.value;
  j["certified"] = v.certified;
  return j;
}

// The trajectory route: what the tube certified for the emitted gains, the
// candidates it certified (its durations are in the top-level `timing`).
json TrajectoryRouteJson(const analysis::HardwareResult& r) {
  const analysis::TrajectoryRoute& t = r.trajectory;
  if (!t.ran) return nullptr;
  json j = {{"searched", t.searched},
            {"feasible_in_floating_point", t.feasible},
            {"simulations", t.simulations},
            {"chosen", t.chosen},
            {"reverified", t.reverified}};
  json cands = json::array();
  for (const analysis::TubeCandidate& c : t.candidates)
    cands.push_back(
        {{"gains", {{"a", c.gains.a}, {"b", c.gains.b}, {"h", c.gains.h}, {"T", c.gains.T}, {"T_bar", *c.gains.T_bar}}},
         {"worst_log_ratio", contract::Measured(c.worst_ratio)},
         {"verdict", ToString(c.verdict)},
         {"success_rate", contract::Measured(c.success_rate, "not validated (not certified)")}});
  j["candidates"] = cands;
  if (const auto& tc = r.certificate.trajectory) {
    json claims = json::array();
    for (const TrajectoryClaim& c : tc->claims)
      claims.push_back({{"name", c.name}, {"verdict", ToString(c.verdict)}, {"evidence", c.evidence}});
    j["certificate"] = {{"claims", claims},
                        {"min_distance", Tube(tc->min_distance)},
                        {"peak_input", Tube(tc->peak_input)},
                        {"peak_agent_input", Tube(tc->peak_agent_input)},
                        {"delta_at_T", Tube(tc->delta_at_T)},
                        {"steps", tc->steps},
                        {"completed", tc->completed},
                        {"stop_reason", tc->stop_reason},
                        {"retargeted", tc->retargeted}};
  } else {
    j["certificate"] = nullptr;
  }
  return j;
}

}  // namespace

json HardwareJson(const Formation& f, const ProfileSource& ps, const analysis::HardwareResult& r) {
  const RobotProfile& p = ps.profile;
  const HardwareCertificate& hc = r.certificate;
  const HardwareBounds& B = hc.bounds;
  json j;
  j["name"] = f.name;
  j["n"] = f.n();
  j["d"] = f.d;
  j["mode"] = f.leader_follower() ? "leader-follower" : "leaderless";
  j["profile"] = {{"path", ps.path},
                  {"sha256", ps.sha256},
                  {"name", p.name},
                  {"model", ToString(p.model)},
                  {"control_rate", p.control_rate},
                  {"latency", p.latency},
                  {"delay_samples", B.delay_samples},
                  {"bearing_noise", p.bearing_noise},
                  {"noise_bound", p.noise_bound},
                  {"noise_bound_default", !p.noise_bound_given},
                  {"speed_limit", p.speed_limit()},
                  {"T", p.T}};
  j["gains"] = {{"a", r.gains.a}, {"b", r.gains.b}, {"h", r.gains.h}, {"T", r.gains.T}, {"T_bar", *r.gains.T_bar}};
  j["gamma"] = r.gamma;
  j["search"] = {{"searched", r.searched},
                 {"algorithm", r.algorithm},
                 {"evaluations", r.evaluations},
                 {"feasible_in_floating_point", r.feasible},
                 {"relaxed", r.relaxed}};
  j["certified"] = ToString(hc.verdict);
  j["target"] = RetargetJson(hc.certificate);
  j["theorem"] = hc.certificate.theorem;
  json reqs = json::array();
  for (const HardwareRequirement& q : hc.requirements) {
    json rq = {{"name", q.name},
               {"title", q.title},
               {"verdict", ToString(q.verdict)},
               {"route", q.route.empty() ? json(nullptr) : json(q.route)},
               {"condition_verdict", ToString(q.condition_verdict)},
               {"lhs", Enc(q.lhs)},
               {"lhs_label", q.lhs_label},
               {"relation", q.relation},
               {"rhs", Enc(q.rhs)},
               {"rhs_label", q.rhs_label},
               {"margin", Enc(q.margin)},
               {"hypothesis", q.hypothesis},
               {"needed", q.needed},
               {"note", q.note}};
    if (q.trajectory)
      rq["trajectory"] = {{"verdict", ToString(q.trajectory->verdict)},
                          {"lhs", Enc(q.trajectory->lhs)},
                          {"lhs_label", q.trajectory->lhs_label},
                          {"relation", q.trajectory->relation},
                          {"rhs", Enc(q.trajectory->rhs)},
                          {"rhs_label", q.trajectory->rhs_label},
                          {"margin", Enc(q.trajectory->margin)},
                          {"note", q.trajectory->note}};
    else
      rq["trajectory"] = nullptr;
    reqs.push_back(rq);
  }
  j["requirements"] = reqs;
  const HardwareRequirement* peak = hc.Find(p.unicycle() ? "peak_wheel_speed" : "peak_speed");
  if (peak)
    j[p.unicycle() ? "peak_wheel_speed_bound" : "peak_speed_bound"] =
        Enc(peak->route == kRouteTrajectory ? peak->trajectory->lhs : peak->lhs);
  j["bounds"] = {{"k_max", Enc(B.k_max)},
                 {"lambda_max_upper", Enc(B.lambda_max)},
                 {"wheel_factor", Enc(B.wheel_factor)},
                 {"degree_max", B.degree_max},
                 {"command_any_state", Enc(B.command_any_state)},
                 {"command_at_t0", Enc(B.command_at_t0)},
                 {"final_error", Enc(B.final_error)},
                 {"final_error_tolerance", B.final_error_tolerance},
                 {"final_error_tolerance_default", B.final_error_default},
                 {"noise_command", Enc(B.noise_command)}};
  if (B.has_peak_input) j["bounds"]["peak_input"] = Enc(B.peak_input);
  if (B.has_tube_command) j["bounds"]["command_tube"] = Enc(B.command_tube);
  j["final_error_noise_estimate"] = {
      {"value", contract::Measured(r.final_error_noise_estimate)},
      {"estimate", true},
      {"note",
       "what bearing errors within noise_bound could add to the final error (not certified): worst-case constant "
       "bearing errors in the linearisation at the target, sqrt(m) deg_max noise_bound / lambda_w (1 - "
       "exp(-lambda_w int k dt)); the validation's max_final_error is what random ones did"}};
  j["trajectory"] = TrajectoryRouteJson(r);
  j["sharp_thresholds"] = {{"b_sharp_bounded", contract::Measured(r.b_sharp_bounded)},
                           {"b_sharp_c1", contract::Measured(r.b_sharp_c1)}};
  json fixes = json::array();
  for (const analysis::FeasibilityFix& x : r.fixes) {
    json fx = {{"parameter", x.parameter},
               {"current", x.current},
               {"needed", contract::Measured(x.found ? std::optional<double>(x.needed) : std::nullopt,
                                             "no value tried certified every requirement")},
               {"found", x.found},
               {"certified", x.found},
               {"route", x.route.empty() ? json(nullptr) : json(x.route)},
               {"trajectory_estimate",
                contract::Measured(x.tube_estimate > 0 ? std::optional<double>(x.tube_estimate) : std::nullopt,
                                   "none: the trajectory route found no value or was off")},
               {"reverified", x.reverified},
               {"attempts", x.attempts},
               {"text", x.text}};
    if (x.found)
      fx["gains"] = {{"a", x.gains.a}, {"b", x.gains.b}, {"h", x.gains.h}, {"T", x.gains.T}, {"T_bar", *x.gains.T_bar}};
    fixes.push_back(fx);
  }
  json shortfalls = json::array();
  for (const analysis::SearchShortfall& s : r.shortfalls)
    shortfalls.push_back({{"requirement", s.requirement}, {"ratio", contract::Measured(s.ratio)}, {"estimate", true}});
  j["infeasibility"] = {{"shortfalls", shortfalls}, {"fixes", fixes}};
  if (r.validation) {
    const analysis::ValidationResult& v = *r.validation;
    json val = {{"runs", v.runs},
                {"success_rate", contract::Measured(v.success_rate)},
                {"max_final_error", contract::Measured(v.max_final_error)},
                {"min_distance_measured", contract::Measured(v.min_distance)},
                {p.unicycle() ? "peak_wheel_speed" : "peak_speed", contract::Measured(v.peak_command)},
                {"limit_hits", v.runs_hitting_limit},
                {"saturated_samples", v.saturated_samples},
                {"exceed_certified_bound", v.exceed_model_bound},
                {"exceed_any_state_bound", v.exceed_any_state_bound},
                {"falsified", r.falsified},
                {"judged_by", "simulation of sampled, delayed, noisy robots: measurements, not certificates"}};
    contract::PutSeed(val, "seed", v.seed);
    j["validation"] = val;
  } else {
    j["validation"] = nullptr;
  }
  j["exit_status"] = r.ExitCode();
  const std::string sha = Sha256Hex(j.dump());
  j["certificate_sha256"] = sha;

  return j;
}

json HardwareTiming(const analysis::HardwareResult& r) {
  json t = json::object();
  if (!r.trajectory.ran) return t;
  t["trajectory_search_s"] = r.trajectory.search_seconds;
  t["trajectory_tube_s"] = r.trajectory.tube_seconds;
  t["trajectory_validation_s"] = r.trajectory.validation_seconds;
  t["fixes_s"] = r.trajectory.fixes_seconds;
  return t;
}

std::string HardwareText(const Formation& f, const ProfileSource& ps, const analysis::HardwareResult& r) {
  const RobotProfile& p = ps.profile;
  const HardwareCertificate& hc = r.certificate;
  const HardwareBounds& B = hc.bounds;
  std::ostringstream o;
  const bool certified = hc.verdict == Verdict::kVerified && !r.falsified;
  o << "hardware: "
    << (certified     ? "certified"
        : r.falsified ? "FALSIFIED by validation"
                      : "NOT certified")
    << " (" << ToString(hc.verdict) << ")\n";
  o << f.name << "\n";
  if (hc.certificate.retargeted)
    o << "certified for p*', the target moved to the start's centroid and scale: p*' = centroid(p0) + (s0/s*)(p* - "
         "centroid(p*)) (same bearings), s0/s* in "
      << FormatEnclosure(hc.certificate.retarget_scale) << "\n";
  o << "profile " << ps.path << ": " << ToString(p.model) << ", limit " << Num(p.speed_limit()) << " m/s, "
    << Num(p.control_rate) << " Hz, latency " << Num(p.latency) << " s (" << B.delay_samples
    << (B.delay_samples == 1 ? " sample" : " samples") << "), bearing noise " << Num(p.bearing_noise) << " rad, bound "
    << Num(p.noise_bound) << " rad" << (p.noise_bound_given ? "" : " (default 4 sigma)") << ", T = " << Num(p.T)
    << " s\n";
  o << "gains" << (r.searched ? " (chosen by the search" : " (given") << (r.relaxed.empty() ? ")" : ", NOT certified)")
    << ": a = " << FormatNumber(r.gains.a, 0) << ", b = " << FormatNumber(r.gains.b, 0)
    << ", h = " << FormatNumber(r.gains.h, 0) << ", T = " << FormatNumber(r.gains.T, 0)
    << ", T_bar = " << FormatNumber(*r.gains.T_bar, 0) << "\n";
  if (r.searched) o << "  search: " << r.algorithm << "; " << r.evaluations << " evaluations\n";
  if (!r.relaxed.empty()) {
    o << "  no gains meet every requirement (floating-point search); these meet all but:";
    for (const auto& s : r.relaxed) o << " " << s;
    o << "\n";
  }
  o << "requirements (certified, interval arithmetic; each proved by the condition bound or the trajectory "
       "certificate):\n";
  for (const HardwareRequirement& q : hc.requirements) {
    char head[64];
    std::snprintf(head, sizeof head, "  %-13s", ToString(q.verdict));
    // The headline states what proved it: the tube's numbers when the trajectory certificate did.
    const bool by_tube = q.route == kRouteTrajectory && q.trajectory;
    o << head << q.name << (q.route.empty() || q.hypothesis ? "" : " [proved by the " + q.route + "]")
      << (q.needed ? "" : " [not needed]") << ": " << (by_tube ? q.trajectory->lhs_label : q.lhs_label) << " = "
      << FormatEnclosure(by_tube ? q.trajectory->lhs : q.lhs) << "  " << (by_tube ? q.trajectory->relation : q.relation)
      << "  " << (by_tube ? q.trajectory->rhs_label : q.rhs_label) << " = "
      << FormatEnclosure(by_tube ? q.trajectory->rhs : q.rhs) << "\n";
    if (q.name != "rigidity" && !q.hypothesis)
      o << "               condition bound " << ToString(q.condition_verdict) << ", margin "
        << FormatEnclosure(q.margin) << "; " << q.note << "\n";
    else if ((q.verdict != Verdict::kVerified || !q.needed) && !q.note.empty())
      o << "               " << q.note << "\n";
    if (q.trajectory)
      o << "               trajectory certificate " << ToString(q.trajectory->verdict) << ": "
        << q.trajectory->lhs_label << " = " << FormatEnclosure(q.trajectory->lhs) << "  " << q.trajectory->relation
        << "  " << q.trajectory->rhs_label << " = " << FormatEnclosure(q.trajectory->rhs) << ", margin "
        << FormatEnclosure(q.trajectory->margin) << "; " << q.trajectory->note << "\n";
    if (q.name == "final_error")
      o << "               bearing errors within noise_bound could add about " << Num(r.final_error_noise_estimate)
        << " (estimate, not certified: worst-case constant bearing errors in the linearisation at the target, "
           "sqrt(m) deg_max noise_bound / lambda_w (1 - exp(-lambda_w int k dt)))"
        << (r.validation ? "; measured with random noise: max final error " + Num(r.validation->max_final_error) +
                               " over " + std::to_string(r.validation->runs) + " validation runs"
                         : std::string())
        << "\n";
  }
  if (r.trajectory.ran) {
    const analysis::TrajectoryRoute& t = r.trajectory;
    o << "trajectory certificate (validated integration of the exact closed loop, exact bearings, from p0):";
    if (const auto& tc = hc.trajectory) {
      o << " " << tc->steps << " steps, " << (tc->completed ? "completed" : "stopped: " + tc->stop_reason) << "\n  ";
      for (size_t k = 0; k < tc->claims.size(); ++k)
        o << (k ? ", " : "") << tc->claims[k].name << " " << ToString(tc->claims[k].verdict);
      o << "\n  "
        << (t.reverified ? "the emitted gains are re-verified by it: collision, peak and final error each proved by "
                           "the tube"
                         : "it does not prove every one of collision, peak and final error for these gains")
        << "\n";
      // The requirements that keep the gains from being certified, with the tube's certified numbers.
      if (hc.verdict != Verdict::kVerified)
        for (const HardwareRequirement& q : hc.requirements)
          if (q.needed && q.verdict != Verdict::kVerified && q.trajectory)
            o << "  not met: " << q.name << ", in the tube's certified numbers: " << q.trajectory->lhs_label << " = "
              << FormatEnclosure(q.trajectory->lhs) << " against " << q.trajectory->rhs_label << " = "
              << FormatEnclosure(q.trajectory->rhs) << " ("
              << (q.trajectory->verdict == Verdict::kRefuted ? "refuted: the limit is certainly exceeded"
                                                             : "inconclusive: this bound does not prove the limit")
              << ")\n";
    } else {
      o << " not run\n";
    }
    if (t.searched) {
      o << "  trajectory route search: " << t.simulations
        << " floating-point simulations (the search's and the certified fixes' estimates), " << t.candidates.size()
        << " candidate(s) certified by the tube" << (t.feasible ? "" : " (none feasible in the simulations)") << ":\n";
      for (const analysis::TubeCandidate& c : t.candidates)
        o << "    a = " << FormatNumber(c.gains.a, 0) << ", b = " << FormatNumber(c.gains.b, 0)
          << ", h = " << FormatNumber(c.gains.h, 0) << ", T_bar = " << FormatNumber(*c.gains.T_bar, 0) << ": "
          << ToString(c.verdict)
          << (c.success_rate ? ", validated success " + Num(*c.success_rate) : std::string(", not validated")) << "\n";
    }
    o << "  cost: search " << Num(t.search_seconds) << " s, tube " << Num(t.tube_seconds) << " s, validation of "
      << "candidates " << Num(t.validation_seconds) << " s, certified fixes " << Num(t.fixes_seconds) << " s\n";
  }
  o << "bounds: k_max = " << FormatEnclosure(B.k_max) << ", lambda_max <= " << FormatBound(B.lambda_max.upper(), true)
    << ", wheel factor = " << FormatEnclosure(B.wheel_factor) << ", deg_max = " << B.degree_max << "\n";
  o << "sharp thresholds (estimates, docs/theory.md 4): b > " << Num(r.b_sharp_bounded) << " bounded, b > "
    << Num(r.b_sharp_c1) << " C1 (at h = " << Num(r.gains.h) << ")\n";
  if (!r.shortfalls.empty()) {
    o << "infeasibility (floating-point estimates at the offered gains):\n";
    for (const auto& s : r.shortfalls) o << "  " << s.requirement << " fails by a factor of " << Num(s.ratio) << "\n";
  }
  std::string none;
  for (const auto& x : r.fixes) {
    if (x.found)
      o << "  certified fix: " << x.text << "\n";
    else
      none += (none.empty() ? "" : ", ") + x.parameter;
  }
  if (!none.empty()) o << "  no certified fix by changing " << none << " alone\n";
  if (r.validation) {
    const analysis::ValidationResult& v = *r.validation;
    o << "validation (simulated " << ToString(p.model) << "s: zero-order hold, latency, truncated Gaussian noise, "
      << "saturation; measurements, not certificates): " << v.runs << " runs, seed " << v.seed << "\n";
    o << "  in plain words: the certificate assumes exact bearings; with bearing noise, "
      << std::lround(v.success_rate * v.runs) << " of these " << v.runs << " runs ("
      << FormatNumber(100 * v.success_rate, 3) << " %) met every tolerance (final error and distance)\n";
    o << "  success rate " << Num(v.success_rate) << ", max final error " << Num(v.max_final_error) << " (tolerance "
      << Num(B.final_error_tolerance) << "), min distance " << Num(v.min_distance) << " (gamma " << Num(r.gamma)
      << ")\n";
    const HardwareRequirement* peak = hc.Find(p.unicycle() ? "peak_wheel_speed" : "peak_speed");
    o << "  peak " << (p.unicycle() ? "wheel speed " : "speed ") << Num(v.peak_command) << " (limit "
      << Num(p.speed_limit()) << ", certified bound "
      << FormatBound(peak->trajectory ? std::min(peak->trajectory->lhs.upper(), peak->lhs.upper()) : peak->lhs.upper(),
                     true)
      << "), runs hitting the limit " << v.runs_hitting_limit << "\n";
    if (r.falsified)
      o << "  FALSIFIED: " << v.exceed_model_bound
        << " run(s) exceeded a certified bound: the certificate is wrong or its model does not describe these robots\n";
  }
  o << "exit status " << r.ExitCode() << "\n";
  return o.str();
}

std::string Ros2ParamsYaml(const analysis::HardwareResult& r, const RobotProfile& profile, const std::string& node_name,
                           const std::string& certificate_sha256, const std::string& input_sha256,
                           const std::string& profile_sha256) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << node_name << YAML::Value << YAML::BeginMap << YAML::Key << "ros__parameters"
    << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "a" << YAML::Value << YamlDouble(r.gains.a);
  e << YAML::Key << "b" << YAML::Value << YamlDouble(r.gains.b);
  e << YAML::Key << "h" << YAML::Value << YamlDouble(r.gains.h);
  e << YAML::Key << "T" << YAML::Value << YamlDouble(r.gains.T);
  e << YAML::Key << "T_bar" << YAML::Value << YamlDouble(*r.gains.T_bar);
  e << YAML::Key << "control_rate" << YAML::Value << YamlDouble(profile.control_rate);
  e << YAML::Key << "certified" << YAML::Value << (r.certificate.verdict == Verdict::kVerified && !r.falsified);
  e << YAML::Key << "verdict" << YAML::Value << ToString(r.certificate.verdict);
  e << YAML::Key << "certificate_sha256" << YAML::Value << certificate_sha256;
  e << YAML::Key << "formation_sha256" << YAML::Value << input_sha256;
  e << YAML::Key << "profile_sha256" << YAML::Value << profile_sha256;
  e << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace bearing_cert
