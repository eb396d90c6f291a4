// Driving gnuplot: every figure of a report is a data file plus a script that
// gnuplot renders with its pngcairo and svg terminals.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "lib/errors.h"

namespace bearing_cert {

/// A program the reports need is missing or unusable. An InputError, so the
/// CLI exits with status 2 and one line on stderr.
class ToolMissing : public InputError {
 public:
  explicit ToolMissing(const std::string& what) : InputError(what) {}
};

/// Where to find gnuplot.
struct GnuplotOptions {
  /// Program name or path; empty: $BEARING_CERT_GNUPLOT when set, else
  /// "gnuplot" on $PATH.
  std::string executable;
  /// PNG size in pixels (the SVG uses the same size in its own units).
  int width = 960, height = 600;
};

/// A gnuplot found and checked to have both terminals.
struct Gnuplot {
  std::string path;     ///< absolute path of the executable
  std::string version;  ///< e.g. "gnuplot 5.4 patchlevel 4"
  GnuplotOptions options;
};

/// Finds gnuplot and checks that it has the pngcairo and svg terminals.
/// @throws ToolMissing naming what is missing and the Debian package to install.
Gnuplot FindGnuplot(const GnuplotOptions& options = {});

/// One figure: its data files and the plotting commands (terminal-independent;
/// RenderFigure sets the terminal and output around them).
struct PlotScript {
  std::string stem;                                       ///< output files stem.png, stem.svg
  std::vector<std::pair<std::string, std::string>> data;  ///< (file name, contents)
  std::string commands;                                   ///< gnuplot commands that draw the figure
};

/// A string as a gnuplot double-quoted string literal (escapes \ and ").
std::string GnuplotQuote(const std::string& s);

/// Writes the data files and `gnuplot/<stem>.gp` under `dir`, runs gnuplot in
/// `dir` and checks that `<stem>.png` and `<stem>.svg` were written.
/// Data files go to `dir/gnuplot/`; the commands refer to them as "gnuplot/<name>".
/// @throws std::runtime_error with gnuplot's own message when it fails.
void RenderFigure(const Gnuplot& g, const PlotScript& plot, const std::string& dir);

}  // namespace bearing_cert
