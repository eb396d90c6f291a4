#include "reports/reproduce.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/json_contract.h"
#include "lib/errors.h"
#include "lib/format.h"
#include "lib/formation_io.h"
#include "lib/safe_output.h"
#include "reports/render.h"
#include "reports/versions.h"

#ifndef BC_EXAMPLES_DIR
#define BC_EXAMPLES_DIR "examples"
#endif

namespace bearing_cert {
namespace {

using analysis::SimulationResult;

std::string Short(double x) { return FormatNumber(x, 4); }

const CertifiedCondition* FindCondition(const CertifyResult& c, const std::string& name) {
  for (const auto& k : c.conditions)
    if (k.name == name) return &k;
  return nullptr;
}

std::string ConditionVerdict(const CertifyResult& c, const std::string& name) {
  const CertifiedCondition* k = FindCondition(c, name);
  return k ? ToString(k->verdict) : "not part of this theorem";
}

std::string YesNo(const std::optional<bool>& b) { return !b ? "undecided" : (*b ? "yes" : "no"); }

std::string Agreement(bool agrees) { return agrees ? "agrees" : "**differs**"; }

struct Example {
  std::string key, file, label;
};

const Example kCube{"cube", "cube.json", "§V cube"};
const Example kSix{"six_robots", "six_robots.json", "§VI six robots"};

}  // namespace

std::string DefaultExamplesDir() { return BC_EXAMPLES_DIR; }

std::vector<PaperClaim> PaperClaims(const ReportData& cube, const ReportData& six) {
  std::vector<PaperClaim> out;
  {
    const SimulationResult& s = cube.simulation;
    const CertifyResult& c = cube.certificate;
    const std::string thm = "Theorem 2 " + std::string(ToString(c.conclusion));
    const bool converged = s.Holds(analysis::Claim::kConvergedAtT).value_or(false);
    out.push_back({kCube.label, "the target formation is achieved at 4 s", "§V, Fig. 4(a)",
                   "‖δ(t0 + T)‖ = " + Short(s.delta_final) + " at T = " + Short(s.gains.T) +
                       " s (from ‖δ(t0)‖ = " + Short(s.delta0) + "); ‖δ‖ ≤ " + Short(s.tolerance) + " ‖δ(t0)‖ after " +
                       (s.time_to_tolerance ? Short(*s.time_to_tolerance) + " s" : std::string("never")),
                   Agreement(converged), thm + ": convergence at t0 + T is " + ToString(c.conclusion),
                   "[cube report: error_t](cube/report.html#fig-error_t)"});
    out.push_back(
        {kCube.label, "the minimum distance between agents is larger than 0.5", "§V, Fig. 3(c)",
         "minimum over every step " + Short(s.min_distance) + " (at t − t0 = " + Short(s.min_distance_t) + " s)",
         Agreement(s.min_distance > 0.5),
         "(7) with γ = " + Short(s.gamma) + ": " + ConditionVerdict(c, ToString(Hypothesis::kCollision7)) +
             " (Theorem 1: every distance stays above γ)",
         "[cube report: min_distance](cube/report.html#fig-min_distance)"});
    const bool bounded = s.Holds(analysis::Claim::kInputBounded).value_or(false),
               c1 = s.Holds(analysis::Claim::kInputC1).value_or(false);
    const auto peak = s.PeakInput();
    out.push_back({kCube.label, "the control inputs u_i are bounded and smooth", "§V, Fig. 4(b)",
                   "peak ‖u‖ = " + (peak ? Short(*peak) : std::string("unbounded")) +
                       "; tail slopes d ln‖u‖/ds = " + (s.tail_u_slope ? Short(*s.tail_u_slope) : std::string("n/a")) +
                       ", d ln‖du/dt‖/ds = " + (s.tail_du_slope ? Short(*s.tail_du_slope) : std::string("n/a")) +
                       (bounded && c1 ? " (both < 0: bounded, C¹)"
                                      : " (judged: bounded " + YesNo(s.Holds(analysis::Claim::kInputBounded)) +
                                            ", C¹ " + YesNo(s.Holds(analysis::Claim::kInputC1)) + ")"),
                   Agreement(bounded && c1),
                   thm + (c.scalars.peak_input_bound
                              ? ", certified ‖u‖ ≤ " + FormatBound(c.scalars.peak_input_bound->upper(), true)
                              : std::string(", no certified bound")),
                   "[cube report: inputs](cube/report.html#fig-inputs)"});
    out.push_back({kCube.label, "the centroid is invariant", "§V, Fig. 3(b)",
                   "centroid defect removed by the projection, summed: " + Short(s.centroid_drift),
                   Agreement(s.Holds(analysis::Claim::kInvariantsConserved).value_or(false)),
                   "exact: Σ_i u_i = 0 for the law (2)",
                   "[cube report: trajectories](cube/report.html#fig-trajectories)"});
  }
  {
    const SimulationResult& s = six.simulation;
    const CertifyResult& c = six.certificate;
    const std::string thm = "Theorem 4 " + std::string(ToString(c.conclusion));
    const double ratio = s.delta0 > 0 ? s.delta_final / s.delta0 : NAN;
    out.push_back(
        {kSix.label, "the target configuration is achieved at 35 s", "§VI, Fig. 7(b)",
         "‖δ(t0 + T)‖ = " + Short(s.delta_final) + " at T = " + Short(s.gains.T) + " s, " + Short(100 * ratio) +
             " % of ‖δ(t0)‖ = " + Short(s.delta0) +
             (s.schedule23 ? " (schedule (23), T̄ = " + Short(*s.gains.T_bar) + " s)" : "") +
             (s.predicted_tail_exponent < 2 / s.gains.h
                  ? "; the tail rate bλ = " + Short(s.predicted_tail_exponent) +
                        " is below 2/h = " + Short(2 / s.gains.h) + ", so ‖δ‖ ~ μ^{−bλ} decays slowly"
                  : std::string()),
         Agreement(s.Holds(analysis::Claim::kConvergedAtT).value_or(false)),
         thm + ": (20) is " + ConditionVerdict(c, ToString(Hypothesis::kGain20)) + ", so convergence is not guaranteed",
         "[six_robots report: error_t](six_robots/report.html#fig-error_t)"});
    out.push_back({kSix.label, "there is no collision between robots", "§VI, Fig. 7(a)",
                   "minimum distance " + Short(s.min_distance) + " against γ = " + Short(s.gamma),
                   Agreement(s.min_distance > s.gamma),
                   "(7) with γ = " + Short(s.gamma) + ": " + ConditionVerdict(c, ToString(Hypothesis::kCollision7)) +
                       " (Theorem 3: every distance stays above γ)",
                   "[six_robots report: min_distance](six_robots/report.html#fig-min_distance)"});
    const auto peak = s.PeakInput();
    out.push_back({kSix.label, "the followers' control inputs are bounded", "§VI, Fig. 7(c)",
                   "peak ‖u‖ = " + (peak ? Short(*peak) : std::string("unbounded")) +
                       (s.input_jump_at_T ? "; u jumps by " + Short(*s.input_jump_at_T) + " at t0 + T (not C¹)" : ""),
                   Agreement(s.Holds(analysis::Claim::kInputBounded).value_or(false)),
                   thm + (c.scalars.peak_input_bound
                              ? "; the bound (12)–(14) would give ‖u‖ ≤ " +
                                    FormatBound(c.scalars.peak_input_bound->upper(), true) + " if the hypotheses held"
                              : std::string()),
                   "[six_robots report: inputs](six_robots/report.html#fig-inputs)"});
  }
  return out;
}

namespace {

Table ConditionsTable(const ReportData& r) {
  Table t{{"sufficient condition", "verdict", "figures"}, {}};
  const CertifyResult& c = r.certificate;
  const CertifiedScalars& sc = c.scalars;
  const double b = r.design.gains.b;
  t.rows.push_back({"bearing rigidity (Def. 1)", ToString(c.check.rigidity.verdict), c.check.rigidity.method});
  for (const auto& k : c.conditions) {
    std::string fig = k.lhs_label + " = " + FormatEnclosure(k.lhs) + " " + k.relation + " " + k.rhs_label + " = " +
                      FormatEnclosure(k.rhs);
    if (k.name == ToString(Hypothesis::kGain9) || k.name == ToString(Hypothesis::kGain20))
      fig = "b = " + Short(b) + " against b_min = " + FormatEnclosure(sc.b_min) +
            (std::isfinite(sc.b_min.upper()) && sc.b_min.lower() > 0
                 ? (b > sc.b_min.upper() ? " (b exceeds it by a factor " + Short(b / sc.b_min.upper()) + ")"
                                         : " (b is below it by a factor " + Short(sc.b_min.lower() / b) + ")")
                 : "");
    t.rows.push_back(
        {"`" + k.name + "`",
         k.verdict == Verdict::kVerified ? "met (verified)" : "**not met** (" + std::string(ToString(k.verdict)) + ")",
         fig});
  }
  t.rows.push_back(
      {"sharp threshold b > 1/(hλ_w) (bounded u, local)",
       b > sc.b_sharp_bounded.upper() ? "met" : (b <= sc.b_sharp_bounded.lower() ? "**not met**" : "undecided"),
       "1/(hλ_w) = " + FormatEnclosure(sc.b_sharp_bounded)});
  t.rows.push_back({"sharp threshold b > 2/(hλ_w) (C¹ u, local)",
                    b > sc.b_sharp_c1.upper() ? "met" : (b <= sc.b_sharp_c1.lower() ? "**not met**" : "undecided"),
                    "2/(hλ_w) = " + FormatEnclosure(sc.b_sharp_c1)});
  return t;
}

}  // namespace

Document BuildReproduceDocument(const ReportData& cube, const ReportData& six, const std::vector<PaperClaim>& claims,
                                const std::string& command, const std::string& gnuplot_version, double seconds) {
  int agree = 0;
  for (const auto& c : claims) agree += c.agreement == "agrees";
  Document doc;
  doc.verdict = "Reproduction of the paper's §V and §VI examples: " + std::to_string(agree) + " of " +
                std::to_string(claims.size()) + " claims agree with the toolkit's measurements; §V cube: Theorem 2 " +
                ToString(cube.certificate.conclusion) + ", §VI six robots: Theorem 4 " +
                ToString(six.certificate.conclusion);
  doc.verdict_class = agree == static_cast<int>(claims.size()) ? "verified" : "inconclusive";
  doc.title = "The paper's claims beside what bearing-cert measures and certifies";

  Section intro{"examples", "The two examples", {}};
  intro.blocks.push_back(Block::Paragraph(
      "**§V cube** ([report](cube/report.html), [Markdown](cube/report.md)): " + Literal(cube.formation.name) +
      "; gains a = 0.2, b = 5, h = 5, T = 4 s, γ = 0.5 as in the paper. The paper gives neither the graph nor the "
      "initial positions; this file states its own choice."));
  intro.blocks.push_back(Block::Paragraph(
      "**§VI-style six robots** ([report](six_robots/report.html), [Markdown](six_robots/report.md)): " +
      Literal(six.formation.name) +
      "; the paper's gains a = 0.12, b = 0.3, h = 2, T = 35 s, T̄ = 35.4 s. The "
      "paper's robots are unicycles with hand-position linearisation and motion-capture noise; here they are single "
      "integrators ṗ = u."));

  Section cl{"claims", "The paper's claims and the toolkit's figures", {}};
  Table t{{"example", "the paper states", "where", "bearing-cert measures (simulation)", "", "certificate", "shown in"},
          {}};
  for (const auto& c : claims)
    t.rows.push_back({c.example, c.claim, c.where, c.measured, c.agreement, c.certificate, c.link});
  cl.blocks.push_back(Block::Tab(t));
  cl.blocks.push_back(Block::Paragraph(
      "Measured figures come from floating-point simulation; the certificate column is decided in exact and interval "
      "arithmetic. A claim that **differs** is one the toolkit does not reproduce with the paper's own gains; see the "
      "example's report for why."));

  Section cond{"conditions", "Which of the paper's sufficient conditions its own gains meet", {}};
  cond.blocks.push_back(Block::Paragraph(
      "**§V cube**, Theorem 2 (leaderless): " + std::string(ToString(cube.certificate.conclusion)) + "."));
  cond.blocks.push_back(Block::Tab(ConditionsTable(cube)));
  cond.blocks.push_back(Block::Paragraph(
      "**§VI six robots**, Theorem 4 (leader–follower): " + std::string(ToString(six.certificate.conclusion)) + "."));
  cond.blocks.push_back(Block::Tab(ConditionsTable(six)));

  Section rep{"reproduce", "How to reproduce", {}};
  rep.blocks.push_back(Block::Code(command + "\n" + cube.command + "\n" + six.command + "\n"));
  Table v{{"what", "value"}, {}};
  v.rows.push_back({"`" + Literal(cube.input_path) + "` SHA-256", "`" + cube.input_sha256 + "`"});
  v.rows.push_back({"`" + Literal(six.input_path) + "` SHA-256", "`" + six.input_sha256 + "`"});
  v.rows.push_back({"bearing-cert", ToolVersion()});
  v.rows.push_back({"gnuplot (figures)", gnuplot_version});
  for (const auto& [lib, ver] : LibraryVersions()) v.rows.push_back({Literal(lib), Literal(ver)});
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f s", seconds);
  v.rows.push_back({"time to compute both reports", buf});
  rep.blocks.push_back(Block::Tab(v));

  doc.sections = {intro, cl, cond, rep};
  return doc;
}

nlohmann::json ReproduceOutcome::ToJson() const {
  nlohmann::json j;
  // Two inputs: input_sha256 is null and each file's hash is under `inputs`.
  contract::Stamp(j, "reproduce", ToolVersion(), "");
  j["out"] = out_dir;
  j["timing"]["total_s"] = contract::Number(seconds);
  j["files"] = files;
  j["inputs"] = nlohmann::json::array();
  for (const auto& [path, sha] : inputs) j["inputs"].push_back({{"path", path}, {"sha256", sha}});
  nlohmann::json cs = nlohmann::json::array();
  for (const auto& c : claims)
    cs.push_back({{"example", c.example},
                  {"claim", c.claim},
                  {"where", c.where},
                  {"measured", c.measured},
                  {"agrees", c.agreement == "agrees"},
                  {"certificate", c.certificate}});
  j["claims"] = cs;
  return j;
}

ReproduceOutcome Reproduce(const ReproduceOptions& o, const std::string& out, bool force) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();
  const std::string dir = o.examples_dir.empty() ? DefaultExamplesDir() : o.examples_dir;
  std::vector<std::string> inputs;
  std::vector<Source> sources;
  for (const Example* e : {&kCube, &kSix}) {
    const std::string path = (fs::path(dir) / e->file).string();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      throw InputError("--examples " + dir + ": " + e->file +
                       " not found there: pass --examples DIR, the directory "
                       "holding the bundled cube.json and six_robots.json");
    inputs.push_back(path);
    sources.push_back(LoadSource(path));
  }
  const Gnuplot g = FindGnuplot(o.gnuplot);
  StagedDirectory staged(out, force, inputs, "reproduce");
  std::vector<ReportData> data;
  ReproduceOutcome outcome;
  int k = 0;
  for (const Example* e : {&kCube, &kSix}) {
    ReportOptions ro;
    ro.gnuplot = o.gnuplot;
    ro.input_path = inputs[k];
    ro.input_sha256 = sources[k].sha256;
    ro.command = "bearing-cert report " + inputs[k] + " --out " + out + "/" + e->key + " --force";
    const std::string label = e->key;
    if (o.progress) ro.progress = [&o, label](const std::string& what) { o.progress(label + ": " + what); };
    data.push_back(ComputeReport(sources[k].formation, ro));
    const std::string sub = staged.File(e->key);
    std::error_code ec;
    fs::create_directory(sub, ec);
    if (ec) throw InputError(sub + ": cannot create: " + ec.message());
    // Stamped like a `report` directory, so the command in its "How to
    // reproduce" (`report ... --out <sub> --force`) may replace it.
    WriteFileAtomic(sub + "/" + kOutputStamp, "bearing-cert report\n", inputs);
    for (const std::string& f : WriteReportFiles(data.back(), g, sub, ro.progress))
      outcome.files.push_back(e->key + "/" + f);
    ++k;
  }
  outcome.claims = PaperClaims(data[0], data[1]);
  for (const ReportData& d : data) outcome.inputs.emplace_back(d.input_path, d.input_sha256);
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.out_dir = out;
  // With --force: rerunning the command replaces this directory, which it refuses without it.
  std::string command = o.command.empty() ? "bearing-cert reproduce --out " + out : o.command;
  if (command.find(" --force") == std::string::npos) command += " --force";
  const Document doc = BuildReproduceDocument(data[0], data[1], outcome.claims, command, g.version, outcome.seconds);
  if (o.progress) o.progress("writing reproduce.html, reproduce.md");
  WriteFileAtomic(staged.File("reproduce.md"), ToMarkdown(doc), inputs);
  WriteFileAtomic(staged.File("reproduce.html"), ToHtml(doc), inputs);
  outcome.files.insert(outcome.files.begin(), {"reproduce.html", "reproduce.md", "reproduce.json"});
  WriteFileAtomic(staged.File("reproduce.json"), contract::WithoutTiming(outcome.ToJson()).dump(2) + "\n", inputs);
  staged.Commit();
  return outcome;
}

}  // namespace bearing_cert
