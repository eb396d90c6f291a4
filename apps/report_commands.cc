// Report subcommands: `report` (one formation's certification report) and
// `reproduce` (the paper's §V and §VI examples and the comparison page).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>

#include "analysis/hardware_validation.h"
#include "apps/commands.h"
#include "lib/format.h"
#include "lib/formation_io.h"
#include "reports/report.h"
#include "reports/reproduce.h"

namespace bearing_cert::apps {
namespace {

struct ReportArgs {
  Common common;
  std::string out;
  bool force = false;
  std::string profile;  ///< --profile: adds the hardware section
  int runs = analysis::ValidationOptions{}.runs;
  std::uint64_t seed = analysis::ValidationOptions{}.seed;
};

struct ReproduceArgs {
  std::string out, examples;
  bool force = false, json = false, quiet = false;
};

// The exact value, so the command line reproduces the same report.
std::string Arg(double x) { return FormatNumber(x, 0); }

// --profile and the validation flags that differ from their defaults.
std::string HardwareFlags(const ReportArgs& a) {
  if (a.profile.empty()) return "";
  std::string s = " --profile " + a.profile;
  if (a.runs != analysis::ValidationOptions{}.runs) s += " --runs " + std::to_string(a.runs);
  if (a.seed != analysis::ValidationOptions{}.seed) s += " --seed " + std::to_string(a.seed);
  return s;
}

// The command line that regenerates the report (the options that change it).
std::string CommandLine(const ReportArgs& a) {
  const Common& c = a.common;
  std::string s = "bearing-cert report " + c.file + " --out " + a.out;
  auto add = [&](const char* name, const std::optional<double>& v) {
    if (v) s += std::string(" ") + name + " " + Arg(*v);
  };
  add("--a", c.options.overrides.gains.a);
  add("--b", c.options.overrides.gains.b);
  add("--h", c.options.overrides.gains.h);
  add("--T", c.options.overrides.gains.T);
  add("--T-bar", c.options.overrides.gains.T_bar);
  add("--gamma", c.options.overrides.gamma);
  if (c.options.normalize) s += " --normalize";
  if (c.options.spectrum_path != "auto") s += " --spectrum-path " + c.options.spectrum_path;
  return s + HardwareFlags(a);
}

// The `hardware` command line whose --json output is the report's hardware.json:
// the same formation, gamma, spectrum path, profile and validation.
std::string HardwareCommandLine(const ReportArgs& a) {
  const Common& c = a.common;
  std::string s = "bearing-cert hardware " + c.file;
  if (c.options.overrides.gamma) s += " --gamma " + Arg(*c.options.overrides.gamma);
  if (c.options.spectrum_path != "auto") s += " --spectrum-path " + c.options.spectrum_path;
  return s + HardwareFlags(a) + " --json";
}

int RunReport(const ReportArgs& a) {
  // The hash is of the bytes parsed (FILE may be a pipe: it is read once).
  const Problem problem = LoadProblem(a.common, Needs::kControl);
  const Formation& f = problem.formation();
  ReportOptions o;
  o.spectrum = commands::ParseSpectrumPath(a.common.options.spectrum_path);
  o.certify.normalize = a.common.options.normalize;
  o.input_path = a.common.file;
  o.input_sha256 = problem.source.sha256;
  o.command = CommandLine(a);
  if (!a.profile.empty()) {
    o.profile_path = a.profile;
    o.hardware_validation.runs = a.runs;
    o.hardware_validation.seed = a.seed;
    o.hardware_command = HardwareCommandLine(a);
  }
  ProgressLine progress(a.common.command, ProgressLine::Wanted(a.common.quiet));
  o.progress = progress.PhaseCallback();
  ReportOutcome r;
  try {
    r = MakeReport(f, o, a.out, a.force);
  } catch (...) {
    progress.Done();
    throw;
  }
  progress.Done();
  nlohmann::json j;
  j["name"] = f.name;
  j["out"] = r.out_dir;
  j["summary"] = r.verdict;
  j["conclusion"] = ToString(r.conclusion);
  j["files"] = r.files;
  int figures = 0;
  for (const auto& file : r.files) figures += file.size() > 4 && file.compare(file.size() - 4, 4, ".png") == 0;
  std::string text = r.verdict + "\n";
  if (r.hardware_verdict)
    text += "hardware (profile " + a.profile + "): " + *r.hardware_verdict + "; `hardware` would exit " +
            std::to_string(*r.hardware_exit_code) + " (this report exits as certify)\n";
  text += "report written to " + r.out_dir + "/: report.html, report.md, certificate.json, " +
          std::string(r.hardware_verdict ? "hardware.json, " : "") + std::to_string(figures) +
          " figures as PNG and SVG\n";
  Print(a.common, commands::Outcome{"report", problem.source.sha256, j, text, r.exit_code});
  return r.exit_code;
}

int RunReproduce(const ReproduceArgs& a) {
  ReproduceOptions o;
  o.examples_dir = a.examples;
  o.command = "bearing-cert reproduce --out " + a.out + (a.examples.empty() ? "" : " --examples " + a.examples);
  ProgressLine progress("reproduce", ProgressLine::Wanted(a.quiet));
  o.progress = progress.PhaseCallback();
  ReproduceOutcome r;
  try {
    r = Reproduce(o, a.out, a.force);
  } catch (...) {
    progress.Done();
    throw;
  }
  progress.Done();
  if (a.json) {
    std::cout << r.ToJson().dump(2) << "\n";
  } else {
    char secs[32];
    std::snprintf(secs, sizeof secs, "%.1f", r.seconds);
    std::cout << "reproduce: wrote " << r.out_dir << "/reproduce.html and reproduce.md, with the reports " << r.out_dir
              << "/cube/ and " << r.out_dir << "/six_robots/, in " << secs << " s\n";
    for (const auto& c : r.claims)
      std::cout << "  " << c.example << ": " << c.claim << " (" << c.where
                << "): " << (c.agreement == "agrees" ? "agrees" : "DIFFERS") << "; measured " << c.measured << "\n";
  }
  std::cout.flush();
  return 0;
}

}  // namespace

std::vector<Command> RegisterReportCommands(CLI::App& app) {
  // Option storage outlives parsing: owned by the run() closures.
  auto ra = std::make_shared<ReportArgs>();
  CLI::App* report = AddFile(
      app, "report",
      "Certification report of FILE in DIR: report.html, report.md, figures (PNG, SVG), certificate.json; "
      "--profile adds the hardware section and hardware.json; exit status as certify for the formation, also with "
      "--profile (needs gnuplot)",
      ra->common);
  AddOverrides(report, ra->common);
  report->add_flag("--normalize", ra->common.options.normalize,
                   "Certify (and simulate) the normalised start p0' = centroid(p*) + (s*/s0)(p0 - centroid(p0))");
  report->add_option("--out", ra->out, "Output directory DIR (built beside it, then renamed into place)")->required();
  report->add_flag("--force", ra->force,
                   "Replace DIR when it exists and bearing-cert wrote it (its .bearing-cert-output stamp); never the "
                   "current directory, an ancestor of it, $HOME, / or a directory holding the input");
  CLI::Option* profile = report->add_option(
      "--profile", ra->profile,
      "Robot profile (as for hardware): adds the \"Hardware deployment\" section (gains chosen by the search for "
      "the profile, exactly as `hardware FILE --profile PROFILE`), a figure of the worst validation run's speeds "
      "against the limit, and hardware.json; the exit status stays certify's (the hardware verdict is in the section "
      "and in hardware.json)");
  report->add_option("--runs", ra->runs, "Validation runs of the hardware stage (default 64; needs --profile)")
      ->needs(profile);
  report->add_option("--seed", ra->seed, "Validation seed of the hardware stage (default 1; needs --profile)")
      ->needs(profile);

  auto pa = std::make_shared<ReproduceArgs>();
  CLI::App* reproduce = app.add_subcommand(
      "reproduce",
      "Regenerate the paper's section V (cube) and section VI (six robots) examples as reports in DIR, with a page "
      "comparing the paper's claims with the toolkit's figures (needs gnuplot)");
  reproduce->add_option("--out", pa->out, "Output directory DIR")->required();
  reproduce->add_flag("--force", pa->force,
                      "Replace DIR when it exists and bearing-cert wrote it (its .bearing-cert-output stamp); never "
                      "the current directory, an ancestor of it, $HOME, / or a directory holding the input");
  reproduce->add_option("--examples", pa->examples,
                        "Directory holding cube.json and six_robots.json (default: " + DefaultExamplesDir() + ")");
  reproduce->add_flag("--json", pa->json, "Print exactly one JSON object on stdout");
  reproduce->add_flag("--quiet", pa->quiet,
                      "No progress on stderr (shown only when stderr is a terminal, for phases that last a second)");

  return {Command{report, [ra] { return RunReport(*ra); }}, Command{reproduce, [pa] { return RunReproduce(*pa); }}};
}

}  // namespace bearing_cert::apps
