#include "reports/gnuplot.h"

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "lib/safe_output.h"
#include "reports/internal/process.h"

namespace bearing_cert {
namespace {

std::string FirstLine(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

// The last k non-empty lines of s, joined by " | " (gnuplot's error is at the end).
std::string LastLines(const std::string& s, int k) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < s.size()) {
    std::size_t end = s.find('\n', start);
    if (end == std::string::npos) end = s.size();
    std::string line = s.substr(start, end - start);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    // gnuplot echoes the whole offending command: keep its end, where the caret points.
    if (line.size() > 240) line = "..." + line.substr(line.size() - 240);
    if (!line.empty()) lines.push_back(line);
    start = end + 1;
  }
  std::string out;
  for (std::size_t i = lines.size() > static_cast<std::size_t>(k) ? lines.size() - k : 0; i < lines.size(); ++i)
    out += (out.empty() ? "" : " | ") + lines[i];
  return out;
}

bool NonEmptyFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

}  // namespace

std::string GnuplotQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

Gnuplot FindGnuplot(const GnuplotOptions& options) {
  std::string program = options.executable;
  if (program.empty()) {
    const char* env = std::getenv("BEARING_CERT_GNUPLOT");
    program = env && *env ? env : "gnuplot";
  }
  const std::string install = "install the Debian package gnuplot-nox (apt-get install gnuplot-nox)";
  Gnuplot g;
  g.options = options;
  g.path = internal::FindExecutable(program);
  if (g.path.empty())
    throw ToolMissing("gnuplot not found (looked for '" + program + "'" +
                      (program.find('/') == std::string::npos ? " on PATH" : "") +
                      "): reports draw their figures with gnuplot; " + install);
  if (g.path[0] != '/') g.path = std::filesystem::absolute(g.path).string();
  // Both terminals must exist: an unknown terminal is a gnuplot error (non-zero exit).
  const internal::ProcessResult r =
      internal::RunProcess({g.path, "-e",
                            "set terminal pngcairo; set terminal svg; print sprintf('gnuplot %g patchlevel %s', "
                            "GPVAL_VERSION, GPVAL_PATCHLEVEL)"});
  if (!r.started || r.exit_code != 0)
    throw ToolMissing(g.path + " cannot render PNG (pngcairo) and SVG: " + FirstLine(r.output) + "; " + install);
  g.version = FirstLine(LastLines(r.output, 1));
  return g;
}

void RenderFigure(const Gnuplot& g, const PlotScript& plot, const std::string& dir) {
  namespace fs = std::filesystem;
  const std::string sub = dir + "/gnuplot";
  std::error_code ec;
  fs::create_directories(sub, ec);
  if (ec) throw std::runtime_error(sub + ": cannot create: " + ec.message());
  for (const auto& [name, content] : plot.data) WriteFileAtomic(sub + "/" + name, content);
  const std::string size = std::to_string(g.options.width) + "," + std::to_string(g.options.height);
  std::string script;
  script += "# " + plot.stem + ": rendered by bearing-cert with " + g.version + ".\n";
  script += "# Regenerate from the report directory: gnuplot gnuplot/" + plot.stem + ".gp\n";
  script += "set encoding utf8\n";
  script +=
      "set terminal pngcairo size " + size + " enhanced font 'DejaVu Sans,12' linewidth 1.5 background rgb 'white'\n";
  script += "set output " + GnuplotQuote(plot.stem + ".png") + "\n";
  script += plot.commands + "\nunset output\nreset\n";
  script += "set terminal svg size " + size + " enhanced font 'DejaVu Sans,12' linewidth 1.5 background rgb 'white'\n";
  script += "set output " + GnuplotQuote(plot.stem + ".svg") + "\n";
  script += plot.commands + "\nunset output\n";
  const std::string script_name = "gnuplot/" + plot.stem + ".gp";
  WriteFileAtomic(dir + "/" + script_name, script);
  const internal::ProcessResult r = internal::RunProcess({g.path, script_name}, dir);
  if (!r.started || r.exit_code != 0)
    throw std::runtime_error("gnuplot failed on " + script_name + " (exit " + std::to_string(r.exit_code) +
                             "): " + LastLines(r.output, 6));
  for (const char* ext : {".png", ".svg"})
    if (!NonEmptyFile(dir + "/" + plot.stem + ext))
      throw std::runtime_error("gnuplot did not write " + plot.stem + ext + ": " + LastLines(r.output, 6));
}

}  // namespace bearing_cert
