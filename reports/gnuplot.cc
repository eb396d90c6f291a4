#include "reports/gnuplot.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <locale>
#include <sstream>
#include <tuple>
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

// A length in inches for a terminal's size: "3.5", "7.16".
std::string Inches(double x) {
  std::ostringstream o;
  o.imbue(std::locale::classic());
  o << x;
  return o.str();
}

bool NonEmptyFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
}

// One UTF-8 code point of s at *at (advanced past it); 0xFFFD when malformed.
char32_t NextCodePoint(const std::string& s, std::size_t* at) {
  const unsigned char c = static_cast<unsigned char>(s[*at]);
  int extra = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
  if (extra < 0 || *at + extra >= s.size() + (extra == 0)) {
    ++*at;
    return 0xFFFD;
  }
  char32_t cp = extra == 0 ? c : (c & (0x3F >> extra));
  for (int k = 1; k <= extra; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[*at + k]) & 0x3F);
  *at += extra + 1;
  return cp;
}

// The LaTeX math source of a symbol the figures use, or "" when it is none.
std::string MathSymbol(char32_t cp) {
  switch (cp) {
    case U'α': return "\\alpha";
    case U'β': return "\\beta";
    case U'γ': return "\\gamma";
    case U'δ': return "\\delta";
    case U'ε': return "\\varepsilon";
    case U'η': return "\\eta";
    case U'κ': return "\\kappa";
    case U'λ': return "\\lambda";
    case U'μ': return "\\mu";
    case U'σ': return "\\sigma";
    case U'‖': return "\\|";
    case U'≤': return "\\le";
    case U'≥': return "\\ge";
    case U'≠': return "\\neq";
    case U'−': return "-";
    case U'×': return "\\times";
    case U'·': return "\\cdot";
    case U'¹': return "^{1}";
    case U'²': return "^{2}";
    case U'∞': return "\\infty";
    case U'≈': return "\\approx";
    case U'⊗': return "\\otimes";
    case U'°': return "^{\\circ}";
    default: return "";
  }
}

// Text mode: LaTeX's special characters escaped.
std::string LatexEscape(char c) {
  switch (c) {
    case '#': return "\\#";
    case '$': return "\\$";
    case '%': return "\\%";
    case '&': return "\\&";
    case '~': return "\\textasciitilde{}";
    case '\\': return "\\textbackslash{}";
    case '{': return "\\{";
    case '}': return "\\}";
    case '<': return "$<$";
    case '>': return "$>$";
    case '|': return "$|$";
    default: return std::string(1, c);
  }
}

// Enhanced text to LaTeX: _{x} and ^{x} (or one character) become math sub-
// and superscripts, symbols math macros, the rest escaped text.
std::string EnhancedToLatex(const std::string& s) {
  std::string out;
  bool math = false;
  auto to_math = [&] {
    if (!math) out += '$';
    math = true;
  };
  auto to_text = [&] {
    if (math) out += '$';
    math = false;
  };
  std::size_t at = 0;
  while (at < s.size()) {
    const char c = s[at];
    if ((c == '_' || c == '^') && at + 1 < s.size()) {
      std::string arg;
      if (s[at + 1] == '{') {
        const std::size_t close = s.find('}', at + 2);
        arg = s.substr(at + 2, (close == std::string::npos ? s.size() : close) - at - 2);
        at = close == std::string::npos ? s.size() : close + 1;
      } else {
        std::size_t next = at + 1;
        NextCodePoint(s, &next);
        arg = s.substr(at + 1, next - at - 1);
        at = next;
      }
      // The argument in math mode: its symbols as macros, letters as they are.
      std::string inner;
      for (std::size_t k = 0; k < arg.size();) {
        const char32_t cp = NextCodePoint(arg, &k);
        const std::string m = cp < 0x80 ? std::string() : MathSymbol(cp);
        if (!m.empty())
          inner += m + " ";
        else if (cp < 0x80 && std::isalnum(static_cast<int>(cp)))
          inner += static_cast<char>(cp);
        else if (cp < 0x80 && std::string("+-*/=(),.' ").find(static_cast<char>(cp)) != std::string::npos)
          inner += static_cast<char>(cp);
        else if (cp < 0x80)
          inner += "\\text{" + LatexEscape(static_cast<char>(cp)) + "}";
      }
      to_math();
      out += std::string(1, c) + "{" + inner + "}";
      continue;
    }
    const std::size_t start = at;
    const char32_t cp = NextCodePoint(s, &at);
    if (cp < 0x80) {
      to_text();
      out += LatexEscape(s[start]);
      continue;
    }
    if (cp == U'–' || cp == U'—') {  // en and em dash
      to_text();
      out += cp == U'–' ? "--" : "---";
      continue;
    }
    if (cp >= 0x300 && cp < 0x370) continue;  // a combining accent (p̄): dropped
    const std::string m = MathSymbol(cp);
    to_math();
    out += m.empty() ? "?" : m + " ";
  }
  to_text();
  return out;
}

// A gnuplot single-quoted string literal of s ('' for a quote).
std::string SingleQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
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
                            "set terminal pngcairo; set terminal svg; set terminal pdfcairo; set terminal cairolatex; "
                            "print sprintf('gnuplot %g patchlevel %s', "
                            "GPVAL_VERSION, GPVAL_PATCHLEVEL)"});
  if (!r.started || r.exit_code != 0)
    throw ToolMissing(g.path + " cannot render PNG (pngcairo), SVG, PDF (pdfcairo) and LaTeX (cairolatex): " +
                      FirstLine(r.output) + "; " + install);
  g.version = FirstLine(LastLines(r.output, 1));
  return g;
}

std::string LatexCommands(const std::string& commands) {
  std::string out, last, before;  // the last two words before a string literal
  const std::size_t n = commands.size();
  auto is_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; };
  auto number = [](const std::string& w) {
    return !w.empty() &&
           std::all_of(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  };
  std::size_t at = 0;
  while (at < n) {
    const char c = commands[at];
    if (c == '\'' || c == '"') {
      std::string value;
      std::size_t k = at + 1;
      while (k < n) {
        if (c == '\'' && commands[k] == '\'') {
          if (k + 1 < n && commands[k + 1] == '\'') {
            value += '\'';
            k += 2;
            continue;
          }
          break;
        }
        if (c == '"' && commands[k] == '"') break;
        if (c == '"' && commands[k] == '\\' && k + 1 < n) {
          value += commands[k + 1] == 'n' ? '\n' : commands[k + 1];
          k += 2;
          continue;
        }
        value += commands[k++];
      }
      const std::size_t end = std::min(k + 1, n);
      const bool label = last == "title" || last == "xlabel" || last == "ylabel" || last == "zlabel" ||
                         (number(last) && before == "label");
      const bool format = before == "format" && (last == "x" || last == "y" || last == "z");
      if (label)
        out += SingleQuote(EnhancedToLatex(value));
      else if (format)
        out += SingleQuote("$" + value + "$");
      else
        out += commands.substr(at, end - at);
      at = end;
      last.clear();
      before.clear();
      continue;
    }
    if (is_word(c)) {
      std::size_t k = at;
      while (k < n && is_word(commands[k])) ++k;
      before = last;
      last = commands.substr(at, k - at);
      out += last;
      at = k;
      continue;
    }
    if (!std::isspace(static_cast<unsigned char>(c))) last.clear(), before.clear();
    out += c;
    ++at;
  }
  return out;
}

std::vector<std::string> PrintOutputs(const std::string& stem) {
  return {"pdf/" + stem + ".pdf",   "pdf/" + stem + "_wide.pdf",   "latex/" + stem + ".tex",
          "latex/" + stem + ".pdf", "latex/" + stem + "_wide.tex", "latex/" + stem + "_wide.pdf"};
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
  if (g.options.print) {
    for (const char* d : {"/pdf", "/latex"}) {
      fs::create_directories(dir + d, ec);
      if (ec) throw std::runtime_error(dir + d + ": cannot create: " + ec.message());
    }
    // Print versions at the IEEE column widths: every font scaled so the
    // smallest (the 10 pt agent labels) is at least 8 pt on paper.
    const std::string latex = LatexCommands(plot.commands);
    const std::string fontscale = " fontscale " + Inches(kPrintFontScale);
    for (const auto& [w, h, suffix] : {std::tuple{kSingleColumnInches, kSingleColumnHeightInches, ""},
                                       std::tuple{kDoubleColumnInches, kDoubleColumnHeightInches, "_wide"}}) {
      const std::string print_size = Inches(w) + "in," + Inches(h) + "in";
      script += "reset\nset terminal pdfcairo size " + print_size + " enhanced font 'DejaVu Sans,12'" + fontscale +
                " linewidth 1 background rgb 'white'\n";
      script += "set output " + GnuplotQuote("pdf/" + plot.stem + suffix + ".pdf") + "\n";
      script += plot.commands + "\nunset output\n";
      script += "reset\nset terminal cairolatex pdf input colortext size " + print_size + " font ',12'" + fontscale +
                " linewidth 1\n";
      script += "set output " + GnuplotQuote("latex/" + plot.stem + suffix + ".tex") + "\n";
      script += latex + "\nunset output\n";
    }
  }
  const std::string script_name = "gnuplot/" + plot.stem + ".gp";
  WriteFileAtomic(dir + "/" + script_name, script);
  const internal::ProcessResult r = internal::RunProcess({g.path, script_name}, dir);
  if (!r.started || r.exit_code != 0)
    throw std::runtime_error("gnuplot failed on " + script_name + " (exit " + std::to_string(r.exit_code) +
                             "): " + LastLines(r.output, 6));
  std::vector<std::string> outputs = {plot.stem + ".png", plot.stem + ".svg"};
  if (g.options.print)
    for (const std::string& p : PrintOutputs(plot.stem)) outputs.push_back(p);
  for (const std::string& file : outputs)
    if (!NonEmptyFile(dir + "/" + file))
      throw std::runtime_error("gnuplot did not write " + file + ": " + LastLines(r.output, 6));
}

}  // namespace bearing_cert
