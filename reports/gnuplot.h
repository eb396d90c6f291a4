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
  /// Also the print versions (PrintOutputs): PDF (pdfcairo) and LaTeX
  /// (cairolatex pdf) at the IEEE single- and double-column widths.
  bool print = true;
};

/// IEEE column widths in inches: single column and the full text width.
inline constexpr double kSingleColumnInches = 3.5, kDoubleColumnInches = 7.16;
/// Heights of the print versions in inches (the legend sits below the plot).
inline constexpr double kSingleColumnHeightInches = 2.9, kDoubleColumnHeightInches = 3.4;
/// Scale of the print terminals' fonts: the figures' fonts (12 pt text, 10 pt
/// agent labels) become at least 8 pt at print size.
inline constexpr double kPrintFontScale = 0.65;

/// The print files of figure `stem`, relative to the report directory:
/// pdf/<stem>.pdf (3.5 in wide), pdf/<stem>_wide.pdf (7.16 in), and for LaTeX
/// latex/<stem>.tex and latex/<stem>_wide.tex, each with the graphics it
/// includes (latex/<stem>.pdf, latex/<stem>_wide.pdf; the text is typeset by
/// the document: \input{latex/<stem>.tex} with graphicx and color loaded).
std::vector<std::string> PrintOutputs(const std::string& stem);

/// Gnuplot commands with every label, title and y/x format string turned from
/// gnuplot's enhanced text (UTF-8, _{..}, ^{..}) into LaTeX source, for the
/// cairolatex terminal: Greek letters and symbols become math macros, LaTeX's
/// special characters are escaped. Other strings (file names, colours, fonts)
/// are left alone.
std::string LatexCommands(const std::string& commands);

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
/// `dir` (once: one script sets every terminal in turn) and checks that
/// `<stem>.png` and `<stem>.svg` were written, and with options.print every
/// file of PrintOutputs(stem).
/// Data files go to `dir/gnuplot/`; the commands refer to them as "gnuplot/<name>".
/// @throws std::runtime_error with gnuplot's own message when it fails.
void RenderFigure(const Gnuplot& g, const PlotScript& plot, const std::string& dir);

}  // namespace bearing_cert
