#include "reports/document.h"

#include <cctype>
#include <sstream>

namespace bearing_cert {
namespace {

std::string EscapeHtml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A link [text](url) starting at s[k] == '['; false when there is none.
bool ParseLink(const std::string& s, std::size_t k, std::string* text, std::string* url, std::size_t* end) {
  if (s[k] != '[') return false;
  const std::size_t close = s.find("](", k);
  if (close == std::string::npos) return false;
  const std::size_t stop = s.find(')', close + 2);
  if (stop == std::string::npos) return false;
  *text = s.substr(k + 1, close - k - 1);
  *url = s.substr(close + 2, stop - close - 2);
  if (text->find('[') != std::string::npos || url->find(' ') != std::string::npos) return false;
  *end = stop;
  return true;
}

std::string InlineHtml(const std::string& s);

// Inline markup to HTML: `code`, **bold**, [text](url), \x literal.
std::string InlineHtml(const std::string& s) {
  std::string out, text, url;
  std::size_t end = 0;
  bool code = false, bold = false;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const char c = s[k];
    if (c == '\\' && k + 1 < s.size()) {
      out += EscapeHtml(std::string(1, s[++k]));
    } else if (!code && c == '[' && ParseLink(s, k, &text, &url, &end)) {
      out += "<a href=\"" + EscapeHtml(url) + "\">" + InlineHtml(text) + "</a>";
      k = end;
    } else if (!code && (c == '_' || c == '^') && k + 1 < s.size() && s[k + 1] == '{' &&
               s.find('}', k + 2) != std::string::npos) {
      // λ_{d+2} and μ^{−β̄}: subscripts and superscripts (one level).
      const std::size_t close = s.find('}', k + 2);
      const char* tag = c == '_' ? "sub" : "sup";
      out += std::string("<") + tag + ">" + InlineHtml(s.substr(k + 2, close - k - 2)) + "</" + tag + ">";
      k = close;
    } else if (c == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else if (!code && c == '*' && k + 1 < s.size() && s[k + 1] == '*') {
      out += bold ? "</strong>" : "<strong>";
      bold = !bold;
      ++k;
    } else {
      out += EscapeHtml(std::string(1, c));
    }
  }
  if (code) out += "</code>";
  if (bold) out += "</strong>";
  return out;
}

// Inline markup to plain text (HTML <title>, alt text): markers dropped.
std::string InlinePlain(const std::string& s) {  // NOLINT(misc-no-recursion)
  std::string out;
  for (std::size_t k = 0; k < s.size(); ++k) {
    std::string text, url;
    std::size_t end = 0;
    if (s[k] == '\\' && k + 1 < s.size()) {
      out += s[++k];
    } else if (s[k] == '[' && ParseLink(s, k, &text, &url, &end)) {
      out += InlinePlain(text);
      k = end;
    } else if (s[k] == '`' || (s[k] == '*' && k + 1 < s.size() && s[k + 1] == '*')) {
      if (s[k] == '*') ++k;
    } else {
      out += s[k];
    }
  }
  return out;
}

// Inline markup to Markdown: `code` and **bold** kept, \x kept (a Markdown
// escape), lone characters Markdown would read as markup escaped.
std::string InlineMd(const std::string& s) {
  std::string out, text, url;
  std::size_t end = 0;
  bool code = false;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const char c = s[k];
    if (c == '\\' && k + 1 < s.size()) {
      if (!code) out += c;  // inside a code span a backslash would show
      out += s[++k];
    } else if (!code && c == '[' && ParseLink(s, k, &text, &url, &end)) {
      out += "[" + InlineMd(text) + "](" + url + ")";
      k = end;
    } else if (c == '`') {
      out += c;
      code = !code;
    } else if (c == '|') {
      out += "\\|";  // GitHub tables split on '|' even inside code
    } else if (code) {
      out += c;
    } else if (c == '*' && k + 1 < s.size() && s[k + 1] == '*') {
      out += "**";
      ++k;
    } else if (c == '*' || c == '_' || (c == ']' && k + 1 < s.size() && s[k + 1] == '(') ||
               (c == '<' && k + 1 < s.size() &&
                (std::isalpha(static_cast<unsigned char>(s[k + 1])) || s[k + 1] == '/' || s[k + 1] == '!' ||
                 s[k + 1] == '?'))) {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

const char* kCss =
    R"(body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;max-width:1100px;margin:1.5em auto;padding:0 1em;color:#222;line-height:1.45}
.verdict{font-size:1.35em;font-weight:bold;padding:.6em .8em;border-radius:6px;margin:0 0 .6em 0}
.verdict.verified{background:#e3f4e1;border:2px solid #2e7d32;color:#1b5e20}
.verdict.refuted{background:#fde7e7;border:2px solid #c62828;color:#8e0000}
.verdict.inconclusive{background:#fff4e0;border:2px solid #ef6c00;color:#8a3d00}
h1{font-size:1.5em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.92em}th,td{border:1px solid #bbb;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#f0f0f0}code,pre{font-family:"DejaVu Sans Mono",monospace;font-size:.9em}pre{background:#f6f6f6;padding:.6em;overflow-x:auto;white-space:pre-wrap}
figure{margin:1em 0;border:1px solid #ddd;padding:.5em}figure img{max-width:100%;height:auto;display:block}figcaption{font-size:.92em;color:#333}
nav ol{columns:2}
)";

// Each row as `open`, cell(c) for each cell, `close` (Markdown and HTML tables).
template <typename Cell>
void WriteRows(std::ostream& o, const std::vector<std::vector<std::string>>& rows, const char* open, const char* close,
               Cell cell) {
  for (const auto& row : rows) {
    o << open;
    for (const auto& c : row) o << cell(c);
    o << close;
  }
}

}  // namespace

namespace {

/// A block of `kind` whose `field` holds `value`.
template <typename T>
Block MakeBlock(Block::Kind kind, T Block::*field, T value) {
  Block b;
  b.kind = kind;
  b.*field = std::move(value);
  return b;
}

}  // namespace

Block Block::Paragraph(std::string text) { return MakeBlock(Kind::kParagraph, &Block::text, std::move(text)); }
Block Block::List(std::vector<std::string> items) { return MakeBlock(Kind::kList, &Block::items, std::move(items)); }
Block Block::Tab(Table table) { return MakeBlock(Kind::kTable, &Block::table, std::move(table)); }
Block Block::Figure(FigureRef figure) { return MakeBlock(Kind::kFigure, &Block::figure, std::move(figure)); }
Block Block::Code(std::string text) { return MakeBlock(Kind::kCode, &Block::text, std::move(text)); }
Block Block::Animation(FigureRef figure) { return MakeBlock(Kind::kAnimation, &Block::figure, std::move(figure)); }

std::string Literal(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\\' || c == '`' || c == '*' || c == '_' || c == '[' || c == ']' || c == '<' || c == '>' || c == '#' ||
        c == '|')
      out += '\\';
    out += c;
  }
  return out;
}

std::string ToMarkdown(const Document& doc) {
  std::ostringstream o;
  o << "# " << InlineMd(doc.verdict) << "\n\n";
  o << "**" << InlineMd(doc.title) << "**\n\n";
  int k = 0;
  for (const Section& s : doc.sections) {
    o << "## " << ++k << ". " << InlineMd(s.title) << "\n\n";
    for (const Block& b : s.blocks) {
      switch (b.kind) {
        case Block::Kind::kParagraph: o << InlineMd(b.text) << "\n\n"; break;
        case Block::Kind::kList:
          for (const auto& item : b.items) o << "- " << InlineMd(item) << "\n";
          o << "\n";
          break;
        case Block::Kind::kTable: {
          auto md = [](const std::string& c) { return " " + InlineMd(c) + " |"; };
          WriteRows(o, {b.table.header}, "|", "\n", md);
          WriteRows(o, {std::vector<std::string>(b.table.header.size(), "---")}, "|", "\n", md);
          WriteRows(o, b.table.rows, "|", "\n", md);
          o << "\n";
          break;
        }
        case Block::Kind::kFigure: {
          const FigureRef& f = b.figure;
          o << "![" << InlineMd(InlinePlain(f.title)) << "](" << f.stem << ".png)\n\n";
          o << "*Figure `" << f.stem << "`" << (f.paper.empty() ? "" : " (paper: " + InlineMd(f.paper) + ")") << ": "
            << InlineMd(f.title) << ".* " << InlineMd(f.caption) << " [SVG](" << f.stem << ".svg)\n\n";
          break;
        }
        case Block::Kind::kAnimation:
          o << "*Animation [`" << b.figure.stem << ".svg`](" << b.figure.stem << ".svg): " << InlineMd(b.figure.title)
            << ".* " << InlineMd(b.figure.caption) << "\n\n";
          break;
        case Block::Kind::kCode:
          o << "```\n" << b.text << (b.text.empty() || b.text.back() == '\n' ? "" : "\n") << "```\n\n";
          break;
      }
    }
  }
  return o.str();
}

std::string ToHtml(const Document& doc) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>" << EscapeHtml(InlinePlain(doc.verdict)) << "</title>\n<style>\n"
    << kCss << "</style>\n</head>\n<body>\n";
  o << "<p class=\"verdict " << EscapeHtml(doc.verdict_class) << "\" id=\"verdict\">" << InlineHtml(doc.verdict)
    << "</p>\n";
  o << "<h1>" << InlineHtml(doc.title) << "</h1>\n";
  o << "<nav><ol>\n";
  for (const Section& s : doc.sections)
    o << "<li><a href=\"#" << EscapeHtml(s.id) << "\">" << InlineHtml(s.title) << "</a></li>\n";
  o << "</ol></nav>\n";
  int k = 0;
  for (const Section& s : doc.sections) {
    o << "<section id=\"" << EscapeHtml(s.id) << "\">\n<h2>" << ++k << ". " << InlineHtml(s.title) << "</h2>\n";
    for (const Block& b : s.blocks) {
      switch (b.kind) {
        case Block::Kind::kParagraph: o << "<p>" << InlineHtml(b.text) << "</p>\n"; break;
        case Block::Kind::kList:
          o << "<ul>\n";
          for (const auto& item : b.items) o << "<li>" << InlineHtml(item) << "</li>\n";
          o << "</ul>\n";
          break;
        case Block::Kind::kTable:
          o << "<table>\n";
          WriteRows(o, {b.table.header}, "<tr>", "</tr>\n",
                    [](const std::string& c) { return "<th>" + InlineHtml(c) + "</th>"; });
          WriteRows(o, b.table.rows, "<tr>", "</tr>\n",
                    [](const std::string& c) { return "<td>" + InlineHtml(c) + "</td>"; });
          o << "</table>\n";
          break;
        case Block::Kind::kFigure: {
          const FigureRef& f = b.figure;
          o << "<figure id=\"fig-" << EscapeHtml(f.stem) << "\">\n<a href=\"" << EscapeHtml(f.stem)
            << ".svg\"><img src=\"" << EscapeHtml(f.stem) << ".png\" alt=\"" << EscapeHtml(InlinePlain(f.title))
            << "\"></a>\n<figcaption><strong>" << InlineHtml(f.title) << "</strong>"
            << (f.paper.empty() ? "" : " (paper: " + EscapeHtml(f.paper) + ")") << ". " << InlineHtml(f.caption)
            << " <a href=\"" << EscapeHtml(f.stem) << ".svg\">SVG</a></figcaption>\n</figure>\n";
          break;
        }
        case Block::Kind::kAnimation: {
          const FigureRef& f = b.figure;
          o << "<figure id=\"fig-" << EscapeHtml(f.stem) << "\">\n<object data=\"" << EscapeHtml(f.stem)
            << ".svg\" type=\"image/svg+xml\" width=\"480\" height=\"360\">" << EscapeHtml(InlinePlain(f.title))
            << "</object>\n<figcaption><strong>" << InlineHtml(f.title) << "</strong>. " << InlineHtml(f.caption)
            << "</figcaption>\n</figure>\n";
          break;
        }
        case Block::Kind::kCode: o << "<pre>" << EscapeHtml(b.text) << "</pre>\n"; break;
      }
    }
    o << "</section>\n";
  }
  o << "</body>\n</html>\n";
  return o.str();
}

}  // namespace bearing_cert
