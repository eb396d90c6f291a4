// Shared pieces of the CLI's subcommands.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "lib/formation.h"
#include "lib/spectrum.h"

namespace bearing_cert::apps {

/// Options every subcommand that reads a formation file shares.
struct Common {
  std::string file;
  bool json = false;
  std::string path = "auto";
  Overrides overrides;
  bool normalize = false;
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
/// Loads the file and applies the overrides. @throws InputError.
Formation Load(const Common& c);
/// JSON object or text on stdout.
void Print(const Common& c, const nlohmann::json& j, const std::string& text);

/// Subcommands of the analysis stage (simulate, compare, campaign), defined
/// in apps/analysis_commands.cc. Option storage must outlive parsing: keep it
/// in static or heap storage captured by run().
std::vector<Command> RegisterAnalysisCommands(CLI::App& app);

/// Subcommands of the reports stage (report, reproduce), defined in
/// apps/report_commands.cc.
std::vector<Command> RegisterReportCommands(CLI::App& app);

}  // namespace bearing_cert::apps
