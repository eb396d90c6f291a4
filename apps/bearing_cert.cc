// bearing-cert: the command-line front end. Each subcommand parses, calls one
// library stage and prints its Result; no mathematics lives here.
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

void AddFile(CLI::App* cmd, Common& c) {
  c.command = cmd->get_name();
  cmd->add_option("FILE", c.file, "Formation file: JSON, or YAML when the name ends in .yaml or .yml (see README)")
      ->required();
  cmd->add_flag("--json", c.json, "Print exactly one JSON object on stdout");
  cmd->add_flag("--quiet", c.quiet,
                "No progress on stderr (shown only when stderr is a terminal, for phases that last a second)");
  cmd->add_option("--spectrum-path", c.path,
                  "Eigenvalue estimates: auto (dense up to dn = 120), dense, sparse (certified bounds: dense up to dn "
                  "= 24, sparse LDL^T inertia above)")
      ->check(CLI::IsMember({"auto", "dense", "sparse"}));
}

void AddOverrides(CLI::App* cmd, Common& c) {
  auto opt = [&](const char* name, std::optional<double>* dst, const char* help) {
    cmd->add_option_function<double>(
        name, [dst](const double& v) { *dst = v; }, help);
  };
  opt("--a", &c.overrides.gains.a, "Gain a > 0 of (2)/(18) (overrides gains.a)");
  opt("--b", &c.overrides.gains.b, "Gain b > 0 of (2)/(18) (overrides gains.b)");
  opt("--h", &c.overrides.gains.h, "Exponent h > 0 of mu in (3)/(23) (overrides gains.h)");
  opt("--T", &c.overrides.gains.T, "Prescribed convergence time T > 0 (overrides gains.T)");
  opt("--T-bar", &c.overrides.gains.T_bar, "T_bar > T selects the hardware schedule (23) (overrides gains.T_bar)");
  opt("--gamma", &c.overrides.gamma, "Collision radius gamma > 0 of (7) (overrides gamma)");
}

bc::SpectrumOptions SpectrumOpts(const Common& c) {
  bc::SpectrumOptions o;
  if (c.path == "dense") o.path = bc::SpectrumOptions::Path::kDense;
  if (c.path == "sparse") o.path = bc::SpectrumOptions::Path::kSparse;
  return o;
}

bc::Problem LoadProblem(const Common& c, bc::Needs needs) {
  // One read: the hash is of the bytes parsed (FILE may be a pipe).
  bc::Problem p = bc::ResolveProblem(bc::LoadSource(c.file), c.overrides, needs);
  c.input_sha256 = p.source.sha256;
  return p;
}

bc::AssessOptions AssessOpts(const Common& c) {
  bc::AssessOptions o;
  o.spectrum = SpectrumOpts(c);
  o.certify.normalize = c.normalize;
  o.certify.retarget = c.retarget;
  return o;
}

void Print(const Common& c, nlohmann::json j, const std::string& text) {
  if (c.json) {
    bc::contract::Stamp(j, c.command, bc::ToolVersion(), c.input_sha256);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << text;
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
  const bc::Problem p = LoadProblem(c, bc::Needs::kTarget);
  // The directory is checked (and its staging directory made) before the computation.
  std::optional<bc::OutputDirectory> out;
  if (x.given) out.emplace("--export", x.dir, x.force, std::vector<std::string>{c.file}, "check");
  bc::AssessOptions o = AssessOpts(c);
  o.check = true;
  ProgressLine progress(c.command, ProgressLine::Wanted(c.quiet));
  o.progress = progress.PhaseCallback();
  const bc::Assessment a = bc::Assess(p, o);
  progress.Done();
  std::string text = bc::CheckText(p.formation(), a.spectrum, *a.check);
  if (out) {
    const std::vector<std::string> files = bc::WriteCheckExport(p.formation(), *a.check, out->staging());
    out->Commit();
    text += "exported to " + out->dir() + ": " + JoinNames(files) + "\n";
  }
  Print(c, bc::CheckJson(p.formation(), a.spectrum, *a.check), text);
  return 0;
}

int RunDesignOrCertify(const Common& c, bool certify) {
  const bc::Problem p = LoadProblem(c, bc::Needs::kControl);
  bc::AssessOptions o = AssessOpts(c);
  o.design = true;
  o.certificate = true;  // design prints the enclosures beside its estimates
  ProgressLine progress(c.command, ProgressLine::Wanted(c.quiet));
  o.progress = progress.PhaseCallback();
  const bc::Assessment a = bc::Assess(p, o);
  progress.Done();
  const bc::Formation& f = p.formation();
  if (certify) {
    Print(c, bc::CertifyJson(f, a.spectrum, *a.design, *a.certificate),
          bc::CertifyText(f, a.spectrum, *a.design, *a.certificate));
    return a.certificate->ExitCode();
  }
  Print(c, bc::DesignJson(f, a.spectrum, *a.design, *a.certificate),
        bc::DesignText(f, a.spectrum, *a.design, *a.certificate));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "bearing-cert: check, design and certify prescribed-time bearing-only formation control\n"
      "(Li, Tnunay, Zhao, Meng, Xie, Ding). Values are floating-point estimates; [lower, upper]\n"
      "are certified enclosures; verdicts are verified / refuted / inconclusive.\n"
      "Exit status: 0 success (certify, hardware, report: all verified), 1 something refuted\n"
      "(hardware: or a validation run exceeded a certified bound), 2 bad input or usage,\n"
      "3 nothing refuted but something inconclusive, 4 internal error (a bug: please report it)."};
  app.set_version_flag("--version", std::string("bearing-cert ") + BEARING_CERT_VERSION);
  app.require_subcommand(1);

  Common check_c, design_c, certify_c;
  CLI::App* check = app.add_subcommand("check", "Bearing rigidity (exact), rank and the spectral quantities");
  AddFile(check, check_c);
  CheckExport check_x;
  check
      ->add_option_function<std::string>(
          "--export",
          [&check_x](const std::string& v) {
            check_x.dir = v;
            check_x.given = true;
          },
          "Write B*, B*_w, the follower blocks (leaders) and the exact flex (rigidity refuted) to the new "
          "directory DIR: Matrix Market (.mtx), flex.csv and one MATLAB file matrices.mat")
      ->type_name("DIR");
  check->add_flag("--force", check_x.force,
                  "Replace an existing --export DIR, only one bearing-cert wrote (stamped .bearing-cert-output)");
  CLI::App* design = app.add_subcommand(
      "design", "The paper's conditions (7), (9)/(20), b_min and the sharp gain thresholds for the file's gains");
  AddFile(design, design_c);
  AddOverrides(design, design_c);
  design->add_flag("--normalize", design_c.normalize, "Certify the normalised start p0' (docs/theory.md 6.4)");
  CLI::App* certify = app.add_subcommand(
      "certify",
      "Certify every hypothesis of Theorem 2 (leaderless) or 4 (leaders); exit 0/1/3 = verified/refuted/inconclusive");
  AddFile(certify, certify_c);
  AddOverrides(certify, certify_c);
  CLI::Option* normalize =
      certify->add_flag("--normalize", certify_c.normalize,
                        "Certify the normalised start p0' = centroid(p*) + (s*/s0)(p0 - centroid(p0))");
  certify
      ->add_flag("--retarget", certify_c.retarget,
                 "Certify p0 against p*' = centroid(p0) + (s0/s*)(p* - centroid(p*)), the target moved to the start's "
                 "centroid and scale (leaderless; excludes --normalize)")
      ->excludes(normalize);

  std::vector<bc::apps::Command> analysis = bc::apps::RegisterAnalysisCommands(app);
  for (auto& c : bc::apps::RegisterReportCommands(app)) analysis.push_back(c);
  for (auto& c : bc::apps::RegisterHardwareCommands(app)) analysis.push_back(c);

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
    if (certify->parsed()) return RunDesignOrCertify(certify_c, true);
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
