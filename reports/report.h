// The certification report: one directory with report.html, report.md, the
// figures as PNG and SVG, and certificate.json (the `certify --json` object).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/simulate.h"
#include "lib/design.h"
#include "lib/formation.h"
#include "lib/spectrum.h"
#include "reports/document.h"
#include "reports/figures.h"
#include "reports/gnuplot.h"
#include "verify/certify.h"

namespace bearing_cert {

/// Called with a short description before each long step (may be empty).
using Progress = std::function<void(const std::string&)>;

/// Options of the report stage.
struct ReportOptions {
  SpectrumOptions spectrum;
  CertifyOptions certify;
  analysis::SimulateOptions simulate;
  GnuplotOptions gnuplot;
  /// The formation file: named in "how to reproduce"; never written over.
  /// Empty: the formation did not come from a file.
  std::string input_path;
  /// SHA-256 of the bytes the formation was parsed from (Source::sha256 of
  /// LoadSource, never a second read of input_path, which may be a pipe).
  /// Empty: not recorded.
  std::string input_sha256;
  /// The command line that regenerates the report; empty: built from input_path.
  std::string command;
  Progress progress;
};

/// Everything a report shows, computed once.
struct ReportData {
  Formation formation;
  SpectrumResult spectrum;
  DesignResult design;
  CertifyResult certificate;
  /// What `bearing-cert certify FILE --json` prints (same options) without
  /// its `timing`: the same bytes for the same input and version.
  nlohmann::json certificate_json;
  analysis::SimulationResult simulation;
  VecX simulated_start;               ///< p(t0) the simulation started from
  bool simulated_normalized = false;  ///< simulated_start is the normalised p0' of the certificate
  analysis::SimulateOptions simulate_options;
  std::string input_path, input_sha256, command;
};

/// Runs the stages: spectrum, design, certificate, simulation.
/// @throws InputError when gains, gamma or the initial condition are missing
///   or an option is invalid. Numerical outcomes are in the data.
ReportData ComputeReport(const Formation& f, const ReportOptions& options);

/// The verdict in one line; a failing formation says so in its first word.
std::string VerdictLine(const ReportData& r);

/// Section ids of a report, in order (the verdict precedes them).
std::vector<std::string> ReportSectionIds();

/// The report as a document (sections in the order of ReportSectionIds()).
Document BuildReportDocument(const ReportData& r, const std::vector<FigureSpec>& figures,
                             const std::string& gnuplot_version);

/// Writes into the existing directory `dir`: every figure (PNG, SVG, and its
/// gnuplot script and data under gnuplot/), report.md, report.html,
/// certificate.json, simulation.json, trajectory.csv. Returns the file names
/// written, relative to dir.
/// @throws std::runtime_error when gnuplot fails; InputError on a refused write.
std::vector<std::string> WriteReportFiles(const ReportData& r, const Gnuplot& g, const std::string& dir,
                                          const Progress& progress = {});

/// What `report` did.
struct ReportOutcome {
  std::string out_dir;
  std::string verdict;  ///< VerdictLine
  Verdict conclusion = Verdict::kInconclusive;
  int exit_code = 3;               ///< as `certify`: 0 verified, 1 refuted, 3 inconclusive
  std::vector<std::string> files;  ///< relative to out_dir
};

/// The whole stage: checks the input and finds gnuplot first (so a missing
/// tool or a bad file fails before any work and leaves nothing behind), then
/// computes, builds the report in a staging directory beside `out` and renames
/// it into place.
/// @param force replace an existing `out`
/// @throws InputError (ToolMissing when gnuplot is missing) and runtime_error
///   when gnuplot fails; `out` is then untouched.
ReportOutcome MakeReport(const Formation& f, const ReportOptions& options, const std::string& out, bool force);

}  // namespace bearing_cert
