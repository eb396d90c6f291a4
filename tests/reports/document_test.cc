// Tests of reports/document.h: the verdict is the first line of both renderings,
// sections keep their order, and text from outside cannot inject markup.
#include "reports/document.h"

#include <string>

#include <catch2/catch.hpp>

using bearing_cert::Block;
using bearing_cert::Document;
using bearing_cert::Literal;
using bearing_cert::Section;
using bearing_cert::Table;
using bearing_cert::ToHtml;
using bearing_cert::ToMarkdown;
using Catch::Matchers::Contains;

namespace {

Document Sample(const std::string& outside) {
  Document d;
  d.verdict = "FAILS: something for " + Literal(outside);
  d.verdict_class = "refuted";
  d.title = "Report on " + Literal(outside);
  Section a{"first", "First", {Block::Paragraph("λ_{d+2} and μ^{−β} with `code_x` and **bold**")}};
  Section b{"second", "Second", {Block::Tab(Table{{"a", "b"}, {{"x | y", Literal(outside)}}})}};
  Section c{"third",
            "Third",
            {Block::Figure({"fig", "A figure", "Fig. 1", "caption"}), Block::List({"[link](other.html#x)"}),
             Block::Code("a < b\n")}};
  d.sections = {a, b, c};
  return d;
}

}  // namespace

TEST_CASE("Markdown: the verdict is the first line, sections in order", "[reports][document]") {
  const std::string md = ToMarkdown(Sample("plain"));
  CHECK(md.rfind("# FAILS: something for plain\n", 0) == 0);
  const auto p1 = md.find("## 1. First"), p2 = md.find("## 2. Second"), p3 = md.find("## 3. Third");
  REQUIRE(p1 != std::string::npos);
  REQUIRE(p2 != std::string::npos);
  REQUIRE(p3 != std::string::npos);
  CHECK(p1 < p2);
  CHECK(p2 < p3);
  CHECK_THAT(md, Contains("![A figure](fig.png)"));
  CHECK_THAT(md, Contains("[SVG](fig.svg)"));
  CHECK_THAT(md, Contains("| x \\| y |"));  // a '|' in a cell cannot split the table
  CHECK_THAT(md, Contains("[link](other.html#x)"));
  CHECK_THAT(md, Contains("`code_x`"));  // code spans are not escaped
}

TEST_CASE("HTML: verdict first in the body, escaped outside text, figures beside the page", "[reports][document]") {
  const std::string html = ToHtml(Sample("<script>alert(1)</script> *x*"));
  const auto body = html.find("<body>");
  REQUIRE(body != std::string::npos);
  const auto first = html.find('<', body + 6);
  CHECK(html.compare(first, 26, "<p class=\"verdict refuted\"") == 0);
  CHECK(html.find("<script>") == std::string::npos);
  CHECK_THAT(html, Contains("&lt;script&gt;"));
  CHECK_THAT(html, Contains("λ<sub>d+2</sub>"));
  CHECK_THAT(html, Contains("μ<sup>−β</sup>"));
  CHECK_THAT(html, Contains("<code>code_x</code>"));
  CHECK_THAT(html, Contains("<strong>bold</strong>"));
  CHECK_THAT(html, Contains("<img src=\"fig.png\""));
  CHECK_THAT(html, Contains("<a href=\"fig.svg\">"));
  CHECK_THAT(html, Contains("<a href=\"other.html#x\">link</a>"));
  CHECK_THAT(html, Contains("<pre>a &lt; b\n</pre>"));
  // Self-contained: no scripts, no external resources.
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
}

TEST_CASE("Literal text stays literal in both renderings", "[reports][document]") {
  const std::string s = "a*b_c [d](e) `f` \\g";
  Document d;
  d.verdict = Literal(s);
  d.title = "t";
  const std::string html = ToHtml(d);
  CHECK_THAT(html, Contains("a*b_c [d](e) `f` \\g"));
  const std::string md = ToMarkdown(d);
  CHECK(md.rfind("# a\\*b\\_c \\[d\\](e) \\`f\\` \\\\g\n", 0) == 0);
}
