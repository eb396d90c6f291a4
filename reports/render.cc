#include "reports/render.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "analysis/json_contract.h"
#include "lib/format.h"
#include "lib/internal/format.h"

namespace bearing_cert {
namespace {

using internal::Num;
using nlohmann::json;

std::string Mode(const Formation& f) { return f.leader_follower() ? "leader-follower" : "leaderless"; }

std::string Fmt(double x) { return FormatNumber(x, 10); }

json EigenJson(const EigenEstimate& e, const Enclosure& enc) {
  json j = Quantity(e.value, &enc.range, "no finite floating-point estimate");
  j["residual"] = Number(e.residual);
  // The enclosure is proven either way; a trivial lower bound proves nothing.
  j["lower_trivial"] = !enc.tight;
  j["method"] = enc.method;
  return j;
}

json ConditionJson(const ConditionEstimate& est, const CertifiedCondition& c) {
  json j;
  j["verdict"] = ToString(c.verdict);
  j["relation"] = c.relation;
  j["lhs"] = Quantity(est.lhs, &c.lhs);
  j["lhs"]["label"] = c.lhs_label;
  j["rhs"] = Quantity(est.rhs, &c.rhs);
  j["rhs"]["label"] = c.rhs_label;
  if (!c.note.empty()) j["note"] = c.note;
  return j;
}

const ConditionEstimate* FindEstimate(const DesignResult& d, const std::string& name) {
  for (const auto& c : d.conditions)
    if (c.name == name) return &c;
  return nullptr;
}

std::string Line(const std::string& key, const std::string& value) {
  std::string k = "  " + key;
  if (k.size() < 30) k.resize(30, ' ');
  return k + " " + value + "\n";
}

std::string EigenLine(const char* name, const EigenEstimate& e, const Enclosure& enc) {
  return Line(name, Fmt(ClampToEnclosure(e.value, enc.range)) + "   certified " + FormatInterval(enc.range) +
                        (enc.tight ? "" : "  (lower bound trivial)"));
}

}  // namespace

std::string FormatValue(double x) { return Fmt(x); }
std::string FormatEnclosure(const Interval& x) { return FormatInterval(x); }
std::string FormatBound(double x, bool up) { return FormatDirected(x, up); }

json Number(double x) { return contract::Number(x); }

json Quantity(double value, const Interval* enc, const std::string& why_null) {
  const std::string why = why_null.empty() ? contract::kNotFinite : why_null;
  if (!enc) return contract::Measured(value, why);
  return contract::Enclosed(std::isfinite(value) ? ClampToEnclosure(value, *enc) : value, enc->lower(), enc->upper(),
                            why);
}

json CheckJson(const Formation& f, const SpectrumResult& s, const CheckCertificate& c) {
  json j;
  j["name"] = f.name;
  j["n"] = f.n();
  j["d"] = f.d;
  j["m"] = f.m();
  j["mode"] = Mode(f);
  if (f.leader_follower()) j["leaders"] = f.leaders;
  j["expected_rank"] = s.expected_rank;
  json rank;
  // The printed rank lies within the certified bounds when there are any;
  // the floating-point count beside it is an estimate.
  int rank_value = s.rank;
  if (c.rigidity.rank_lower >= 0) rank_value = std::max(rank_value, c.rigidity.rank_lower);
  if (c.rigidity.rank_upper >= 0) rank_value = std::min(rank_value, c.rigidity.rank_upper);
  rank["value"] = rank_value;
  rank["certified"] = c.rigidity.rank_lower >= 0 && c.rigidity.rank_upper >= 0;
  rank["floating_point_count"] = s.rank;
  rank["estimate"] = s.rank_is_count ? "count of floating-point eigenvalues above the tolerance"
                                     : "from lambda_d2 against the tolerance (sparse path)";
  rank["tolerance"] = Number(s.rank_tolerance);
  if (c.rigidity.rank_lower >= 0) rank["lower"] = c.rigidity.rank_lower;
  if (c.rigidity.rank_upper >= 0) rank["upper"] = c.rigidity.rank_upper;
  j["rank"] = rank;
  json rig;
  rig["verdict"] = ToString(c.rigidity.verdict);
  rig["method"] = c.rigidity.method;
  rig["reason"] = c.rigidity.reason;
  if (c.rigidity.prime) {
    rig["prime"] = c.rigidity.prime;
    rig["rank_mod_prime"] = c.rigidity.rank_mod_p;
  }
  if (!c.rigidity.flex.empty()) rig["flex"] = c.rigidity.flex;
  rig["rigid_estimate"] = s.rigid_estimate();
  j["rigidity"] = rig;
  j["timing"]["rigidity_s"] = Number(c.rigidity.seconds);
  j["spectrum_path"] = s.path;
  j["lambda_d2"] = EigenJson(s.lambda_d2, c.spectrum.lambda_d2);
  j["lambda_w"] = EigenJson(s.lambda_w, c.spectrum.lambda_w);
  if (f.leader_follower()) {
    j["lambda_min_ff"] = EigenJson(s.lambda_ff, c.spectrum.lambda_ff);
    j["lambda_w_ff"] = EigenJson(s.lambda_w_ff, c.spectrum.lambda_w_ff);
  }
  j["H_norm2"] = EigenJson(s.H_norm2, c.spectrum.H_norm2);
  j["B_norm"] = EigenJson(s.B_norm, c.spectrum.B_norm);
  j["min_distance"] = Quantity(boost::numeric::median(c.dmin), &c.dmin, "the enclosure of d*_min is not finite");
  j["scale"] = Quantity(boost::numeric::median(c.s_star), &c.s_star, "the enclosure of s* is not finite");
  j["spectrum_ok"] = s.ok;
  if (!s.ok) j["spectrum_message"] = s.message;
  j["interval_selftest"] = c.selftest.message;
  j["meaning"] = "value: floating-point estimate; lower/upper: certified enclosure of the exact value";
  return j;
}

json DesignJson(const Formation& f, const SpectrumResult& s, const DesignResult& d, const CertifyResult& c) {
  json j = CheckJson(f, s, c.check);
  const auto& sc = c.scalars;
  j["gains"] = contract::GainsJson(d.gains);
  j["gamma"] = d.gamma;
  // Floating-point values derived from λ are noise when the estimate says "not rigid".
  const bool rigid_est = s.rigid_estimate();
  auto rigid_value = [&](double x) { return rigid_est ? x : NAN; };
  const std::string not_rigid = "no estimate: the floating-point spectrum says the target is not rigid";
  const std::string why = rigid_est ? std::string() : not_rigid;
  j["b_min"] = Quantity(rigid_value(d.b_min), &sc.b_min, why);
  j["b_min"]["from"] = d.leader_follower ? "(20)" : "(9)";
  j["b_sharp_bounded"] = Quantity(rigid_value(d.b_sharp_bounded), &sc.b_sharp_bounded, why);
  j["b_sharp_c1"] = Quantity(rigid_value(d.b_sharp_c1), &sc.b_sharp_c1, why);
  j["gamma_max"] = Quantity(d.gamma_max, &sc.gamma_max);
  j["alpha"] = Quantity(rigid_value(d.alpha), &sc.alpha, why);
  j["beta"] = Quantity(rigid_value(d.beta), &sc.beta, why);
  j["delta0"] = Quantity(d.scalars.delta0, &sc.delta0);
  j["sin2_theta0"] = Quantity(d.scalars.sin2, &sc.sin2);
  const std::string no_bound = "no finite bound: (12)-(14) needs h*beta >= 1 (schedule (3))";
  if (d.peak_input_bound && sc.peak_input_bound) {
    j["peak_input_bound"] = Quantity(*d.peak_input_bound, &*sc.peak_input_bound, no_bound);
  } else {
    // No enclosure: a floating-point figure at most, and no certified bound.
    const std::string why_none =
        d.peak_input_bound ? "a floating-point estimate only: no certified enclosure" : no_bound;
    j["peak_input_bound"] = Quantity(d.peak_input_bound ? *d.peak_input_bound : NAN, nullptr, why_none);
    j["peak_input_bound"]["note"] = why_none;
  }
  json conds = json::object();
  for (const auto& k : c.conditions) {
    const ConditionEstimate* est = FindEstimate(d, k.name);
    ConditionEstimate fallback;
    conds[k.name] = ConditionJson(est ? *est : fallback, k);
  }
  for (auto& cond : conds) cond["for"] = c.start();
  j["conditions"] = conds;
  if (!c.normalization_note.empty()) j["normalization"] = c.normalization_note;
  j["normalized"] = c.normalized;
  if (c.normalized) {
    j["normalization_distance"] = Quantity(boost::numeric::median(c.normalization_distance), &c.normalization_distance);
    j["normalization_distance"]["meaning"] = "max_i ||p0_i - p0'_i||: the certificate is for p0', not the file's p0";
  }
  if (c.retargeted)
    j["retarget"] = {{"certified_for", "p*'"},
                     {"scale_ratio", Quantity(boost::numeric::median(c.retarget_scale), &c.retarget_scale)},
                     {"note", c.retarget_note}};

  return j;
}

json CertifyJson(const Formation& f, const SpectrumResult& s, const DesignResult& d, const CertifyResult& c) {
  json j = DesignJson(f, s, d, c);
  j["theorem"] = c.theorem;
  j["conclusion"] = ToString(c.conclusion);
  j["conclusion_meaning"] =
      "verified: rigidity and every hypothesis of the theorem are verified, so every claim "
      "holds; refuted: some hypothesis is proven false (the theorem does not apply, which by "
      "itself refutes no claim); inconclusive: otherwise";
  j["start"] = c.normalized ? "p0' (normalised start, --normalize)" : "p0 (as written in the file)";
  json claims = json::object();
  for (const auto& k : c.claims) {
    json x;
    x["verdict"] = ToString(k.verdict);
    x["claim"] = k.claim;
    x["reason"] = k.reason;
    x["for"] = c.start();
    claims[k.name] = x;
  }
  j["claims"] = claims;
  return j;
}

std::string CheckText(const Formation& f, const SpectrumResult& s, const CheckCertificate& c) {
  std::ostringstream o;
  o << (f.name.empty() ? std::string("formation") : f.name) << ": n = " << f.n() << " agents in R^" << f.d
    << ", m = " << f.m() << " edges, " << Mode(f) << "\n";
  o << "bearing rigidity: " << ToString(c.rigidity.verdict) << " (" << c.rigidity.method << ")\n";
  o << "  " << c.rigidity.reason << "\n";
  o << Line("rank B* (estimate)", std::to_string(s.rank) + " of expected " + std::to_string(s.expected_rank) +
                                      "  (tolerance " + Fmt(s.rank_tolerance) + ", " + s.path + " path)");
  o << "spectrum (estimate, then certified enclosure):\n";
  o << EigenLine("lambda_d2(B*)", s.lambda_d2, c.spectrum.lambda_d2);
  o << EigenLine("lambda_d2(B*_w)", s.lambda_w, c.spectrum.lambda_w);
  if (f.leader_follower()) {
    o << EigenLine("lambda_min(B*_ff)", s.lambda_ff, c.spectrum.lambda_ff);
    o << EigenLine("lambda_min((B*_w)_ff)", s.lambda_w_ff, c.spectrum.lambda_w_ff);
  }
  o << EigenLine("||H||^2", s.H_norm2, c.spectrum.H_norm2);
  o << EigenLine("||B*||", s.B_norm, c.spectrum.B_norm);
  o << Line("d*_min (all pairs)", FormatInterval(c.dmin));
  o << Line("scale s*", FormatInterval(c.s_star));
  if (!s.ok) o << "warning: " << s.message << "\n";
  return o.str();
}

std::string DesignText(const Formation& f, const SpectrumResult& s, const DesignResult& d, const CertifyResult& c) {
  std::ostringstream o;
  o << CheckText(f, s, c.check);
  const auto& sc = c.scalars;
  o << "gains: a = " << Fmt(d.gains.a) << ", b = " << Fmt(d.gains.b) << ", h = " << Fmt(d.gains.h)
    << ", T = " << Fmt(d.gains.T);
  if (d.gains.T_bar) o << ", T_bar = " << Fmt(*d.gains.T_bar);
  o << ", gamma = " << Fmt(d.gamma) << "\n";
  const bool rigid_est = s.rigid_estimate();
  auto est = [&](double x, const Interval& e) { return rigid_est ? Fmt(ClampToEnclosure(x, e)) : std::string("n/a"); };
  o << "thresholds on b (estimate, certified enclosure):\n";
  o << Line(std::string("b_min ") + (d.leader_follower ? "(20)" : "(9)"),
            est(d.b_min, sc.b_min) + "   " + FormatInterval(sc.b_min));
  o << Line("b_sharp bounded 1/(h lam_w)",
            est(d.b_sharp_bounded, sc.b_sharp_bounded) + "   " + FormatInterval(sc.b_sharp_bounded));
  o << Line("b_sharp C1 2/(h lam_w)", est(d.b_sharp_c1, sc.b_sharp_c1) + "   " + FormatInterval(sc.b_sharp_c1));
  o << Line("gamma_max of (7)",
            Fmt(ClampToEnclosure(d.gamma_max, sc.gamma_max)) + "   " + FormatInterval(sc.gamma_max));
  o << Line("alpha, beta", est(d.alpha, sc.alpha) + ", " + est(d.beta, sc.beta) + "   certified " +
                               FormatInterval(sc.alpha) + ", " + FormatInterval(sc.beta));
  o << Line(
      "peak input bound",
      d.peak_input_bound
          ? Fmt(*d.peak_input_bound) +
                (sc.peak_input_bound ? "   certified <= " + FormatDirected(sc.peak_input_bound->upper(), true) : "")
          : std::string("none (h*beta < 1)"));
  o << "conditions:\n";
  for (const auto& k : c.conditions) {
    std::string v = ToString(k.verdict);
    v.resize(13, ' ');
    o << "  " << v << k.name << ": " << k.lhs_label << " = " << FormatInterval(k.lhs) << "  " << k.relation << "  "
      << k.rhs_label << " = " << FormatInterval(k.rhs) << (c.normalized ? "  [for p0']" : "") << "\n";
    if (!k.note.empty()) o << "               " << k.note << "\n";
  }
  if (!c.normalization_note.empty()) o << "note: " << c.normalization_note << "\n";
  if (c.retargeted) o << "note: " << c.retarget_note << "\n";
  return o.str();
}

std::string CertifyText(const Formation& f, const SpectrumResult& s, const DesignResult& d, const CertifyResult& c) {
  std::ostringstream o;
  const std::string for_start =
      c.normalized   ? " for the normalised start p0' (--normalize), not the file's p0"
      : c.retargeted ? " for p*', the target moved to the start's centroid and scale (--retarget), not the file's p*"
                     : "";
  o << "Theorem " << c.theorem << " hypotheses: " << ToString(c.conclusion) << for_start << "\n";
  o << DesignText(f, s, d, c);
  o << "claims (each decided on its own evidence" << (c.normalized ? ", for p0'" : "") << "):\n";
  for (const auto& k : c.claims) {
    std::string v = ToString(k.verdict);
    v.resize(13, ' ');
    o << "  " << v << k.claim << "\n               " << k.reason << "\n";
  }
  o << "conclusion (Theorem " << c.theorem << "): " << ToString(c.conclusion) << for_start;
  if (c.conclusion == Verdict::kVerified && d.gains.T_bar) {
    o << ": every inter-agent distance stays above gamma and u is bounded; schedule (23) stops short of exact "
         "convergence at t0 + T and u jumps there (see the claims)";
    if (c.scalars.peak_input_bound) o << ", ||u|| <= " << FormatDirected(c.scalars.peak_input_bound->upper(), true);
  } else if (c.conclusion == Verdict::kVerified) {
    o << ": p(t) reaches p* at t0 + T, every inter-agent distance stays above gamma, u is bounded and C1";
    if (c.scalars.peak_input_bound) o << ", ||u|| <= " << FormatDirected(c.scalars.peak_input_bound->upper(), true);
  } else if (c.conclusion == Verdict::kRefuted) {
    o << ": a hypothesis is proven false, so the theorem does not apply (see the claims for what that implies)";
  }
  o << "\n";
  return o.str();
}

}  // namespace bearing_cert
