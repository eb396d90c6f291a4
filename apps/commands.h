// Shared pieces of the CLI's subcommands.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "analysis/pipeline.h"
#include "apps/progress.h"
#include "lib/formation.h"
#include "lib/problem.h"
#include "lib/spectrum.h"

namespace bearing_cert::apps {

/// Options every subcommand that reads a formation file shares.
struct Common {
  std::string file;
  bool json = false;
  std::string path = "auto";
  Overrides overrides;
  bool normalize = false;
  bool retarget = false;  ///< certify --retarget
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

/// FILE, --json, --spectrum-path.
void AddFile(CLI::App* cmd, Common& c);
/// --a --b --h --T --T-bar --gamma.
void AddOverrides(CLI::App* cmd, Common& c);
SpectrumOptions SpectrumOpts(const Common& c);
/// Loads the file once (recording its SHA-256 in c.input_sha256), applies the
/// overrides and resolves what `needs` asks for. @throws InputError naming
/// the key and the flag.
Problem LoadProblem(const Common& c, Needs needs);
/// The pipeline's options from the shared flags (spectrum path, --normalize).
AssessOptions AssessOpts(const Common& c);
/// The JSON object or the text on stdout. The object gets the envelope of
/// the output contract (docs/schema/README.md): schema, command, version,
/// input_sha256.
void Print(const Common& c, nlohmann::json j, const std::string& text);

/// Subcommands of the analysis stage (simulate, compare, campaign), defined
/// in apps/analysis_commands.cc. Option storage must outlive parsing: keep it
/// in static or heap storage captured by run().
std::vector<Command> RegisterAnalysisCommands(CLI::App& app);

/// Subcommands of the reports stage (report, reproduce), defined in
/// apps/report_commands.cc.
std::vector<Command> RegisterReportCommands(CLI::App& app);

/// The `hardware` subcommand, defined in apps/hardware_command.cc.
std::vector<Command> RegisterHardwareCommands(CLI::App& app);

}  // namespace bearing_cert::apps
