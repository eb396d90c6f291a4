// The certification report: one directory with report.html, report.md, the
// figures as PNG and SVG, and certificate.json (the `certify --json` object);
// with a robot profile also the "Hardware deployment" section, its figure and
// hardware.json (the `hardware --json` object).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/hardware.h"
#include "analysis/simulate.h"
#include "lib/design.h"
#include "lib/formation.h"
#include "lib/robot_profile.h"
#include "lib/spectrum.h"
#include "reports/document.h"
#include "reports/figures.h"
#include "reports/gnuplot.h"
#include "verify/certify.h"
#include "verify/trajectory.h"

namespace bearing_cert {

/// Called with a short description before each long step (may be empty).
using Progress = std::function<void(const std::string&)>;

/// report.pdf, printed from report.html by headless Chromium. Optional: when
/// Chromium is missing or fails, the report says so and has no PDF.
struct PdfOptions {
  bool enabled = true;
  /// Program name or path; empty: $BEARING_CERT_CHROMIUM when set, else
  /// "chromium" (then "chromium-browser") on $PATH.
  std::string executable;
  int timeout_seconds = 120;  ///< Chromium is killed after this (via timeout(1) when installed)
};

/// The Chromium report.pdf would be printed with: its absolute path, or empty
/// when PDFs are disabled or it is not found.
std::string FindChromium(const PdfOptions& options);

/// Prints `dir`/report.html to `dir`/report.pdf with headless Chromium. Never
/// throws: returns "" on success, else why no PDF was written (and removes a
/// partial one).
std::string PrintReportPdf(const std::string& chromium, const std::string& dir, const PdfOptions& options);

/// Options of the report stage.
struct ReportOptions {
  SpectrumOptions spectrum;
  CertifyOptions certify;
  analysis::SimulateOptions simulate;
  /// The trajectory certificate of the "Trajectory certificate" section (always
  /// computed: a report's formation has gains, γ and an initial condition).
  TrajectoryOptions trajectory;
  GnuplotOptions gnuplot;
  PdfOptions pdf;
  /// The formation file: named in "how to reproduce"; never written over.
  /// Empty: the formation did not come from a file.
  std::string input_path;
  /// SHA-256 of the bytes the formation was parsed from (Source::sha256 of
  /// LoadSource, never a second read of input_path, which may be a pipe).
  /// Empty: not recorded.
  std::string input_sha256;
  /// The command line that regenerates the report; empty: built from input_path.
  std::string command;
  /// A robot profile file: the report then runs the hardware stage once, as
  /// `bearing-cert hardware FILE --profile PROFILE` does (gains chosen by the
  /// search for the profile, certified, validated), and adds its section, its
  /// figure and hardware.json. Empty: no hardware stage, the report as without it.
  std::string profile_path;
  /// The hardware stage's validation (`hardware --runs --seed --threads`); the
  /// defaults are `hardware`'s.
  analysis::ValidationOptions hardware_validation;
  /// The hardware stage's trajectory route (`hardware --no-trajectory`: false).
  bool hardware_trajectory = true;
  /// The `hardware ... --json` command line that prints hardware.json; empty:
  /// built from input_path, profile_path and hardware_validation.
  std::string hardware_command;
  Progress progress;
};

/// The hardware stage of a report (ReportOptions::profile_path).
struct HardwareReport {
  ProfileSource profile;
  analysis::HardwareResult result;
  /// What `bearing-cert hardware FILE --profile PROFILE --json` prints (same
  /// options): HardwareJson in the envelope of the output contract.
  nlohmann::json json;
  std::string command;  ///< the `hardware` command line that prints `json`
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
  /// The trajectory certificate (verify/trajectory.h) of the simulated start
  /// (p0, or p0' with --normalize), so its tube and the simulation's curves are
  /// of one start.
  TrajectoryCertificate trajectory;
  std::string input_path, input_sha256, command;
  /// Present when ReportOptions::profile_path was given.
  std::optional<HardwareReport> hardware;
};

/// Runs the stages: the hardware stage first when a profile is given (its
/// input errors are immediate), then spectrum, design, certificate, simulation,
/// trajectory certificate.
/// @throws InputError when gains, gamma or the initial condition are missing,
///   an option is invalid, or the profile is unreadable or invalid or does not
///   fit the formation (the same message as `hardware`). Numerical outcomes are
///   in the data.
ReportData ComputeReport(const Formation& f, const ReportOptions& options);

/// The verdict in one line; a failing formation says so in its first word.
std::string VerdictLine(const ReportData& r);

/// Section ids of a report, in order (the verdict precedes them); with
/// `hardware`, "hardware" before "reproduce".
std::vector<std::string> ReportSectionIds(bool hardware = false);

/// Every figure of the report: BuildFigures, then HardwareSpeedFigure when
/// r.hardware is present.
std::vector<FigureSpec> ReportFigures(const ReportData& r);

/// The report as a document (sections in the order of ReportSectionIds()).
/// `pdf_note`: what became of report.pdf, one sentence for "How to reproduce"
/// (empty: not mentioned).
Document BuildReportDocument(const ReportData& r, const std::vector<FigureSpec>& figures,
                             const std::string& gnuplot_version, const std::string& pdf_note = "");

/// Writes into the existing directory `dir`: every figure (PNG, SVG, and its
/// gnuplot script and data under gnuplot/), report.md, report.html,
/// certificate.json, simulation.json, trajectory.csv, and hardware.json when
/// r.hardware is present. Returns the file names written, relative to dir.
/// @throws std::runtime_error when gnuplot fails; InputError on a refused write.
std::vector<std::string> WriteReportFiles(const ReportData& r, const Gnuplot& g, const std::string& dir,
                                          const Progress& progress = {}, const std::string& pdf_note = "");

/// What `report` did.
struct ReportOutcome {
  std::string out_dir;
  std::string verdict;  ///< VerdictLine
  Verdict conclusion = Verdict::kInconclusive;
  int exit_code = 3;               ///< as `certify`: 0 verified, 1 refuted, 3 inconclusive
  std::vector<std::string> files;  ///< relative to out_dir
  /// Why there is no report.pdf (Chromium missing or failed); empty when it
  /// was printed or PDFs were disabled.
  std::string pdf_missing;
  /// With a profile: the hardware verdict in one line (e.g. "certified
  /// (verified)"), and `hardware`'s exit status (not the report's).
  std::optional<std::string> hardware_verdict;
  std::optional<int> hardware_exit_code;
};

/// The whole stage: checks the input, loads and checks the profile (when
/// given) and finds gnuplot first (so a missing tool, a bad file or a bad
/// profile fails before any work and leaves nothing behind), then
/// computes, builds the report in a staging directory beside `out` and renames
/// it into place.
/// @param force replace an existing `out`
/// @throws InputError (ToolMissing when gnuplot is missing) and runtime_error
///   when gnuplot fails; `out` is then untouched.
ReportOutcome MakeReport(const Formation& f, const ReportOptions& options, const std::string& out, bool force);

}  // namespace bearing_cert
