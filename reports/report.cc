#include "reports/report.h"

#include "lib/geometry.h"

#include <stdlib.h>

#include <cfenv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "analysis/json_contract.h"
#include "analysis/pipeline.h"
#include "lib/errors.h"
#include "lib/format.h"
#include "lib/safe_output.h"
#include "reports/animation.h"
#include "reports/hardware_render.h"
#include "reports/internal/process.h"
#include "reports/render.h"
#include "reports/versions.h"

namespace bearing_cert {
namespace {

using analysis::Judgement;
using analysis::SimulationResult;

std::string Short(double x) { return FormatNumber(x, 4); }
std::string Val(double x) { return FormatValue(x); }
std::string Enc(const Interval& x) { return FormatEnclosure(x); }
std::string Opt(const std::optional<double>& x, const std::string& none) { return x ? Val(*x) : none; }

std::string ShortName(const ReportData& r) {
  std::string name = r.formation.name.substr(0, r.formation.name.find(':'));
  while (!name.empty() && name.back() == ' ') name.pop_back();
  if (name.empty() && !r.input_path.empty()) name = std::filesystem::path(r.input_path).stem().string();
  if (name.empty()) name = "the formation";
  return name;
}

// The paper's name of each hypothesis (lib/conditions.h).
std::string HypothesisLabel(const std::string& name) {
  const HypothesisSpec* h = FindHypothesis(name);
  return h ? h->title : name;
}

// (9) or (20): the hypotheses b_min is computed for.
bool IsGainCondition(const std::string& name) {
  return name == ToString(Hypothesis::kGain9) || name == ToString(Hypothesis::kGain20);
}

std::string Verdicts(Verdict v) {
  switch (v) {
    case Verdict::kVerified: return "verified";
    case Verdict::kRefuted: return "**refuted**";
    case Verdict::kInconclusive: return "**inconclusive**";
  }
  return "inconclusive";
}

std::string YesNo(const std::optional<bool>& b) { return !b ? "undecided" : (*b ? "yes" : "**NO**"); }

// Why a refuted hypothesis fails, in a few words.
std::string RefutedBrief(const ReportData& r, const CertifiedCondition& k) {
  const Interval& bmin = r.certificate.scalars.b_min;
  if (IsGainCondition(k.name) && std::isfinite(bmin.upper()) && bmin.lower() > 0)
    return HypothesisLabel(k.name) + " refuted: b = " + Short(r.design.gains.b) + ", it needs b > " +
           Short(bmin.lower());
  return HypothesisLabel(k.name) + " refuted";
}

std::string Capitalised(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

std::string Join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string s;
  for (std::size_t k = 0; k < parts.size(); ++k) s += (k ? sep : "") + parts[k];
  return s;
}

// The validation flags of `hardware` and `report --profile` that differ from their defaults.
std::string ValidationFlags(const analysis::ValidationOptions& v) {
  const analysis::ValidationOptions defaults;
  std::string s;
  if (v.runs != defaults.runs) s += " --runs " + std::to_string(v.runs);
  if (v.seed != defaults.seed) s += " --seed " + std::to_string(v.seed);
  return s;
}

std::string DefaultCommand(const ReportData& r) {
  std::string s = "bearing-cert report " + (r.input_path.empty() ? std::string("FILE") : r.input_path) + " --out DIR";
  if (r.hardware) {
    s += " --profile " + r.hardware->profile.path;
    if (r.hardware->result.validation) {
      analysis::ValidationOptions v;
      v.runs = r.hardware->result.validation->runs;
      v.seed = r.hardware->result.validation->seed;
      s += ValidationFlags(v);
    }
  }
  return s;
}

std::string DefaultHardwareCommand(const ReportOptions& o) {
  return "bearing-cert hardware " + (o.input_path.empty() ? std::string("FILE") : o.input_path) + " --profile " +
         o.profile_path + ValidationFlags(o.hardware_validation) + (o.hardware_trajectory ? "" : " --no-trajectory") +
         " --json";
}

const FigureSpec* FindFigure(const std::vector<FigureSpec>& figures, const std::string& stem) {
  for (const auto& f : figures)
    if (f.plot.stem == stem) return &f;
  return nullptr;
}

Block FigureBlock(const std::vector<FigureSpec>& figures, const std::string& stem) {
  const FigureSpec* f = FindFigure(figures, stem);
  if (!f) return Block::Paragraph("(figure `" + stem + "` was not built)");
  return Block::Figure({f->plot.stem, f->title, f->paper, f->caption});
}

// ---- sections ---------------------------------------------------------------

Section FormationSection(const ReportData& r, const std::vector<FigureSpec>& figures) {
  const Formation& f = r.formation;
  Section s{"formation", "Formation", {}};
  std::string what = "**" + Literal(f.name.empty() ? ShortName(r) : f.name) + "**: n = " + std::to_string(f.n()) +
                     " agents in R^" + std::to_string(f.d) + ", m = " + std::to_string(f.m()) + " edges, " +
                     (f.leader_follower() ? "leader–follower with leaders " : "leaderless");
  if (f.leader_follower()) {
    std::vector<std::string> l;
    for (int i : f.leaders) l.push_back(std::to_string(i));
    what += Join(l, ", ") + " (law (18), Theorem 4)";
  } else {
    what += " (law (2), Theorem 2)";
  }
  what += ". Input file: `" + (r.input_path.empty() ? std::string("(none)") : r.input_path) + "`.";
  s.blocks.push_back(Block::Paragraph(what));
  s.blocks.push_back(FigureBlock(figures, "formation"));
  return s;
}

Section RigiditySection(const ReportData& r) {
  const Formation& f = r.formation;
  const CheckCertificate& c = r.certificate.check;
  const RigidityCertificate& rig = c.rigidity;
  const SpectrumResult& sp = r.spectrum;
  Section s{"rigidity", "Bearing rigidity", {}};
  s.blocks.push_back(Block::Paragraph("Infinitesimal bearing rigidity (Definition 1, Lemma 1: rank B* = dn − d − 1 = " +
                                      std::to_string(sp.expected_rank) + "): " + Verdicts(rig.verdict) + ", by **" +
                                      rig.method + "**. " + Capitalised(rig.reason) + "."));
  std::vector<std::string> witness;
  if (rig.prime)
    witness.push_back("Witness: the rank of the integer-scaled bearing Laplacian modulo the prime " +
                      std::to_string(rig.prime) + " is " + std::to_string(rig.rank_mod_p) +
                      "; a rank modulo a prime is a lower bound on the rank over Q.");
  if (rig.rank_lower >= 0 || rig.rank_upper >= 0)
    witness.push_back("Proven bounds: " + (rig.rank_lower >= 0 ? std::to_string(rig.rank_lower) : std::string("?")) +
                      " ≤ rank B* ≤ " + (rig.rank_upper >= 0 ? std::to_string(rig.rank_upper) : std::string("?")) +
                      ".");
  witness.push_back("Floating-point estimate: rank " + std::to_string(sp.rank) + " of " +
                    std::to_string(sp.expected_rank) + " (tolerance " + Val(sp.rank_tolerance) + ", " + sp.path +
                    " path) — an estimate only; the verdict above is exact.");
  s.blocks.push_back(Block::List(witness));
  if (!rig.flex.empty()) {
    // The agents that move (v_i ≠ 0), at most 64: a flex of a large formation
    // is often local (a dangling agent), and its zeros say nothing.
    std::ostringstream o;
    auto entry = [&](int i, int k) {
      const std::size_t q = static_cast<std::size_t>(f.d) * i + k;
      return q < rig.flex.size() ? rig.flex[q] : std::string("?");
    };
    int moving = 0, shown = 0;
    for (int i = 0; i < f.n(); ++i) {
      bool zero = true;
      for (int k = 0; k < f.d; ++k) zero = zero && entry(i, k) == "0";
      if (zero) continue;
      if (++moving > 64) continue;
      ++shown;
      o << "v_" << i << " = (";
      for (int k = 0; k < f.d; ++k) o << (k ? ", " : "") << entry(i, k);
      o << ")\n";
    }
    if (moving > shown) o << "... (" << moving - shown << " more moving agents in certificate.json)\n";
    if (moving < f.n()) o << "v_i = 0 for the other " << f.n() - moving << " agents\n";
    s.blocks.push_back(Block::Paragraph(
        "The exact rational infinitesimal flex v (B* v = 0, v outside span{1 ⊗ I_d, p*}): moving the agents along v "
        "keeps every bearing to first order, so p* is not determined by its bearings."));
    s.blocks.push_back(Block::Code(o.str()));
  }
  Table t{{"quantity", "estimate", "certified enclosure", "how"}, {}};
  auto eig = [&](const std::string& name, const EigenEstimate& e, const Enclosure& en) {
    t.rows.push_back({name, Val(ClampToEnclosure(e.value, en.range)),
                      Enc(en.range) + (en.tight ? "" : " (lower bound trivial)"), Literal(en.method)});
  };
  eig("λ_{d+2}(B*)", sp.lambda_d2, c.spectrum.lambda_d2);
  eig("λ_{d+2}(B*_w) (1/‖e*‖-weighted)", sp.lambda_w, c.spectrum.lambda_w);
  if (f.leader_follower()) {
    eig("λ_min(B*_ff)", sp.lambda_ff, c.spectrum.lambda_ff);
    eig("λ_min((B*_w)_ff)", sp.lambda_w_ff, c.spectrum.lambda_w_ff);
  }
  eig("‖H‖²", sp.H_norm2, c.spectrum.H_norm2);
  eig("‖B*‖", sp.B_norm, c.spectrum.B_norm);
  t.rows.push_back({"d*_min (all pairs)", Val(boost::numeric::median(c.dmin)), Enc(c.dmin), "interval arithmetic"});
  t.rows.push_back({"scale s*", Val(boost::numeric::median(c.s_star)), Enc(c.s_star), "interval arithmetic"});
  s.blocks.push_back(
      Block::Paragraph("Spectral quantities the conditions use (estimate, then certified enclosure of the "
                       "exact value, printed with outward rounding):"));
  s.blocks.push_back(Block::Tab(t));
  if (!sp.ok) s.blocks.push_back(Block::Paragraph("Warning from the eigen-solver: " + Literal(sp.message)));
  return s;
}

Section HypothesesSection(const ReportData& r) {
  const CertifyResult& c = r.certificate;
  Section s{"hypotheses", "Hypotheses of Theorem " + c.theorem, {}};
  s.blocks.push_back(Block::Paragraph(
      "Every hypothesis of Theorem " + c.theorem + (c.theorem == "2" ? " (leaderless)" : " (leader–follower)") +
      ", decided in interval arithmetic on the whole enclosure: **verified** means it certainly holds for the exact "
      "input, **refuted** that it certainly fails, **inconclusive** that the enclosures overlap."));
  Table t{{"hypothesis", "left side", "relation", "right side", "verdict", "note"}, {}};
  const RigidityCertificate& rig = c.check.rigidity;
  t.rows.push_back({"infinitesimal bearing rigidity (Def. 1)", "rank B*", "=",
                    "dn − d − 1 = " + std::to_string(rig.expected_rank), Verdicts(rig.verdict), rig.method});
  if (c.theorem == "4")
    t.rows.push_back(
        {"B*_ff ≻ 0 (leaders fix the formation)", "λ_min(B*_ff) = " + Enc(c.check.spectrum.lambda_ff.range), ">", "0",
         Verdicts(c.check.spectrum.lambda_ff.range.lower() > 0
                      ? Verdict::kVerified
                      : (c.check.spectrum.lambda_ff.range.upper() <= 0 ? Verdict::kRefuted : Verdict::kInconclusive)),
         "from the certified enclosure"});
  for (const CertifiedCondition& k : c.conditions)
    t.rows.push_back({HypothesisLabel(k.name) + " `" + k.name + "`", k.lhs_label + " = " + Enc(k.lhs), k.relation,
                      k.rhs_label + " = " + Enc(k.rhs), Verdicts(k.verdict), k.note});
  s.blocks.push_back(Block::Tab(t));
  std::string concl = "Conclusion (Theorem " + c.theorem + "): " + Verdicts(c.conclusion);
  if (c.conclusion == Verdict::kVerified) {
    concl += ": p(t) reaches p* at t0 + T, every inter-agent distance stays above γ, u is bounded and C¹";
    if (c.scalars.peak_input_bound) concl += ", ‖u‖ ≤ " + FormatBound(c.scalars.peak_input_bound->upper(), true);
  } else {
    concl +=
        ": the theorem does not guarantee convergence at t0 + T, collision avoidance or a bounded C¹ input for "
        "this formation and start (its conditions are sufficient, not necessary)";
  }
  s.blocks.push_back(Block::Paragraph(concl + "."));
  if (!c.normalization_note.empty()) s.blocks.push_back(Block::Paragraph("Note: " + Literal(c.normalization_note)));
  s.blocks.push_back(Block::Paragraph(
      "Each claim is decided on its own evidence" + std::string(c.normalized ? " (for the normalised start p0')" : "") +
      ": **verified** when a theorem whose hypotheses are all verified gives it, **refuted** only by a proof against "
      "it, **inconclusive** otherwise. The simulation below is evidence for this one start, reported as measured; it "
      "never verifies or refutes a claim."));
  Table ct{{"claim", "certificate", "why"}, {}};
  for (const CertifiedClaim& k : c.claims)
    ct.rows.push_back({Literal(k.claim), Verdicts(k.verdict), Literal(k.reason)});
  s.blocks.push_back(Block::Tab(ct));
  return s;
}

std::string Meets(double b, const Interval& thr) {
  if (!(thr.upper() < INFINITY) && thr.lower() <= 0) return "undecided (no finite enclosure)";
  if (b > thr.upper()) return "met: b = " + Short(b) + " > " + FormatBound(thr.upper(), true);
  if (b <= thr.lower()) return "**not met**: b = " + Short(b) + " ≤ " + FormatBound(thr.lower(), false);
  return "undecided: b lies inside the enclosure";
}

Section GainsSection(const ReportData& r) {
  const DesignResult& d = r.design;
  const CertifiedScalars& sc = r.certificate.scalars;
  const Gains& g = d.gains;
  const bool rigid_est = r.spectrum.rigid_estimate();
  auto est = [&](double x) { return rigid_est ? Val(x) : std::string("n/a"); };
  Section s{"gains", "Gains against the paper's b_min and the sharp thresholds", {}};
  std::string gains = "a = " + Val(g.a) + ", b = " + Val(g.b) + ", h = " + Val(g.h) + ", T = " + Val(g.T) + " s";
  if (g.T_bar)
    gains += ", T̄ = " + Val(*g.T_bar) + " s (schedule (23): μ stays finite at t0 + T)";
  else
    gains += " (schedule (3))";
  gains += "; γ = " + Val(d.gamma) + ".";
  s.blocks.push_back(Block::Paragraph("Gains: " + gains));
  const std::string eq = d.leader_follower ? "(20)" : "(9)";
  Table t{{"threshold", "estimate", "certified enclosure", "meaning", "the chosen gain"}, {}};
  t.rows.push_back({"b_min " + eq, est(ClampToEnclosure(d.b_min, sc.b_min)), Enc(sc.b_min),
                    "the paper's sufficient condition " + eq + " ⇔ b > b_min", Meets(g.b, sc.b_min)});
  t.rows.push_back({"b > 1/(h λ_w)", est(ClampToEnclosure(d.b_sharp_bounded, sc.b_sharp_bounded)),
                    Enc(sc.b_sharp_bounded), "sharp asymptotic threshold for a bounded u (docs/theory.md §4, local)",
                    Meets(g.b, sc.b_sharp_bounded)});
  t.rows.push_back({"b > 2/(h λ_w)", est(ClampToEnclosure(d.b_sharp_c1, sc.b_sharp_c1)), Enc(sc.b_sharp_c1),
                    "sharp asymptotic threshold for a C¹ u (docs/theory.md §4, local)", Meets(g.b, sc.b_sharp_c1)});
  const bool gamma_ok = d.gamma < sc.gamma_max.lower();
  t.rows.push_back({"γ_max of (7)", Val(ClampToEnclosure(d.gamma_max, sc.gamma_max)), Enc(sc.gamma_max),
                    "largest collision radius (7) allows",
                    gamma_ok ? "met: γ = " + Short(d.gamma) + " < " + FormatBound(sc.gamma_max.lower(), false)
                             : (d.gamma >= sc.gamma_max.upper() ? "**not met**: γ = " + Short(d.gamma)
                                                                : "undecided for γ = " + Short(d.gamma))});
  t.rows.push_back({"ᾱ, β̄ (rates of (11))",
                    est(ClampToEnclosure(d.alpha, sc.alpha)) + ", " + est(ClampToEnclosure(d.beta, sc.beta)),
                    Enc(sc.alpha) + ", " + Enc(sc.beta),
                    "‖δ(t)‖ ≤ μ^{−β̄} e^{−ᾱ(t−t0)} ‖δ(t0)‖ when the hypotheses hold", "h β̄ = " + est(g.h * d.beta)});
  t.rows.push_back({"peak input bound (12)–(14)", d.peak_input_bound ? Val(*d.peak_input_bound) : "none",
                    sc.peak_input_bound ? "≤ " + FormatBound(sc.peak_input_bound->upper(), true) : "no finite bound",
                    "bound on ‖u‖ over the whole horizon", sc.peak_input_bound ? "certified" : "h β̄ < 1 with (3)"});
  s.blocks.push_back(Block::Tab(t));
  if (rigid_est && d.b_sharp_c1 > 0 && std::isfinite(d.b_min) && std::isfinite(d.b_sharp_c1))
    s.blocks.push_back(Block::Paragraph(
        "The paper's " + eq + " asks for b > " + Short(d.b_min) + "; the sharp C¹ threshold is " + Short(d.b_sharp_c1) +
        ", so " + eq + " is " + Short(d.b_min / d.b_sharp_c1) +
        "× more demanding here. The sharp thresholds are local statements about the tail near p* for generic starts "
        "(docs/theory.md §4), not a global certificate; the simulation below tests them."));
  return s;
}

// The integrator and the coordinates the run actually used (SimulationResult::method,
// ::coordinates, ::rtol), in words: never the options' defaults.
std::string IntegratorWords(const SimulationResult& sim) {
  std::string method = sim.method.empty() ? std::string("an unrecorded Runge–Kutta pair") : sim.method;
  // The result spells the pair with ASCII hyphens ("Dormand-Prince 5(4)"); the report uses the en dash.
  for (std::size_t at = method.find("Dormand-Prince"); at != std::string::npos; at = method.find("Dormand-Prince"))
    method.replace(at, 14, "Dormand–Prince");
  std::string where;
  if (sim.coordinates == "polar")
    where = " in polar coordinates δ = e^z·y, ‖y‖ = 1";
  else if (sim.coordinates == "deviation")
    where = " on the deviation δ";
  else if (!sim.coordinates.empty())
    where = " in " + Literal(sim.coordinates) + " coordinates";
  return "a controlled " + Literal(method) + " step" + where + " (relative tolerance " + Short(sim.rtol) +
         "; docs/theory.md §5)";
}

Section SimulationSection(const ReportData& r, const std::vector<FigureSpec>& figures) {
  const SimulationResult& sim = r.simulation;
  Section s{"simulation", "Simulation: the paper's figures", {}};
  std::string intro =
      std::string("The law ") + (sim.leader_follower ? "(18) with fixed leaders" : "(2)") + " simulated from p(t0)" +
      (r.simulated_normalized ? "' (the normalised start the certificate is for)" : "") + " with schedule " +
      (sim.schedule23 ? "(23), T̄ = " + Short(*sim.gains.T_bar) + " s" : std::string("(3)")) +
      ", integrated in s = ln μ with " + IntegratorWords(sim) + ", then " + Short(sim.post_time) +
      " s after t0 + T with μ̇ = 0. Status: **" + analysis::ToString(sim.status) +
      "** (s-phase ended: " + analysis::ToString(sim.stop) + " at s = " + Short(sim.s_end) + "; " +
      std::to_string(sim.steps) + " accepted steps, " + std::to_string(sim.rejected_steps) + " rejected)." +
      (sim.message.empty() ? "" : " " + Literal(sim.message) + ".") +
      " Everything in this section is a floating-point measurement, not a certificate.";
  s.blocks.push_back(Block::Paragraph(intro));
  for (const char* stem : {"initial", "trajectories", "error_t", "error_s", "inputs", "inputs_s", "min_distance"}) {
    s.blocks.push_back(FigureBlock(figures, stem));
    if (std::string(stem) == "trajectories")
      s.blocks.push_back(Block::Animation(
          {kAnimationStem, "The trajectories, animated", "",
           "Each agent moves along its simulated path from p(t0) to the target (crosses), at instants uniform in t "
           "over "
           "the simulated time" +
               std::string(r.formation.d > 2 ? ", in an oblique view of the first three coordinates" : "") +
               "; a measurement of the simulation, not a certificate."}));
  }

  Table t{{"measured", "value", "compare with"}, {}};
  t.rows.push_back({"‖δ(t0)‖", Val(sim.delta0), ""});
  t.rows.push_back({"‖δ(t0 + T)‖ (end of the s-phase)", Val(sim.delta_final),
                    "tolerance · ‖δ(t0)‖ = " + Short(sim.tolerance * sim.delta0)});
  if (sim.post_time > 0) t.rows.push_back({"‖δ(t0 + T + " + Short(sim.post_time) + " s)‖", Val(sim.delta_after), ""});
  t.rows.push_back({"time to ‖δ‖ ≤ " + Short(sim.tolerance) + " ‖δ(t0)‖",
                    sim.time_to_tolerance ? Val(*sim.time_to_tolerance) + " s" : std::string("not reached"),
                    "T = " + Short(sim.gains.T) + " s"});
  t.rows.push_back({"minimum inter-agent distance",
                    Val(sim.min_distance) + " at t − t0 = " + Short(sim.min_distance_t) + " s",
                    "γ = " + Short(sim.gamma)});
  const auto peak = sim.PeakInput();
  t.rows.push_back({"peak ‖u‖",
                    peak ? Val(*peak) + " at t − t0 = " + Short(sim.peak_input_t) + " s"
                         : "unbounded or overflows (ln max ‖u‖ = " + Short(sim.log_peak_input) + ")",
                    sim.peak_input_bound ? "bound (12)–(14) = " + Short(*sim.peak_input_bound) : "no finite bound"});
  t.rows.push_back({"**tail exponent κ** = −d ln‖δ‖/ds",
                    sim.tail_exponent ? Val(*sim.tail_exponent) : "not measured (tail not reached)",
                    "predicted bλ = " + Short(sim.predicted_tail_exponent) + " (λ = " + Short(sim.lambda_w) + ")"});
  t.rows.push_back({"d ln‖u‖/ds in the tail", Opt(sim.tail_u_slope, "not measured"),
                    "predicted 1/h − bλ = " + Short(sim.predicted_u_slope) + " (bounded iff < 0)"});
  t.rows.push_back({"d ln‖du/dt‖/ds in the tail", Opt(sim.tail_du_slope, "not measured"),
                    "predicted 2/h − bλ = " + Short(sim.predicted_du_slope) + " (C¹ iff < 0)"});
  if (sim.input_jump_at_T)
    t.rows.push_back({"jump of u at t0 + T (schedule (23))", Val(*sim.input_jump_at_T), "0 for a C¹ input"});
  s.blocks.push_back(Block::Paragraph(
      sim.tail_exponent ? "**Tail exponent**: the measured κ = " + Short(*sim.tail_exponent) +
                              " against the predicted bλ = " + Short(sim.predicted_tail_exponent) + " (fitted on " +
                              std::to_string(sim.tail_points) + " steps with s in [" + Short(sim.tail_s_begin) + ", " +
                              Short(sim.tail_s_end) + "])."
                        : "**Tail exponent**: not measured — the integration did not reach the tail ‖δ‖ ≤ " +
                              Short(r.simulate_options.tail_start) + " ‖δ(t0)‖ before t0 + T; the predicted bλ is " +
                              Short(sim.predicted_tail_exponent) + "."));
  s.blocks.push_back(Block::Tab(t));
  Table j{{"judgement", "claim", "holds", "evidence"}, {}};
  for (const Judgement& jd : sim.judgements)
    j.rows.push_back({"`" + jd.name + "`", Literal(jd.claim), YesNo(jd.holds), Literal(jd.evidence)});
  s.blocks.push_back(Block::Paragraph("Judgements from the simulation (yes / NO / undecided, with the rule applied):"));
  s.blocks.push_back(Block::Tab(j));
  return s;
}

// ---- the trajectory certificate ---------------------------------------------

// A certified value's two cells: the enclosure and the tube centre's estimate
// (clamped into it, so the printed estimate lies inside the printed enclosure).
std::pair<std::string, std::string> TubeCells(const TubeValue& v) {
  if (!v.certified) return {"not certified", "—"};
  return {Enc(v.range), Val(v.value)};
}

Section TrajectorySection(const ReportData& r, const std::vector<FigureSpec>& figures) {
  const TrajectoryCertificate& t = r.trajectory;
  const SimulationResult& sim = r.simulation;
  const std::string start = r.simulated_normalized ? "p0'" : "p0";
  Section s{"trajectory", "Trajectory certificate: a validated tube around the simulation", {}};
  std::string intro =
      "A validated enclosure of the closed loop " + std::string(r.formation.leader_follower() ? "(18)" : "(2)") +
      " under schedule " + (t.schedule23 ? "(23)" : "(3)") + " from t0 for " +
      (t.radius > 0 ? "every start in the box " + start + " ± " + Short(t.radius) + " (coordinate by coordinate)"
                    : "the start " + start + " the simulation uses") +
      " (docs/theory.md §8): in s = ln μ, an interval Taylor step for the tube's centre and a logarithmic-norm "
      "(Gronwall) bound for its radius" +
      (t.schedule23 ? ", up to t0 + T" : ", until it enters a certified basin around the target") + ". " +
      std::to_string(t.steps) + " steps; " + (t.completed ? "complete" : "**not complete**") +
      (t.stop_reason.empty() ? "" : " (" + Literal(t.stop_reason) + ")") +
      ". Unlike the sufficient conditions above, this certificate is about the specific gains and start; what it "
      "verifies holds for the exact trajectory, and the simulation's curves in its figures are estimates only.";
  s.blocks.push_back(Block::Paragraph(intro));
  if (t.retargeted)
    s.blocks.push_back(Block::Paragraph(
        "The start misses p*'s centroid or scale (every real leaderless start does): the trajectory converges to "
        "p*' = p̄0 + (s0/s*)(p* − p̄*), the target shape at the start's own centroid and scale (same bearings), "
        "and δ below is measured against p*'."));
  Table claims{{"claim", "verdict", "evidence"}, {}};
  for (const TrajectoryClaim& k : t.claims)
    claims.rows.push_back({"`" + k.name + "`", Verdicts(k.verdict), Literal(k.evidence)});
  s.blocks.push_back(Block::Tab(claims));
  s.blocks.push_back(Block::Paragraph("Conclusion of the trajectory certificate: " + Verdicts(t.conclusion) + "."));

  Table v{{"quantity", "certified enclosure", "tube centre (estimate)", "simulation (estimate)", "compare with"}, {}};
  auto row = [&](const std::string& name, const TubeValue& x, const std::string& simulated, const std::string& with) {
    const auto [enc, est] = TubeCells(x);
    v.rows.push_back({name, enc, est, simulated, with});
  };
  row("min over t ≥ t0, i ≠ j of ‖p_i − p_j‖", t.min_distance, Val(sim.min_distance), "γ = " + Short(sim.gamma));
  const auto peak = sim.PeakInput();
  row("peak ‖u‖ over [t0, t0 + T)", t.peak_input, peak ? Val(*peak) : "unbounded or overflows",
      r.certificate.scalars.peak_input_bound
          ? "bound (12)–(14) ≤ " + FormatBound(r.certificate.scalars.peak_input_bound->upper(), true)
          : "no finite bound (12)–(14)");
  row("peak ‖u_i‖ over [t0, t0 + T) and i", t.peak_agent_input, "—", "");
  if (t.schedule23)
    row("‖δ(t0 + T)‖", t.delta_at_T, t.retargeted ? "— (the simulation measures against p*)" : Val(sim.delta_final),
        "tolerance · ‖δ(t0)‖ = " + Short(sim.tolerance * sim.delta0));
  s.blocks.push_back(Block::Paragraph(
      "Certified values (the exact value lies in the enclosure, printed with outward rounding; the tube centre and "
      "the simulation are floating-point estimates):"));
  s.blocks.push_back(Block::Tab(v));
  if (!t.schedule23) {
    Table b{{"basin (schedule (3))", "value"}, {}};
    if (t.basin.entered) {
      b.rows.push_back({"entered at s = ln μ", Val(t.basin.s) + " (t − t0 ≈ " + Short(t.basin.t) + " s, an estimate)"});
      b.rows.push_back({"‖δ′‖ there (certified enclosure)", Enc(t.basin.radius)});
      b.rows.push_back({"proven rate κ: ‖δ′(s)‖ ≤ r·exp(−κ ∫ c) after it", Enc(t.basin.rate)});
      b.rows.push_back({"b·h·κ (input bounded when > 1, C¹ when > 2)", Enc(t.basin.bh_kappa)});
    } else {
      b.rows.push_back({"entered", "**no**: the tube did not reach a certified basin"});
    }
    s.blocks.push_back(Block::Tab(b));
  }
  s.blocks.push_back(FigureBlock(figures, "tube_error"));
  s.blocks.push_back(FigureBlock(figures, "tube_min_distance"));
  return s;
}

Section NotVerifiedSection(const ReportData& r) {
  const CertifyResult& c = r.certificate;
  const SimulationResult& sim = r.simulation;
  Section s{"not-verified", "What was not verified, and why", {}};
  std::vector<std::string> items;
  if (c.check.rigidity.verdict == Verdict::kRefuted)
    items.push_back("The target is **not infinitesimally bearing rigid** (" + c.check.rigidity.method +
                    "): its bearings do not determine p*, so no choice of gains makes Theorem " + c.theorem +
                    " apply; the simulation converges, if at all, to some formation with the same bearings.");
  if (c.check.rigidity.verdict == Verdict::kInconclusive)
    items.push_back("Bearing rigidity could not be decided: " + Literal(c.check.rigidity.reason) + ".");
  for (const CertifiedCondition& k : c.conditions) {
    if (k.verdict == Verdict::kRefuted)
      items.push_back(
          HypothesisLabel(k.name) + " is **refuted**" + (k.note.empty() ? "" : " (" + Literal(k.note) + ")") +
          ": Theorem " + c.theorem +
          "'s guarantees do not follow for this formation and start. The paper's "
          "conditions are sufficient, not necessary: the simulation shows what happens for this start only.");
    if (k.verdict == Verdict::kInconclusive)
      items.push_back(HypothesisLabel(k.name) +
                      " is **inconclusive**: the certified enclosures of its two sides overlap" +
                      (k.note.empty() ? "" : " (" + Literal(k.note) + ")") + ".");
  }
  for (const auto* e : {&c.check.spectrum.lambda_d2, &c.check.spectrum.lambda_w})
    if (!e->tight) {
      items.push_back(
          "Some spectral lower bounds are the trivial 0 (no positive definiteness could be proven, or the "
          "formation is beyond the size where it is attempted): the conditions that need them cannot be verified.");
      break;
    }
  items.push_back(
      "The simulation (figures, measured values, judgements) is floating-point integration with relative "
      "tolerance " +
      Short(r.simulation.rtol) + ", not a certificate; it covers this one start p(t0) only.");
  items.push_back(
      "The tail exponent and the sharp thresholds b > 1/(hλ_w), b > 2/(hλ_w) are asymptotic statements about "
      "the linearised tail near p* (docs/theory.md §4) for generic starts; they are compared with the simulation, "
      "not proven.");
  if (sim.schedule23)
    items.push_back(
        "Schedule (23) (T̄ = " + Short(*sim.gains.T_bar) + " s > T) keeps the gain finite" +
        (c.start_equilibrium.verdict == Verdict::kVerified
             ? std::string("; this start is an equilibrium (F(δ(t0)) = 0, decided exactly), so nothing moves: "
                           "δ(t) = δ(t0) and u = 0, without a jump at t0 + T.")
             : std::string(", so δ(t0 + T) ≠ 0, and u jumps at t0 + T (the start is no equilibrium): the paper's "
                           "convergence at T and C¹ input are not claimed for it.")));
  items.push_back(
      "Single integrators ṗ_i = u_i are simulated: no unicycle dynamics, hand-position linearisation, "
      "control sampling, bearing noise or motion-capture errors (paper §VI).");
  if (r.simulated_normalized)
    items.push_back("The certificate and the simulation are for the normalised start p0', not the file's p0: " +
                    Literal(c.normalization_note) + ".");
  else if (!c.normalization_note.empty())
    items.push_back("Normalisation: " + Literal(c.normalization_note) + ".");
  if (sim.status != analysis::SimulationStatus::kOk)
    items.push_back("The simulation ended with status " + std::string(analysis::ToString(sim.status)) + ": " +
                    Literal(sim.message) + ".");
  for (const std::string& n : sim.notes) items.push_back("Simulation note: " + Literal(n) + ".");
  if (!r.spectrum.ok) items.push_back("Eigen-solver warning: " + Literal(r.spectrum.message) + ".");
  s.blocks.push_back(Block::List(items));
  return s;
}

// The hardware verdict in a few words, as `hardware` prints it.
std::string HardwareVerdictWords(const analysis::HardwareResult& h) {
  const bool certified = h.certificate.verdict == Verdict::kVerified && !h.falsified;
  return std::string(certified     ? "certified"
                     : h.falsified ? "FALSIFIED by validation"
                                   : "NOT certified") +
         " (" + ToString(h.certificate.verdict) + ")";
}

std::string Num(double x) { return FormatNumber(x, 0); }

std::string Samples(int n) { return std::to_string(n) + (n == 1 ? " sample" : " samples"); }

Section HardwareSection(const ReportData& r, const std::vector<FigureSpec>& figures) {
  const HardwareReport& hw = *r.hardware;
  const analysis::HardwareResult& h = hw.result;
  const RobotProfile& p = hw.profile.profile;
  const HardwareCertificate& hc = h.certificate;
  const HardwareBounds& B = hc.bounds;
  const std::string file = r.input_path.empty() ? "FILE" : r.input_path;
  const std::string what = p.unicycle() ? "wheel speed" : "speed";
  const std::string limit_name = p.unicycle() ? "max_wheel_speed" : "max_speed";
  const HardwareRequirement* peak = hc.Find(p.unicycle() ? "peak_wheel_speed" : "peak_speed");
  Section s{"hardware", "Hardware deployment", {}};

  const bool certified = hc.verdict == Verdict::kVerified && !h.falsified;
  std::string verdict = "**Hardware verdict: " + HardwareVerdictWords(h) + "**";
  if (certified)
    verdict +=
        ": every requirement below is verified for these gains and this profile, and no validation run "
        "exceeded a certified bound.";
  else if (h.falsified)
    verdict +=
        ": a validation run exceeded a certified bound — the certificate is wrong or its model does not "
        "describe these robots.";
  else if (hc.verdict == Verdict::kRefuted)
    verdict += ": at least one requirement below is refuted for these gains.";
  else
    verdict += ": at least one requirement below could not be decided (nothing was refuted).";
  s.blocks.push_back(Block::Paragraph(verdict));
  s.blocks.push_back(Block::Paragraph(
      "For the robot profile `" + Literal(hw.profile.path) + "`" +
      (p.name.empty() ? std::string() : " (" + Literal(p.name) + ")") + ", the hardware stage ran once, exactly as `" +
      Literal(hw.command) +
      "` runs it: it **chooses its own gains** for the profile (T from the profile, schedule (23)), re-certifies "
      "them in interval arithmetic and validates them on simulated robots (docs/theory.md §7.1). These are not the "
      "file's gains certified in the sections above. `hardware.json` beside this report is that command's output. "
      "The report's exit status stays `certify`'s for the formation (" +
      std::to_string(r.certificate.ExitCode()) + "); `hardware` alone would exit " + std::to_string(h.ExitCode()) +
      "." +
      (r.certificate.normalized
           ? " The hardware stage uses the file's start p0, not the normalised start p0' the certificate above is for."
           : "")));

  // The profile.
  Table pt{{"profile", "value", "note"}, {}};
  pt.rows.push_back(
      {"model", ToString(p.model),
       p.unicycle() ? "differential drive through a hand point ℓ ahead of the axle" : "velocity-controlled, ṗ = u"});
  if (p.unicycle()) {
    pt.rows.push_back({"look\\_ahead ℓ", Num(p.look_ahead) + " m", ""});
    pt.rows.push_back(
        {"wheel\\_track W", Num(p.wheel_track) + " m", "wheel factor sqrt(1 + (W/2ℓ)²) = " + Enc(B.wheel_factor)});
  }
  pt.rows.push_back({Literal(limit_name), Num(p.speed_limit()) + " m/s", "the limit the speed requirements use"});
  pt.rows.push_back({"control\\_rate", Num(p.control_rate) + " Hz", "Δt = " + Num(p.sample_period()) + " s"});
  pt.rows.push_back({"latency", Num(p.latency) + " s", "D = " + Samples(B.delay_samples) + " of delay"});
  pt.rows.push_back({"bearing\\_noise σ", Num(p.bearing_noise) + " rad", "standard deviation of each bearing's angle"});
  pt.rows.push_back({"noise\\_bound η", Num(p.noise_bound) + " rad",
                     p.noise_bound_given
                         ? "given by the profile"
                         : "**default**: 4σ (not in the profile), an assumption; give the sensor's real "
                           "bound as noise\\_bound"});
  pt.rows.push_back({"T", Num(p.T) + " s", "settling time: the gains' T"});
  pt.rows.push_back(
      {"final\\_error tolerance", Val(B.final_error_tolerance) + " m",
       B.final_error_default ? "**default**: 1 % of s* (rounded down; not in the profile)" : "given by the profile"});
  auto range = [&](const char* name, const std::optional<GainRange>& g) {
    if (g) pt.rows.push_back({std::string("search bounds on ") + name, "[" + Num(g->lo) + ", " + Num(g->hi) + "]", ""});
  };
  range("a", p.a_bounds);
  range("b", p.b_bounds);
  range("h", p.h_bounds);
  range("T̄", p.T_bar_bounds);
  pt.rows.push_back({"SHA-256 of the profile", "`" + hw.profile.sha256 + "`", ""});
  s.blocks.push_back(Block::Tab(pt));

  // The gains.
  const Gains& g = h.gains;
  std::string status;
  if (!h.relaxed.empty())
    status = "**NOT certified**";
  else if (hc.verdict == Verdict::kVerified)
    status = h.falsified ? "**certified, but FALSIFIED by validation**" : "**certified**";
  else
    status = "**not certified** (" + std::string(ToString(hc.verdict)) + ")";
  std::string gains = std::string("Gains ") + (h.searched ? "chosen by the search" : "given") + ", " + status +
                      ": a = " + Num(g.a) + ", b = " + Num(g.b) + ", h = " + Num(g.h) + ", T = " + Num(g.T) +
                      " s, T̄ = " + Num(*g.T_bar) + " s.";
  if (!h.relaxed.empty()) {
    std::vector<std::string> names;
    for (const auto& n : h.relaxed) names.push_back("`" + n + "`");
    gains += " No gains meet every requirement (floating-point search); these meet all but " + Join(names, ", ") + ".";
  }
  if (h.searched) gains += " Search: " + Literal(h.algorithm) + "; " + std::to_string(h.evaluations) + " evaluations.";
  gains += " `bearing-cert certify " + Literal(file) + " --a " + Num(g.a) + " --b " + Num(g.b) + " --h " + Num(g.h) +
           " --T " + Num(g.T) + " --T-bar " + Num(*g.T_bar) + "` decides the theorem's hypotheses for the same gains.";
  s.blocks.push_back(Block::Paragraph(gains));

  // The requirements.
  s.blocks.push_back(Block::Paragraph(
      "Each requirement decided in interval arithmetic on the whole enclosure (tri-state, as the hypotheses above); "
      "the margin is positive when met (rhs − lhs, or lhs − rhs for \">\"; the signed lhs − rhs for \"=\"):"));
  Table rt{{"requirement", "verdict", "left side", "relation", "right side", "margin", "note"}, {}};
  for (const HardwareRequirement& q : hc.requirements)
    rt.rows.push_back({"`" + q.name + "`" + (q.hypothesis ? " (hypothesis)" : ""), Verdicts(q.verdict),
                       q.lhs_label + " = " + Enc(q.lhs), q.relation, q.rhs_label + " = " + Enc(q.rhs), Enc(q.margin),
                       q.note});
  s.blocks.push_back(Block::Tab(rt));
  std::vector<std::string> bounds;
  bounds.push_back("k\\_max = a + bh/(T̄ − T) = " + Enc(B.k_max) + "; λ\\_max ≤ " +
                   FormatBound(B.lambda_max.upper(), true) +
                   " (block Gershgorin); largest degree of an agent that moves " + std::to_string(B.degree_max) + ".");
  bounds.push_back(
      "Certified " + what + " bounds: " + Enc(B.command_any_state) +
      " at every state and bearing error (c · k\\_max · deg\\_max)" +
      (B.has_peak_input ? "; " + Enc(B.command_model) + " for the continuous-time model plus the noise term" : "") +
      "; at t0 with exact bearings the input already takes " + Enc(B.command_at_t0) + ".");
  bounds.push_back("Sharp thresholds at h = " + Short(g.h) + " (estimates, docs/theory.md §4): b > " +
                   Short(h.b_sharp_bounded) + " bounded, b > " + Short(h.b_sharp_c1) + " C¹.");
  s.blocks.push_back(Block::List(bounds));

  // Infeasibility.
  if (!h.shortfalls.empty() || !h.fixes.empty()) {
    std::vector<std::string> items;
    for (const auto& sf : h.shortfalls)
      items.push_back("`" + sf.requirement + "` fails by a factor of " + Short(sf.ratio) + " at the offered gains");
    for (const auto& fx : h.fixes)
      if (fx.found) items.push_back("Certified fix: " + Literal(fx.text) + ".");
    s.blocks.push_back(Block::Paragraph(
        "**Infeasibility** (the shortfalls are floating-point estimates): the requirements the offered gains miss, "
        "and each single change of the profile or the formation with which a fresh search certified every "
        "requirement:"));
    s.blocks.push_back(Block::List(items));
  }

  // Validation.
  if (h.validation) {
    const analysis::ValidationResult& v = *h.validation;
    s.blocks.push_back(Block::Paragraph(
        "**Validation — measurements of simulated robots, not certificates**: " + std::to_string(v.runs) +
        " runs (seed " + std::to_string(v.seed) + ") of simulated " + ToString(p.model) + "s at the file's start" +
        (p.unicycle() ? " with random headings" : "") + ": zero-order hold at " + Num(p.control_rate) + " Hz, " +
        Samples(v.delay_samples) + " of latency, Gaussian bearing errors truncated at η on every directed edge, " +
        what +
        " saturation at the limit. A run succeeds when its final error is within the tolerance and every distance "
        "stays above γ."));
    Table vt{{"measured (simulation)", "value", "compare with"}, {}};
    vt.rows.push_back({"success rate", Val(v.success_rate), std::to_string(v.runs) + " runs"});
    vt.rows.push_back(
        {"max final error ‖p(t0 + T) − p*‖", Val(v.max_final_error),
         "tolerance " + Val(B.final_error_tolerance) + (B.final_error_default ? " (default 1 % of s*)" : "")});
    vt.rows.push_back({"min distance between controlled points", Val(v.min_distance), "γ = " + Val(h.gamma)});
    vt.rows.push_back({"peak commanded " + what, Val(v.peak_command) + " m/s",
                       "limit " + Val(p.speed_limit()) + " m/s; certified bound " +
                           (peak ? FormatBound(peak->lhs.upper(), true) + " m/s" : std::string("none"))});
    vt.rows.push_back({"runs hitting the limit", std::to_string(v.runs_hitting_limit) + " of " + std::to_string(v.runs),
                       std::to_string(v.saturated_samples) + " saturated (robot, sample) pairs"});
    vt.rows.push_back({"runs above the certified bound", std::to_string(v.exceed_model_bound),
                       std::to_string(v.exceed_any_state_bound) + " above the any-state bound; any run above a "
                                                                  "certified bound falsifies the certificate"});
    s.blocks.push_back(Block::Tab(vt));
    if (h.falsified)
      s.blocks.push_back(Block::Paragraph("**FALSIFIED**: " + std::to_string(v.exceed_model_bound) +
                                          " run(s) exceeded a certified bound."));
  } else {
    s.blocks.push_back(Block::Paragraph("No validation was run."));
  }
  s.blocks.push_back(FigureBlock(figures, kHardwareFigureStem));

  std::vector<std::string> limits;
  if (!p.noise_bound_given)
    limits.push_back(
        "η = 4σ is an assumption, not a property of the sensor: Gaussian errors have no hard bound, and "
        "every noise term above needs one (docs/theory.md §7.1).");
  limits.push_back(
      "`sampled_data` is a sufficient condition on the linearisation at p* (local); it is never refuted, and the "
      "unicycle's rotation within a period is not in it.");
  limits.push_back(
      "`final_error` rests on the envelope (11), which is not tight: it is verified or inconclusive, never refuted.");
  limits.push_back(
      "The certified peak of the model holds for the continuous-time model along the exact trajectory plus the noise "
      "term; the sampled, delayed, noisy robots may leave that model, which the validation measures.");
  s.blocks.push_back(Block::Paragraph("What the hardware certificate does not cover:"));
  s.blocks.push_back(Block::List(limits));
  return s;
}

// The report command with --force: rerunning it replaces this report's directory
// (which a report refuses to overwrite without it).
std::string WithForce(const std::string& cmd) {
  const std::string flag = " --force";
  for (std::size_t at = cmd.find(flag); at != std::string::npos; at = cmd.find(flag, at + 1))
    if (at + flag.size() == cmd.size() || cmd[at + flag.size()] == ' ') return cmd;
  return cmd + flag;
}

Section ReproduceSection(const ReportData& r, const std::string& gnuplot_version, const std::string& pdf_note) {
  Section s{"reproduce", "How to reproduce", {}};
  const std::string cmd = WithForce(r.command.empty() ? DefaultCommand(r) : r.command);
  const std::string file = r.input_path.empty() ? "FILE" : r.input_path;
  s.blocks.push_back(Block::Paragraph("Regenerate this report, or only its certificate:"));
  std::string code = cmd + "\nbearing-cert certify " + file + " --json   # = certificate.json\n";
  if (r.hardware) code += r.hardware->command + "   # = hardware.json\n";
  s.blocks.push_back(Block::Code(code));
  Table t{{"what", "value"}, {}};
  t.rows.push_back({"input file", "`" + file + "`"});
  t.rows.push_back({"SHA-256 of the input file", r.input_sha256.empty() ? "n/a" : "`" + r.input_sha256 + "`"});
  if (r.hardware) {
    t.rows.push_back({"robot profile", "`" + r.hardware->profile.path + "`"});
    t.rows.push_back({"SHA-256 of the robot profile", "`" + r.hardware->profile.sha256 + "`"});
  }
  t.rows.push_back({"bearing-cert", ToolVersion()});
  t.rows.push_back({"gnuplot (figures)", gnuplot_version});
  for (const auto& [lib, v] : LibraryVersions()) t.rows.push_back({Literal(lib), Literal(v)});
  s.blocks.push_back(Block::Tab(t));
  s.blocks.push_back(Block::Paragraph(
      "Files beside this report: `certificate.json` (the `certify --json` object), `simulation.json` (the simulation's "
      "measurements and judgements), `trajectory.csv` (the recorded samples), " +
      std::string(r.hardware ? "`hardware.json` (the `hardware --json` object), " : "") +
      "each figure as PNG and SVG, for print as PDF under `pdf/` (3.5 in wide, the IEEE column, and `_wide`, 7.16 "
      "in) and as LaTeX under `latex/` (`\\input{latex/error_t.tex}`, text typeset by the document; needs graphicx "
      "and color), and under `gnuplot/` each figure's script and data: `gnuplot gnuplot/error_t.gp` run in this "
      "directory redraws every version of `error_t`."));
  if (!pdf_note.empty()) s.blocks.push_back(Block::Paragraph(pdf_note));
  return s;
}

// The hardware stage, as `bearing-cert hardware FILE --profile PROFILE` runs it
// (apps/hardware_command.cc): the file's gains are not used, the search chooses them.
HardwareReport ComputeHardware(const Formation& f, const ReportOptions& o, const ProfileSource& profile) {
  HardwareReport hw;
  hw.profile = profile;
  const Problem problem = ResolveProblem(Source{o.input_path, o.input_sha256, f}, {}, Needs::kTarget);
  analysis::HardwareOptions ho;
  ho.spectrum = o.spectrum;
  ho.validate = true;
  ho.validation = o.hardware_validation;
  ho.trajectory = o.hardware_trajectory;
  if (o.progress) ho.progress = [&o](const std::string& what) { o.progress("hardware: " + what); };
  hw.result = analysis::RunHardware(problem, profile.profile, ho);
  hw.json = HardwareJson(problem.formation(), profile, hw.result);
  contract::Stamp(hw.json, "hardware", ToolVersion(), o.input_sha256);
  hw.command = o.hardware_command.empty() ? DefaultHardwareCommand(o) : o.hardware_command;
  return hw;
}

// The trajectory certificate of the start the simulation used: the file's p0,
// or p0' with --normalize, then given a condition certificate of p0' as written
// (ProveTrajectory takes one computed without --normalize/--retarget).
// The caller's rounding mode is restored afterwards: ProveTrajectory (at
// 1e33bdd) can return with the mode left upward, and everything after it (the
// figures' numbers, the text, a caller's next computation) assumes round-to-nearest.
TrajectoryCertificate ProveSimulatedStart(const Formation& f, const ReportData& r, const ReportOptions& o) {
  struct KeepRounding {
    int mode = std::fegetround();
    ~KeepRounding() { std::fesetround(mode); }
  } keep;
  if (!o.certify.normalize && !o.certify.retarget) return ProveTrajectory(f, r.certificate, o.trajectory);
  Formation g = f;
  g.initial = r.simulated_start;
  CertifyOptions co = o.certify;
  co.normalize = co.retarget = false;
  return ProveTrajectory(g, Certify(g, r.spectrum, co), o.trajectory);
}

ReportData Compute(const Formation& f, const ReportOptions& o, const ProfileSource* profile) {
  // The hardware stage first: its input errors (a unicycle profile for a
  // formation in 3D, ...) come before the long work.
  std::optional<HardwareReport> hardware;
  if (profile) hardware = ComputeHardware(f, o, *profile);
  // The one pipeline (analysis/pipeline.h): design, certificate and simulation.
  const Problem problem = ResolveProblem(Source{o.input_path, o.input_sha256, f}, {}, Needs::kControl);
  AssessOptions ao;
  ao.spectrum = o.spectrum;
  ao.certify = o.certify;
  ao.simulate = o.simulate;
  ao.design = ao.certificate = ao.simulation = true;
  ao.progress = o.progress;
  Assessment a = Assess(problem, ao);
  ReportData r;
  r.formation = f;
  r.input_path = o.input_path;
  r.command = o.command;
  r.simulate_options = o.simulate;
  r.input_sha256 = o.input_sha256;
  r.spectrum = std::move(a.spectrum);
  r.design = std::move(*a.design);
  r.certificate = std::move(*a.certificate);
  // certify --json without its wall-clock `timing`: byte-reproducible.
  r.certificate_json = contract::WithoutTiming(CertifyJson(f, r.spectrum, r.design, r.certificate));
  contract::Stamp(r.certificate_json, "certify", ToolVersion(), r.input_sha256);
  r.simulation = std::move(*a.simulation);
  r.simulated_start = std::move(a.start);
  r.simulated_normalized = a.start_normalized;
  r.hardware = std::move(hardware);
  if (o.progress) o.progress("trajectory certificate");
  r.trajectory = ProveSimulatedStart(problem.formation(), r, o);
  return r;
}

}  // namespace

ReportData ComputeReport(const Formation& f, const ReportOptions& o) {
  std::optional<ProfileSource> profile;
  if (!o.profile_path.empty()) {
    profile = LoadRobotProfile(o.profile_path);
    o.hardware_validation.Validate();
  }
  return Compute(f, o, profile ? &*profile : nullptr);
}

std::string VerdictLine(const ReportData& r) {
  const CertifyResult& c = r.certificate;
  const std::string who = Literal(ShortName(r));
  const std::string th = "Theorem " + c.theorem;
  switch (c.conclusion) {
    case Verdict::kVerified: {
      std::string s = "VERIFIED: every hypothesis of " + th + " holds for " + who +
                      ": p(t) reaches p* at t0 + T = " + Short(r.design.gains.T) +
                      " s, every inter-agent distance stays above γ = " + Short(r.design.gamma) +
                      ", u is bounded and C¹";
      if (r.design.gains.T_bar)
        s = "VERIFIED: every hypothesis of " + th + " holds for " + who +
            ": every inter-agent distance stays above γ = " + Short(r.design.gamma) +
            " and u is bounded; schedule (23) (T̄ = " + Short(*r.design.gains.T_bar) +
            " s) stops short of exact convergence at t0 + T and u jumps there";
      if (c.scalars.peak_input_bound) s += " (‖u‖ ≤ " + Short(c.scalars.peak_input_bound->upper()) + ")";
      return s;
    }
    case Verdict::kRefuted: {
      std::vector<std::string> why;
      if (c.check.rigidity.verdict == Verdict::kRefuted) why.push_back("the target is not bearing rigid");
      for (const auto& k : c.conditions)
        if (k.verdict == Verdict::kRefuted) why.push_back(RefutedBrief(r, k));
      return "FAILS: " + th + " is refuted for " + who + ": " + Join(why, "; ") +
             ". The paper's guarantees do not apply.";
    }
    case Verdict::kInconclusive: {
      std::vector<std::string> why;
      if (c.check.rigidity.verdict == Verdict::kInconclusive) why.push_back("bearing rigidity");
      for (const auto& k : c.conditions)
        if (k.verdict == Verdict::kInconclusive) why.push_back(HypothesisLabel(k.name));
      return "NOT CERTIFIED: " + th + " is inconclusive for " + who + ": could not decide " + Join(why, ", ") +
             " (nothing was refuted).";
    }
  }
  return "NOT CERTIFIED";
}

std::vector<std::string> ReportSectionIds(bool hardware) {
  std::vector<std::string> ids = {"formation",  "rigidity",   "hypotheses",  "gains",
                                  "simulation", "trajectory", "not-verified"};
  if (hardware) ids.emplace_back("hardware");
  ids.emplace_back("reproduce");
  return ids;
}

std::vector<FigureSpec> ReportFigures(const ReportData& r) {
  const FigureContext ctx{r.formation, r.design, r.certificate, r.simulation, r.simulated_start, &r.trajectory};
  std::vector<FigureSpec> figures = BuildFigures(ctx);
  if (r.hardware) figures.push_back(HardwareSpeedFigure(r.hardware->profile.profile, r.hardware->result));
  return figures;
}

Document BuildReportDocument(const ReportData& r, const std::vector<FigureSpec>& figures,
                             const std::string& gnuplot_version, const std::string& pdf_note) {
  Document doc;
  doc.verdict = VerdictLine(r);
  doc.verdict_class = ToString(r.certificate.conclusion);
  doc.title = "Certification report: " + Literal(r.formation.name.empty() ? ShortName(r) : r.formation.name);
  doc.sections.push_back(FormationSection(r, figures));
  doc.sections.push_back(RigiditySection(r));
  doc.sections.push_back(HypothesesSection(r));
  doc.sections.push_back(GainsSection(r));
  doc.sections.push_back(SimulationSection(r, figures));
  doc.sections.push_back(TrajectorySection(r, figures));
  doc.sections.push_back(NotVerifiedSection(r));
  if (r.hardware) doc.sections.push_back(HardwareSection(r, figures));
  doc.sections.push_back(ReproduceSection(r, gnuplot_version, pdf_note));
  return doc;
}

std::vector<std::string> WriteReportFiles(const ReportData& r, const Gnuplot& g, const std::string& dir,
                                          const Progress& progress, const std::string& pdf_note) {
  std::vector<std::string> inputs =
      r.input_path.empty() ? std::vector<std::string>{} : std::vector<std::string>{r.input_path};
  if (r.hardware) inputs.push_back(r.hardware->profile.path);
  const std::vector<FigureSpec> figures = ReportFigures(r);
  std::vector<std::string> files;
  int k = 0;
  for (const FigureSpec& fig : figures) {
    if (progress)
      progress("figure " + std::to_string(++k) + "/" + std::to_string(figures.size()) + ": " + fig.plot.stem);
    RenderFigure(g, fig.plot, dir);
    files.push_back(fig.plot.stem + ".png");
    files.push_back(fig.plot.stem + ".svg");
    if (g.options.print)
      for (const std::string& print : PrintOutputs(fig.plot.stem)) files.push_back(print);
  }
  if (progress) progress("writing report.html, report.md, certificate.json");
  const Document doc = BuildReportDocument(r, figures, g.version, pdf_note);
  WriteFileAtomic(dir + "/certificate.json", r.certificate_json.dump(2) + "\n", inputs);
  nlohmann::json sim = contract::WithoutTiming(r.simulation.ToJson());
  sim["name"] = r.formation.name;
  contract::Stamp(sim, "simulate", ToolVersion(), r.input_sha256);
  WriteFileAtomic(dir + "/simulation.json", sim.dump(2) + "\n", inputs);
  analysis::WriteTrajectoryCsv(r.simulation, r.formation.d, dir, r.input_path);
  WriteFileAtomic(dir + "/" + kAnimationStem + ".svg", TrajectoryAnimationSvg(r.formation, r.simulation), inputs);
  WriteFileAtomic(dir + "/report.md", ToMarkdown(doc), inputs);
  WriteFileAtomic(dir + "/report.html", ToHtml(doc), inputs);
  std::vector<std::string> head = {"report.html",     "report.md",      "certificate.json",
                                   "simulation.json", "trajectory.csv", std::string(kAnimationStem) + ".svg"};
  if (r.hardware) {
    WriteFileAtomic(dir + "/hardware.json", r.hardware->json.dump(2) + "\n", inputs);
    head.emplace_back("hardware.json");
  }
  files.insert(files.begin(), head.begin(), head.end());
  return files;
}

std::string FindChromium(const PdfOptions& o) {
  if (!o.enabled) return "";
  std::vector<std::string> candidates;
  if (!o.executable.empty()) {
    candidates.push_back(o.executable);
  } else if (const char* env = std::getenv("BEARING_CERT_CHROMIUM"); env != nullptr) {
    candidates.emplace_back(env);  // set but empty: no Chromium
  } else {
    candidates = {"chromium", "chromium-browser"};
  }
  for (const std::string& c : candidates) {
    if (c.empty()) continue;
    std::string path = internal::FindExecutable(c);
    if (!path.empty()) return path[0] == '/' ? path : std::filesystem::absolute(path).string();
  }
  return "";
}

std::string PrintReportPdf(const std::string& chromium, const std::string& dir, const PdfOptions& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path abs = fs::absolute(dir, ec);
  if (ec) return dir + ": " + ec.message();
  const std::string pdf = (abs / "report.pdf").string();
  // A fresh profile outside the report, removed afterwards.
  std::string profile = (fs::temp_directory_path(ec) / "bearing-cert-chromium.XXXXXX").string();
  if (ec || ::mkdtemp(profile.data()) == nullptr) return "cannot create a temporary Chromium profile";
  std::vector<std::string> argv;
  const std::string timeout = internal::FindExecutable("timeout");
  if (!timeout.empty()) argv = {timeout, "--kill-after=5", std::to_string(o.timeout_seconds)};
  for (const std::string& a :
       {chromium, std::string("--headless"), std::string("--no-sandbox"), std::string("--disable-gpu"),
        std::string("--disable-quic"), std::string("--no-first-run"), std::string("--disable-background-networking"),
        std::string("--disable-component-update"), std::string("--disable-sync"), std::string("--no-pdf-header-footer"),
        std::string("--print-to-pdf-no-header"), "--user-data-dir=" + profile, "--print-to-pdf=" + pdf,
        "file://" + (abs / "report.html").string()})
    argv.push_back(a);
  const internal::ProcessResult r = internal::RunProcess(argv);
  fs::remove_all(profile, ec);
  std::string why;
  if (!r.started)
    why = r.output;
  else if (r.exit_code != 0)
    why = "exit " + std::to_string(r.exit_code) + (r.exit_code == 124 ? ", timed out" : "");
  else if (fs::file_size(pdf, ec) < 100 || ec)
    why = "no PDF written";
  if (!why.empty()) fs::remove(pdf, ec);
  return why;
}

ReportOutcome MakeReport(const Formation& f, const ReportOptions& o, const std::string& out, bool force) {
  // Input errors and a missing gnuplot first, before any long computation.
  ValidateCertifyInput(f, o.certify);
  o.simulate.Validate();
  o.trajectory.Validate();
  // The profile is read once, here, and checked before anything is created.
  std::optional<ProfileSource> profile;
  if (!o.profile_path.empty()) {
    profile = LoadRobotProfile(o.profile_path);
    o.hardware_validation.Validate();
  }
  const Gnuplot g = FindGnuplot(o.gnuplot);
  std::vector<std::string> inputs =
      o.input_path.empty() ? std::vector<std::string>{} : std::vector<std::string>{o.input_path};
  if (!o.profile_path.empty()) inputs.push_back(o.profile_path);
  // Chromium is optional: without it the report says so and has no PDF.
  const std::string chromium = FindChromium(o.pdf);
  StagedDirectory staged(out, force, inputs, "report");
  const ReportData r = Compute(f, o, profile ? &*profile : nullptr);
  ReportOutcome outcome;
  const std::string missing =
      "No `report.pdf`: headless Chromium was not found (set $BEARING_CERT_CHROMIUM or install the Debian package "
      "chromium).";
  std::string note = !o.pdf.enabled     ? ""
                     : chromium.empty() ? missing
                                        : "`report.pdf` is this page printed by headless Chromium (`" +
                                              Literal(chromium) + " --headless --print-to-pdf`).";
  outcome.files = WriteReportFiles(r, g, staged.path(), o.progress, note);
  if (!chromium.empty()) {
    if (o.progress) o.progress("printing report.pdf with headless Chromium");
    const std::string why = PrintReportPdf(chromium, staged.path(), o.pdf);
    if (why.empty()) {
      outcome.files.insert(outcome.files.begin() + 2, "report.pdf");
    } else {
      // Say so in the report instead (report.html was printed as it was; there is no PDF of it).
      outcome.pdf_missing = why;
      note = "No `report.pdf`: headless Chromium failed (" + Literal(why) + ").";
      const Document doc = BuildReportDocument(r, ReportFigures(r), g.version, note);
      WriteFileAtomic(staged.File("report.md"), ToMarkdown(doc), inputs);
      WriteFileAtomic(staged.File("report.html"), ToHtml(doc), inputs);
    }
  } else if (o.pdf.enabled) {
    outcome.pdf_missing = "headless Chromium was not found";
  }
  staged.Commit();
  outcome.out_dir = out;
  outcome.verdict = VerdictLine(r);
  outcome.conclusion = r.certificate.conclusion;
  outcome.exit_code = r.certificate.ExitCode();
  if (r.hardware) {
    outcome.hardware_verdict = HardwareVerdictWords(r.hardware->result);
    outcome.hardware_exit_code = r.hardware->result.ExitCode();
  }
  return outcome;
}

}  // namespace bearing_cert
