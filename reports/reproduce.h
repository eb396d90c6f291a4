// Reproduction of the paper's examples: the §V simulation (examples/cube.json)
// and a §VI-style leader–follower formation (examples/six_robots.json) as
// reports, and a page comparing the paper's claims with what the toolkit finds.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/document.h"
#include "reports/gnuplot.h"
#include "reports/report.h"

namespace bearing_cert {

/// The bundled examples directory known at build time (the source tree's examples/).
std::string DefaultExamplesDir();

/// Options of `reproduce`.
struct ReproduceOptions {
  /// Directory holding cube.json and six_robots.json; empty: DefaultExamplesDir().
  std::string examples_dir;
  GnuplotOptions gnuplot;
  /// The command line that regenerates the page; empty: "bearing-cert reproduce --out DIR".
  std::string command;
  Progress progress;
};

/// One claim of the paper beside the toolkit's measured figure.
struct PaperClaim {
  std::string example;      ///< "§V cube" or "§VI six robots"
  std::string claim;        ///< what the paper states
  std::string where;        ///< section and figure of the paper
  std::string measured;     ///< the toolkit's figure (simulation)
  std::string agreement;    ///< "agrees" or "differs"
  std::string certificate;  ///< what the certificate says about it
  std::string link;         ///< the report section or figure that shows it
};

/// The paper's claims for the §V example (`cube`) and the §VI-style example
/// (`six`), each with the toolkit's measured figure.
std::vector<PaperClaim> PaperClaims(const ReportData& cube, const ReportData& six);

/// The comparison page (claims, which sufficient conditions the gains meet,
/// links to both reports, how to reproduce).
Document BuildReproduceDocument(const ReportData& cube, const ReportData& six, const std::vector<PaperClaim>& claims,
                                const std::string& command, const std::string& gnuplot_version, double seconds);

/// What `reproduce` did.
struct ReproduceOutcome {
  std::string out_dir;
  std::vector<PaperClaim> claims;
  double seconds = 0;
  std::vector<std::string> files;                           ///< relative to out_dir
  std::vector<std::pair<std::string, std::string>> inputs;  ///< (path, SHA-256) of each example read
  /// The `reproduce` object of the output contract (docs/schema/reproduce.json).
  nlohmann::json ToJson() const;
};

/// Builds DIR/cube/ and DIR/six_robots/ (full reports), DIR/reproduce.html,
/// DIR/reproduce.md and DIR/reproduce.json in a staging directory and renames
/// it to `out`.
/// @throws InputError (ToolMissing when gnuplot is missing; a missing example
///   names the directory and --examples), runtime_error when gnuplot fails.
ReproduceOutcome Reproduce(const ReproduceOptions& options, const std::string& out, bool force);

}  // namespace bearing_cert
