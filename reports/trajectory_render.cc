#include "reports/trajectory_render.h"

#include <cmath>
#include <sstream>

#include <boost/numeric/interval.hpp>

#include "analysis/json_contract.h"
#include "reports/render.h"

namespace bearing_cert {
namespace {

using nlohmann::json;

/// Why a quantity of the tube carries no enclosure.
std::string Uncertified(const TrajectoryCertificate& t) {
  if (t.completed) return "no certified enclosure (see the claims)";
  return "no certified enclosure: the tube did not finish (" + t.stop_reason + ")";
}

/// A TubeValue as a quantity: certified, the enclosure with the centre's
/// estimate in it; otherwise nothing but the note (an uncertified TubeValue's
/// estimate is clamped into a range that proves nothing, so it means nothing).
json TubeJson(const TubeValue& v, const TrajectoryCertificate& t) {
  if (v.certified) return Quantity(v.value, &v.range);
  return contract::Measured(NAN, Uncertified(t));
}

/// An enclosure from the basin: certified when the basin was entered; its
/// value is the midpoint (there is no floating-point estimate of it).
json BasinJson(const Interval& x, bool entered, const std::string& why) {
  if (!entered) return contract::Measured(NAN, why);
  return Quantity(boost::numeric::median(x), &x);
}

json Pair(const Interval& x) { return json::array({Number(x.lower()), Number(x.upper())}); }

std::string Row(const std::string& key, const std::string& value) {
  std::string k = "  " + key;
  if (k.size() < 34) k.resize(34, ' ');
  return k + " " + value + "\n";
}

std::string TubeLine(const TubeValue& v) {
  if (v.certified)
    return FormatInterval(v.range) + "   tube centre's estimate " + FormatValue(ClampToEnclosure(v.value, v.range));
  return "not certified";
}

std::string StartSet(const TrajectoryCertificate& t) {
  if (t.radius == 0) return "the one start p0 as written in the file";
  const std::string box = "every start in the box p0 +/- " + FormatValue(t.radius) + ", coordinate by coordinate, of ";
  return box + (t.leaderless ? "every agent" : "the followers (the leaders stay as written)");
}

std::string TargetLine(const TrajectoryCertificate& t) {
  if (!t.retargeted) return "p*, the file's target";
  std::string s =
      "p*' = centroid(p0) + (s0/s*)(p* - centroid(p*)), the target at the start's own centroid and scale (same "
      "bearings; the leaderless law keeps both), not the file's p*";
  if (t.radius > 0) s += "; each start of the box converges to its own p*'";
  return s;
}

}  // namespace

const char* TrajectoryTarget(const TrajectoryCertificate& t) { return t.retargeted ? "p*'" : "p*"; }

json TrajectoryJson(const TrajectoryCertificate& t) {
  json j;
  j["schedule"] = t.schedule23 ? "23" : "3";
  j["leaderless"] = t.leaderless;
  j["retargeted"] = t.retargeted;
  j["target"] = TrajectoryTarget(t);
  j["radius"] = t.radius;
  j["start_set"] = StartSet(t);
  json claims = json::array();
  for (const TrajectoryClaim& c : t.claims)
    claims.push_back({{"name", c.name}, {"verdict", ToString(c.verdict)}, {"evidence", c.evidence}});
  j["claims"] = claims;
  j["min_distance"] = TubeJson(t.min_distance, t);
  j["peak_input"] = TubeJson(t.peak_input, t);
  j["peak_agent_input"] = TubeJson(t.peak_agent_input, t);
  j["delta_at_T"] = t.schedule23 ? TubeJson(t.delta_at_T, t) : json(nullptr);
  if (t.schedule23) {
    j["basin"] = nullptr;
  } else {
    const TubeBasin& b = t.basin;
    const std::string why = "the tube did not enter the basin (" + t.stop_reason + ")";
    j["basin"] = {{"entered", b.entered},
                  {"s", b.entered ? Number(b.s) : json(nullptr)},
                  {"t", b.entered ? Number(b.t) : json(nullptr)},
                  {"radius", BasinJson(b.radius, b.entered, why)},
                  {"rate", BasinJson(b.rate, b.entered, why)},
                  {"bh_kappa", BasinJson(b.bh_kappa, b.entered, why)}};
  }
  j["steps"] = t.steps;
  j["completed"] = t.completed;
  j["stop_reason"] = t.stop_reason;
  j["conclusion"] = ToString(t.conclusion);
  j["conclusion_meaning"] =
      "verified: all four claims are verified for every start of the set; refuted: some claim is proven false; "
      "inconclusive: otherwise";
  j["meaning"] =
      "lower/upper: certified enclosure for every start of the set; value: the floating-point estimate at the "
      "tube's centre";
  json tube = json::array();
  for (const TubeSample& s : t.samples)
    tube.push_back({{"s_lo", Number(s.s_lo)},
                    {"s_hi", Number(s.s_hi)},
                    {"t_lo", Number(s.t_lo)},
                    {"t_hi", Number(s.t_hi)},
                    {"delta_norm", Pair(s.delta_norm)},
                    {"min_distance", Pair(s.min_distance)},
                    {"input_norm", Pair(s.input_norm)},
                    {"radius", Number(s.radius)},
                    {"delta_norm_centre", Number(s.delta_norm_centre)},
                    {"min_distance_centre", Number(s.min_distance_centre)}});
  j["tube"] = tube;
  return j;
}

std::string TrajectoryText(const TrajectoryCertificate& t) {
  std::ostringstream o;
  o << "trajectory certificate (validated integration of the closed loop, schedule (" << (t.schedule23 ? "23" : "3")
    << "), " << (t.leaderless ? "leaderless" : "leader-follower") << "):\n";
  o << Row("start set", StartSet(t));
  o << Row("convergence target", TargetLine(t));
  o << "claims (for every start of the set):\n";
  for (const TrajectoryClaim& c : t.claims) {
    std::string v = ToString(c.verdict);
    v.resize(13, ' ');
    o << "  " << v << c.name << "\n               " << c.evidence << "\n";
  }
  o << "enclosures ([lower, upper] certified and rounded outward; the estimate is the tube centre's):\n";
  o << Row("min_{t, i!=j} ||p_i - p_j||", TubeLine(t.min_distance));
  o << Row("peak ||u|| over [t0, t0+T)", TubeLine(t.peak_input));
  o << Row("peak max_i ||u_i||", TubeLine(t.peak_agent_input));
  if (t.schedule23) {
    o << Row(std::string("||delta(t0+T)|| (against ") + TrajectoryTarget(t) + ")", TubeLine(t.delta_at_T));
  } else if (t.basin.entered) {
    const TubeBasin& b = t.basin;
    o << "basin (schedule (3): ||delta'|| decays at a proven rate from here up to t0 + T):\n";
    o << Row("entered at", "s = ln mu = " + FormatValue(b.s) + " (t = " + FormatValue(b.t) + ", estimate)");
    o << Row("||delta'|| there", FormatInterval(b.radius) + " (the ball's radius is the upper end)");
    o << Row("decay rate kappa", FormatInterval(b.rate) + " (the lower end is proven)");
    o << Row("b h kappa", FormatInterval(b.bh_kappa) + " (> 1: u bounded; > 2: u C1)");
  } else {
    o << "basin (schedule (3)): not entered\n";
  }
  o << "tube: " << t.steps << " steps, " << (t.completed ? "completed" : "did not complete")
    << "; stopped: " << t.stop_reason << "\n";
  o << "conclusion (trajectory certificate): " << ToString(t.conclusion);
  if (t.conclusion == Verdict::kVerified) {
    o << ": for every start of the set, no distance reaches gamma, p(t) reaches " << TrajectoryTarget(t)
      << " at t0 + T, u is bounded and C1";
  } else if (t.conclusion == Verdict::kRefuted) {
    o << ": some claim is proven false (see the claims)";
  }
  o << "\n";
  return o.str();
}

json ProveJson(const Formation& f, const Gains& gains, double gamma, const CertifyResult& cert,
               const TrajectoryCertificate& t) {
  json j = TrajectoryJson(t);
  j["name"] = f.name;
  j["n"] = f.n();
  j["d"] = f.d;
  j["m"] = f.m();
  j["mode"] = f.leader_follower() ? "leader-follower" : "leaderless";
  if (f.leader_follower()) j["leaders"] = f.leaders;
  j["gains"] = contract::GainsJson(gains);
  j["gamma"] = gamma;
  j["theorem"] = cert.theorem;
  j["theorem_conclusion"] = ToString(cert.conclusion);
  return j;
}

std::string ProveText(const Formation& f, const Gains& gains, double gamma, const CertifyResult& cert,
                      const TrajectoryCertificate& t) {
  std::ostringstream o;
  o << "Formation: " << f.name << "\n";
  o << f.n() << " agents in R^" << f.d << ", " << f.m() << " edges, "
    << (f.leader_follower() ? "leader-follower" : "leaderless") << "\n";
  o << "gains: a = " << FormatValue(gains.a) << ", b = " << FormatValue(gains.b) << ", h = " << FormatValue(gains.h)
    << ", T = " << FormatValue(gains.T);
  if (gains.T_bar) o << ", T_bar = " << FormatValue(*gains.T_bar);
  o << ", gamma = " << FormatValue(gamma) << "\n";
  o << "the paper's sufficient conditions (certify, Theorem " << cert.theorem << "): " << ToString(cert.conclusion)
    << "; the trajectory certificate below does not need them\n";
  o << TrajectoryText(t);
  return o.str();
}

}  // namespace bearing_cert
