// Shared pieces of the CLI's subcommands.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "analysis/pipeline.h"
#include "apps/entries/entries.h"
#include "apps/progress.h"
#include "lib/formation.h"
#include "lib/problem.h"
#include "lib/spectrum.h"
#include "verify/trajectory.h"

namespace bearing_cert::apps {

/// Options every subcommand that reads a formation file shares.
struct Common {
  std::string file;
  bool json = false;
  /// --spectrum-path, --a ... --gamma, --normalize: the entries' shared options
  /// (apps/entries/entries.h).
  commands::CommonOptions options;
  /// --quiet: no progress on stderr (apps/progress.h).
  bool quiet = false;
  /// The subcommand's name (set by AddFile): the `command` key of its JSON.
  std::string command;
  /// SHA-256 of the bytes Load() parsed: the `input_sha256` key (set by Load).
  mutable std::string input_sha256;
};

/// A registered subcommand: run() is called when app->parsed().
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// The subcommand NAME of `app` that reads FILE: FILE, --json, --quiet, --spectrum-path.
CLI::App* AddFile(CLI::App& app, const std::string& name, const std::string& help, Common& c);
/// The help texts of --a --b --h --T --T-bar --gamma.
struct OverrideHelp {
  const char *a, *b, *h, *T, *T_bar, *gamma;
};
/// Their meaning as overrides of the file's values.
extern const OverrideHelp kOverrideHelp;
/// --a --b --h --T --T-bar --gamma.
void AddOverrides(CLI::App* cmd, Common& c, const OverrideHelp& help = kOverrideHelp);
/// An option NAME whose value goes to *dst (a number flag without a default).
void AddNumber(CLI::App* cmd, const char* name, std::optional<double>* dst, const char* help);
/// An option NAME=DIR (or FILE) that records that it was given, even as an
/// empty string (which the writers refuse).
CLI::Option* AddGiven(CLI::App* cmd, const char* name, std::string* value, bool* given, const char* help);
/// Reads FILE once (the entries call it when they need the formation).
commands::SourceLoader Loader(const Common& c);
/// The entries' shared options, with the progress line's callback.
commands::CommonOptions Options(const Common& c, ProgressLine& progress);
/// Loads the file once (recording its SHA-256 in c.input_sha256), applies the
/// overrides and resolves what `needs` asks for. @throws InputError naming
/// the key and the flag.
Problem LoadProblem(const Common& c, Needs needs);
/// The JSON object (with the envelope of the output contract,
/// docs/schema/README.md) or the text on stdout.
void Print(const Common& c, const commands::Outcome& out);

/// Subcommands of the analysis stage (simulate, compare, campaign), defined
/// in apps/analysis_commands.cc. Option storage must outlive parsing: keep it
/// in static or heap storage captured by run().
std::vector<Command> RegisterAnalysisCommands(CLI::App& app);

/// Subcommands of the reports stage (report, reproduce), defined in
/// apps/report_commands.cc.
std::vector<Command> RegisterReportCommands(CLI::App& app);

/// The `hardware` subcommand, defined in apps/hardware_command.cc.
std::vector<Command> RegisterHardwareCommands(CLI::App& app);

/// The `prove` subcommand, defined in apps/prove_command.cc.
std::vector<Command> RegisterProveCommands(CLI::App& app);
/// --radius, and with `all` --order --s-max --basin-loss, into `o` (prove,
/// certify --trajectory).
void AddTrajectoryOptions(CLI::App* cmd, TrajectoryOptions& o, bool all);

}  // namespace bearing_cert::apps
