// bearing-cert: the command-line front end. Each subcommand parses its flags,
// calls its entry (apps/entries/entries.h) and prints or writes what it
// returns; no orchestration and no mathematics live here.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "analysis/json_contract.h"
#include "analysis/pipeline.h"
#include "lib/design.h"
#include "lib/errors.h"
#include "lib/formation_io.h"
#include "lib/spectrum.h"
#include "reports/export.h"
#include "reports/render.h"
#include "reports/versions.h"
#include "verify/certify.h"

#ifndef BEARING_CERT_VERSION
#define BEARING_CERT_VERSION "0.0.0"
#endif

#include "apps/commands.h"
#include "apps/mpi_campaign.h"

namespace bc = bearing_cert;

namespace bearing_cert::apps {

CLI::App* AddFile(CLI::App& app, const std::string& name, const std::string& help, Common& c) {
  CLI::App* cmd = app.add_subcommand(name, help);
  c.command = name;
  cmd->add_option("FILE", c.file, "Formation file: JSON, or YAML when the name ends in .yaml or .yml (see README)")
      ->required();
  cmd->add_flag("--json", c.json, "Print exactly one JSON object on stdout");
  cmd->add_flag("--quiet", c.quiet,
                "No progress on stderr (shown only when stderr is a terminal, for phases that last a second)");
  cmd->add_option("--spectrum-path", c.options.spectrum_path,
                  "Eigenvalue estimates: auto (dense up to dn = 120), dense, sparse (certified bounds: dense up to dn "
                  "= 24, sparse LDL^T inertia above)")
      ->check(CLI::IsMember({"auto", "dense", "sparse"}));
  return cmd;
}

void AddNumber(CLI::App* cmd, const char* name, std::optional<double>* dst, const char* help) {
  cmd->add_option_function<double>(
      name, [dst](const double& v) { *dst = v; }, help);
}

CLI::Option* AddGiven(CLI::App* cmd, const char* name, std::string* value, bool* given, const char* help) {
  return cmd
      ->add_option_function<std::string>(
          name,
          [value, given](const std::string& v) {
            *value = v;
            *given = true;
          },
          help)
      ->type_name("DIR");
}

const OverrideHelp kOverrideHelp = {
    "Gain a > 0 of (2)/(18) (overrides gains.a)",
    "Gain b > 0 of (2)/(18) (overrides gains.b)",
    "Exponent h > 0 of mu in (3)/(23) (overrides gains.h)",
    "Prescribed convergence time T > 0 (overrides gains.T)",
    "T_bar > T selects the hardware schedule (23) (overrides gains.T_bar)",
    "Collision radius gamma > 0 of (7) (overrides gamma)",
};

void AddOverrides(CLI::App* cmd, Common& c, const OverrideHelp& help) {
  bc::Overrides& o = c.options.overrides;
  AddNumber(cmd, "--a", &o.gains.a, help.a);
  AddNumber(cmd, "--b", &o.gains.b, help.b);
  AddNumber(cmd, "--h", &o.gains.h, help.h);
  AddNumber(cmd, "--T", &o.gains.T, help.T);
  AddNumber(cmd, "--T-bar", &o.gains.T_bar, help.T_bar);
  AddNumber(cmd, "--gamma", &o.gamma, help.gamma);
}

commands::SourceLoader Loader(const Common& c) {
  // One read: the hash is of the bytes parsed (FILE may be a pipe).
  return [&c] { return bc::LoadSource(c.file); };
}

commands::CommonOptions Options(const Common& c, ProgressLine& progress) {
  commands::CommonOptions o = c.options;
  o.progress = progress.PhaseCallback();
  return o;
}

bc::Problem LoadProblem(const Common& c, bc::Needs needs) {
  bc::Problem p = bc::ResolveProblem(Loader(c)(), c.options.overrides, needs);
  c.input_sha256 = p.source.sha256;
  return p;
}

void Print(const Common& c, const commands::Outcome& out) {
  if (c.json) {
    std::cout << out.Stamped().dump(2) << "\n";
  } else {
    std::cout << out.text;
  }
  std::cout.flush();
  // A result that did not reach its reader is not a result (e.g. > /dev/full).
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout))
    throw bc::InputError(std::string("cannot write the result to standard output: ") +
                         (errno ? std::strerror(errno) : "write error"));
}

std::string SuggestSubcommand(CLI::App& app, const std::string& word) {
  // Levenshtein distance, small strings only.
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  size_t best_d = 3;  // suggest only within two edits
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    const size_t d = distance(word, sub->get_name());
    if (d < best_d) {
      best_d = d;
      best = sub->get_name();
    }
  }
  return best;
}

}  // namespace bearing_cert::apps

namespace {

using namespace bearing_cert::apps;

/// Where error messages go: stderr, but nowhere on the ranks of an mpirun job
/// other than 0 (every rank fails alike; rank 0 says it once).
std::ostream& Err() {
  static std::ostream nowhere(nullptr);
  return ReportsErrors() ? std::cerr : nowhere;
}

// check --export DIR [--force]: the matrices of the check (reports/export.h).
struct CheckExport {
  std::string dir;
  bool given = false;  ///< --export was given (an empty DIR is then an error)
  bool force = false;
};

std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

int RunCheck(const Common& c, const CheckExport& x) {
  ProgressLine progress(c.command, ProgressLine::Wanted(c.quiet));
  bc::commands::CommonOptions o = Options(c, progress);
  // The directory is checked (and its staging directory made) before the computation.
  std::optional<bc::OutputDirectory> out;
  o.ready = [&](const bc::Problem&) {
    if (x.given) out.emplace("--export", x.dir, x.force, std::vector<std::string>{c.file}, "check");
  };
  bc::commands::Assessed r = bc::commands::Check(Loader(c), o);
  progress.Done();
  if (out) {
    const std::vector<std::string> files =
        bc::WriteCheckExport(r.problem.formation(), *r.assessment.check, out->staging());
    out->Commit();
    r.out.text += "exported to " + out->dir() + ": " + JoinNames(files) + "\n";
  }
  Print(c, r.out);
  return r.out.exit_code;
}

int RunDesignOrCertify(const Common& c, bool certify,
                       const std::optional<bc::TrajectoryOptions>& trajectory = std::nullopt) {
  ProgressLine progress(c.command, ProgressLine::Wanted(c.quiet));
  const bc::commands::Assessed r = bc::commands::DesignOrCertify(Loader(c), Options(c, progress), certify, trajectory);
  progress.Done();
  Print(c, r.out);
  return r.out.exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bearing-cert: check, design and certify prescribed-time bearing-only formation control\n"
      "(Li, Tnunay, Zhao, Meng, Xie, Ding). Values are floating-point estimates; [lower, upper]\n"
      "are certified enclosures; verdicts are verified / refuted / inconclusive.\n"
      "Exit status: 0 success (certify, prove, hardware, report: all verified), 1 something refuted\n"
      "(hardware: or a validation run exceeded a certified bound), 2 bad input or usage,\n"
      "3 nothing refuted but something inconclusive, 4 internal error (a bug: please report it)."};
  app.set_version_flag("--version", std::string("bearing-cert ") + BEARING_CERT_VERSION);
  app.require_subcommand(1);

  Common check_c, design_c, certify_c;
  CLI::App* check = AddFile(app, "check", "Bearing rigidity (exact), rank and the spectral quantities", check_c);
  CheckExport check_x;
  AddGiven(check, "--export", &check_x.dir, &check_x.given,
           "Write B*, B*_w, the follower blocks (leaders) and the exact flex (rigidity refuted) to the new "
           "directory DIR: Matrix Market (.mtx), flex.csv and one MATLAB file matrices.mat");
  check->add_flag("--force", check_x.force,
                  "Replace an existing --export DIR, only one bearing-cert wrote (stamped .bearing-cert-output)");
  CLI::App* design = AddFile(
      app, "design", "The paper's conditions (7), (9)/(20), b_min and the sharp gain thresholds for the file's gains",
      design_c);
  AddOverrides(design, design_c);
  design->add_flag("--normalize", design_c.options.normalize, "Certify the normalised start p0' (docs/theory.md 6.4)");
  CLI::App* certify = AddFile(
      app, "certify",
      "Certify every hypothesis of Theorem 2 (leaderless) or 4 (leaders); exit 0/1/3 = verified/refuted/inconclusive",
      certify_c);
  AddOverrides(certify, certify_c);
  CLI::Option* normalize =
      certify->add_flag("--normalize", certify_c.options.normalize,
                        "Certify the normalised start p0' = centroid(p*) + (s*/s0)(p0 - centroid(p0))");
  certify
      ->add_flag("--retarget", certify_c.options.retarget,
                 "Certify p0 against p*' = centroid(p0) + (s0/s*)(p* - centroid(p*)), the target moved to the start's "
                 "centroid and scale (leaderless; excludes --normalize)")
      ->excludes(normalize);
  bool certify_trajectory = false;
  bc::TrajectoryOptions certify_tube;
  certify
      ->add_flag("--trajectory", certify_trajectory,
                 "Add the trajectory certificate of `prove` (validated integration of p0's trajectory) as one more "
                 "section and the key \"trajectory\"; the exit status stays certify's (excludes --normalize, "
                 "--retarget)")
      ->excludes(normalize)
      ->excludes("--retarget");
  AddTrajectoryOptions(certify, certify_tube, false);

  std::vector<bc::apps::Command> analysis = bc::apps::RegisterAnalysisCommands(app);
  for (auto& c : bc::apps::RegisterReportCommands(app)) analysis.push_back(c);
  for (auto& c : bc::apps::RegisterHardwareCommands(app)) analysis.push_back(c);
  for (auto& c : bc::apps::RegisterProveCommands(app)) analysis.push_back(c);

  // A first word that is no subcommand: say so, and suggest the nearest one
  // (CLI11 alone says "A subcommand is required").
  bool known = false;
  if (argc > 1)
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      known = known || sub->get_name() == argv[1];
  if (argc > 1 && argv[1][0] != '-' && !known) {
    const std::string word = argv[1];
    const std::string near = SuggestSubcommand(app, word);
    std::string printable;
    for (char ch : word.substr(0, 40))
      printable += (static_cast<unsigned char>(ch) >= 0x20 && static_cast<unsigned char>(ch) < 0x7f) ? ch : '?';
    Err() << "bearing-cert: error: unknown subcommand '" << printable << "'"
          << (near.empty() ? "" : "; did you mean '" + near + "'?") << " (see bearing-cert --help)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    Err() << "bearing-cert: error: " << e.what() << " (see bearing-cert --help)\n";
    return 2;
  } catch (const bc::InputError& e) {
    Err() << "bearing-cert: error: " << e.what() << "\n";
    return 2;
  }
  try {
    if (check->parsed()) return RunCheck(check_c, check_x);
    if (design->parsed()) return RunDesignOrCertify(design_c, false);
    if (certify->parsed()) {
      // --radius belongs to the trajectory section.
      if (!certify_trajectory && certify->count("--radius"))
        throw bc::InputError(
            "certify --radius: give --trajectory too (the box of starts of the trajectory certificate)");
      return RunDesignOrCertify(certify_c, true,
                                certify_trajectory ? std::optional<bc::TrajectoryOptions>(certify_tube) : std::nullopt);
    }
    for (auto& cmd : analysis)
      if (cmd.app->parsed()) return cmd.run();
  } catch (const bc::InputError& e) {
    Err() << "bearing-cert: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    Err() << "bearing-cert: error: out of memory: the formation is too large for this machine\n";
    return 2;
  } catch (const std::exception& e) {
    Err() << "bearing-cert: internal error: " << e.what() << "\n";
    return 4;
  }
  return 2;
}
