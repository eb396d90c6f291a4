// Tests of reports/report.h and reports/reproduce.h on the bundled formations:
// the order of the sections, the verdict in the first line, every figure
// present as PNG and SVG, certificate.json equal to `certify --json`, and the
// refusals (existing directory, missing gnuplot) that leave nothing behind.
#include "reports/report.h"

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "lib/errors.h"
#include "analysis/json_contract.h"
#include "lib/formation_io.h"
#include "lib/sha256.h"
#include "reports/render.h"
#include "reports/reproduce.h"
#include "reports/versions.h"

#ifndef BC_SOURCE_DIR
#define BC_SOURCE_DIR "."
#endif

namespace fs = std::filesystem;
using namespace bearing_cert;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using nlohmann::json;

namespace {

std::string Example(const std::string& name) { return std::string(BC_SOURCE_DIR) + "/examples/" + name + ".json"; }

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

// A fresh directory under the system temporary directory, removed at scope exit.
struct TempDir {
  std::string path;
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "bc_report_test.XXXXXX").string();
    REQUIRE(mkdtemp(templ.data()) != nullptr);
    path = templ;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

ReportOptions Options(const std::string& name) {
  ReportOptions o;
  o.input_path = Example(name);
  o.input_sha256 = Sha256File(o.input_path);
  o.pdf.enabled = false;  // report.pdf is tested in render_in_chromium.sh (Chromium is slow to start)
  return o;
}

// What the `certify --json` subcommand prints for the file (apps/bearing_cert.cc):
// the certify object in the envelope of the output contract.
json CertifyObject(const std::string& path) {
  const Formation f = LoadFormation(path);
  const SpectrumResult s = ComputeSpectrum(f);
  const DesignResult d = ComputeDesign(f, s);
  const CertifyResult c = Certify(f, s);
  json j = CertifyJson(f, s, d, c);
  contract::Stamp(j, "certify", ToolVersion(), Sha256File(path));
  return j;
}

// Wall-clock durations live under timing only: the one key two runs may differ in.
json WithoutTimes(json j) {
  CHECK(j.contains("timing"));
  return contract::WithoutTiming(j);
}

bool IsPng(const std::string& bytes, int* width, int* height) {
  static const std::string sig("\x89PNG\r\n\x1a\n", 8);
  static const std::string iend("IEND\xae\x42\x60\x82", 8);  // the last chunk: a whole file
  if (bytes.size() < 45 || bytes.compare(0, 8, sig) != 0 || bytes.compare(12, 4, "IHDR") != 0 ||
      bytes.compare(bytes.size() - 8, 8, iend) != 0)
    return false;
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) | (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) | static_cast<unsigned char>(bytes[at + 3]);
  };
  *width = be32(16);
  *height = be32(20);
  return true;
}

// Every bundled formation, with the verdict its report must open with: the
// paper's cube is verified, the six robots and the box fail a hypothesis;
// formations bundled later are checked for consistency with their exit status.
std::map<std::string, std::string> BundledFormations() {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(std::string(BC_SOURCE_DIR) + "/examples"))
    if (e.path().extension() == ".json" && e.path().stem().extension() != ".profile")  // not robot profiles
      out[e.path().stem().string()] = "";
  out["cube"] = "VERIFIED";
  out["six_robots"] = "FAILS";
  out["box_not_rigid"] = "FAILS";
  return out;
}

// "[lower, upper]" as printed by FormatEnclosure; false when the cell is not one.
bool ParseEnclosure(const std::string& cell, double* lo, double* hi) {
  if (cell.empty() || cell[0] != '[') return false;
  char* end = nullptr;
  *lo = std::strtod(cell.c_str() + 1, &end);
  if (end == nullptr || *end != ',') return false;
  const char* second = end + 1;
  *hi = std::strtod(second, &end);
  return end != second && *end == ']';
}

// A figure's data file by name (empty when absent).
std::string FigureData(const std::vector<FigureSpec>& figures, const std::string& stem, const std::string& file) {
  for (const FigureSpec& f : figures)
    if (f.plot.stem == stem)
      for (const auto& [name, text] : f.plot.data)
        if (name == file) return text;
  return "";
}

// The rows of whitespace-separated numbers of a data file.
std::vector<std::vector<double>> Rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::istringstream l(line);
    std::vector<double> row;
    for (double x; l >> x;) row.push_back(x);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

std::string FirstWordFor(int exit_code) {
  return exit_code == 0 ? "VERIFIED" : (exit_code == 1 ? "FAILS" : "NOT CERTIFIED");
}

}  // namespace

TEST_CASE("Report document: verdict first, sections in order, every figure listed", "[reports][report]") {
  for (const auto& [name, expected] : BundledFormations()) {
    SECTION(name) {
      const Formation f = LoadFormation(Example(name));
      const ReportData r = ComputeReport(f, Options(name));
      const std::string first = expected.empty() ? FirstWordFor(r.certificate.ExitCode()) : expected;
      CHECK(first == FirstWordFor(r.certificate.ExitCode()));
      const std::vector<FigureSpec> figures = ReportFigures(r);
      const Document doc = BuildReportDocument(r, figures, "gnuplot (test)");
      CHECK_THAT(doc.verdict, StartsWith(first + ":"));
      CHECK(doc.verdict.find('\n') == std::string::npos);
      std::vector<std::string> ids;
      for (const auto& s : doc.sections) ids.push_back(s.id);
      CHECK(ids == ReportSectionIds());
      // Every figure, once, in the order of FigureStems().
      std::vector<std::string> shown;
      for (const auto& s : doc.sections)
        for (const auto& b : s.blocks)
          if (b.kind == Block::Kind::kFigure) shown.push_back(b.figure.stem);
      CHECK(shown == FigureStems());
      // The hypotheses table has a row for rigidity and for every condition of the theorem.
      const Section& hyp = doc.sections[2];
      const Table* table = nullptr;
      for (const auto& b : hyp.blocks)
        if (b.kind == Block::Kind::kTable && !table) table = &b.table;  // the first: hypotheses; then the claims
      REQUIRE(table != nullptr);
      CHECK(table->rows.size() == r.certificate.conditions.size() + (r.certificate.theorem == "4" ? 2 : 1));
      // Then the claims, one row each, with the certificate's own verdict.
      const Table* claims = nullptr;
      for (const auto& b : hyp.blocks)
        if (b.kind == Block::Kind::kTable && &b.table != table) claims = &b.table;
      REQUIRE(claims != nullptr);
      REQUIRE(claims->rows.size() == r.certificate.claims.size());
      for (size_t k = 0; k < claims->rows.size(); ++k)
        CHECK_THAT(claims->rows[k][1], Contains(ToString(r.certificate.claims[k].verdict)));
      // A failing formation names a refuted hypothesis in its first line.
      if (first == "FAILS") CHECK_THAT(doc.verdict, Contains("refuted"));
      if (first == "NOT CERTIFIED") CHECK_THAT(doc.verdict, Contains("inconclusive"));
      // The paper's figure numbers are stated beside the figures.
      const std::string md = ToMarkdown(doc);
      for (const char* fig : {"Fig. 3(a)", "Fig. 3(b), 7(a)", "Fig. 4(a), 7(b)", "Fig. 4(b), 7(c)", "Fig. 3(c)"})
        CHECK_THAT(md, Contains(fig));
      CHECK_THAT(md, Contains("tail exponent"));
    }
  }
}

TEST_CASE("Report directory: files, figures, certificate.json = certify --json", "[reports][report][gnuplot]") {
  for (const auto& [name, expected] : BundledFormations()) {
    SECTION(name) {
      TempDir tmp;
      const std::string out = tmp.path + "/report";
      const Formation f = LoadFormation(Example(name));
      const ReportOutcome r = MakeReport(f, Options(name), out, false);
      const std::string first = expected.empty() ? FirstWordFor(r.exit_code) : expected;
      CHECK(FirstWordFor(r.exit_code) == first);
      CHECK_THAT(r.verdict, StartsWith(first + ":"));
      for (const char* file : {"report.html", "report.md", "certificate.json", "simulation.json", "trajectory.csv"})
        CHECK(fs::is_regular_file(out + "/" + file));
      for (const std::string& stem : FigureStems()) {
        INFO(stem);
        int w = 0, h = 0;
        CHECK(IsPng(Slurp(out + "/" + stem + ".png"), &w, &h));
        CHECK(w == GnuplotOptions{}.width);
        CHECK(h == GnuplotOptions{}.height);
        const std::string svg = Slurp(out + "/" + stem + ".svg");
        CHECK_THAT(svg, Contains("<svg"));
        CHECK_THAT(svg, Contains("</svg>"));
        CHECK(fs::is_regular_file(out + "/gnuplot/" + stem + ".gp"));
        // The print versions: PDF and LaTeX (with its graphics) at both column widths.
        for (const std::string& print : PrintOutputs(stem)) {
          INFO(print);
          const std::string bytes = Slurp(out + "/" + print);
          const bool tex = print.size() > 4 && print.compare(print.size() - 4, 4, ".tex") == 0;
          CHECK_THAT(bytes, StartsWith(tex ? "% GNUPLOT: LaTeX picture" : "%PDF-"));
          if (tex) CHECK_THAT(bytes, Contains("\\begin{picture}"));
        }
      }
      // report.md: the verdict is its first line.
      const std::string md = Slurp(out + "/report.md");
      CHECK(md.substr(0, md.find('\n')).rfind("# " + first + ":", 0) == 0);
      // report.html: the verdict first, the sections in order, every <img> beside it.
      const std::string html = Slurp(out + "/report.html");
      const auto body = html.find("<body>");
      REQUIRE(body != std::string::npos);
      CHECK(html.compare(html.find('<', body + 6), 17, "<p class=\"verdict") == 0);
      std::size_t at = 0;
      for (const std::string& id : ReportSectionIds()) {
        const auto pos = html.find("<section id=\"" + id + "\">");
        CHECK(pos != std::string::npos);
        CHECK(pos > at);
        at = pos;
      }
      int images = 0;
      for (std::size_t p = html.find("<img src=\""); p != std::string::npos; p = html.find("<img src=\"", p + 1)) {
        const std::string src = html.substr(p + 10, html.find('"', p + 10) - p - 10);
        CHECK(fs::is_regular_file(out + "/" + src));
        ++images;
      }
      CHECK(images == static_cast<int>(FigureStems().size()));
      // certificate.json is the certify --json object without its timing.
      const json cert = json::parse(Slurp(out + "/certificate.json"));
      CHECK(!cert.contains("timing"));
      CHECK(cert == WithoutTimes(CertifyObject(Example(name))));
      CHECK(cert.at("input_sha256") == Sha256File(Example(name)));
      const json sim = json::parse(Slurp(out + "/simulation.json"));
      CHECK(sim.at("command") == "simulate");
      CHECK(!sim.contains("timing"));
    }
  }
}

TEST_CASE("Report refusals leave nothing behind", "[reports][report][gnuplot]") {
  TempDir tmp;
  const std::string out = tmp.path + "/r";
  const Formation f = LoadFormation(Example("cube"));
  SECTION("a missing gnuplot fails before any work, with a clear error") {
    ReportOptions o = Options("cube");
    o.gnuplot.executable = tmp.path + "/no-such-gnuplot";
    CHECK_THROWS_AS(MakeReport(f, o, out, false), ToolMissing);
    CHECK_THROWS_WITH(MakeReport(f, o, out, false), Contains("gnuplot not found") && Contains("gnuplot-nox"));
    CHECK_FALSE(fs::exists(out));
    CHECK(fs::is_empty(tmp.path));
  }
  SECTION("an existing directory needs --force") {
    fs::create_directory(out);
    std::ofstream(out + "/keep.txt") << "keep";
    CHECK_THROWS_WITH(MakeReport(f, Options("cube"), out, false), Contains("--force"));
    CHECK_THROWS_WITH(MakeReport(f, Options("cube"), out, true), Contains("not written by bearing-cert"));
    CHECK(fs::exists(out + "/keep.txt"));
    std::ofstream(out + "/.bearing-cert-output") << "bearing-cert report\n";
    MakeReport(f, Options("cube"), out, true);
    CHECK_FALSE(fs::exists(out + "/keep.txt"));
    CHECK(fs::exists(out + "/report.html"));
  }
  SECTION("missing gains or initial positions are input errors") {
    Formation g = f;
    g.initial.reset();
    CHECK_THROWS_AS(MakeReport(g, Options("cube"), out, false), InputError);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("Reproduce: both examples, the comparison page states each claim", "[reports][reproduce][gnuplot]") {
  TempDir tmp;
  const std::string out = tmp.path + "/repro";
  ReproduceOptions o;
  o.examples_dir = std::string(BC_SOURCE_DIR) + "/examples";
  const ReproduceOutcome r = Reproduce(o, out, false);
  CHECK(r.seconds < 60);
  for (const char* f : {"reproduce.html", "reproduce.md", "reproduce.json", "cube/report.html", "cube/certificate.json",
                        "six_robots/report.html", "six_robots/certificate.json"})
    CHECK(fs::is_regular_file(out + "/" + f));
  const std::string md = Slurp(out + "/reproduce.md");
  CHECK_THAT(md, StartsWith("# Reproduction of the paper"));
  // The paper's claims (convergence at 4 s and at 35 s, distance above 0.5,
  // bounded smooth input), each with a measured figure beside it.
  for (const char* claim :
       {"achieved at 4 s", "achieved at 35 s", "larger than 0.5", "bounded and smooth", "inputs are bounded"})
    CHECK_THAT(md, Contains(claim));
  REQUIRE(r.claims.size() >= 6);
  for (const auto& c : r.claims) {
    INFO(c.claim);
    CHECK_FALSE(c.measured.empty());
    CHECK((c.agreement == "agrees" || c.agreement == "**differs**"));
  }
  // §V: the toolkit reproduces the paper; §VI with the paper's gains: (20) fails.
  CHECK(r.claims[0].agreement == "agrees");
  CHECK_THAT(md, Contains("`gain_9` | met (verified)"));
  CHECK_THAT(md, Contains("`gain_20` | **not met** (refuted)"));
  // The reports' certificates are the certify objects.
  CHECK(json::parse(Slurp(out + "/cube/certificate.json")) == WithoutTimes(CertifyObject(Example("cube"))));
  CHECK_THROWS_WITH(Reproduce(o, out, false), Contains("--force"));
  ReproduceOptions bad = o;
  bad.examples_dir = tmp.path + "/nowhere";
  CHECK_THROWS_WITH(Reproduce(bad, tmp.path + "/other", false), Contains("--examples"));
}

TEST_CASE("Report text: the integrator the run used, no wall-clock time, a rerunnable command",
          "[reports][report][gnuplot]") {
  TempDir tmp;
  const Formation f = LoadFormation(Example("cube"));
  SECTION("two runs on the same input write byte-identical report.md and report.html") {
    MakeReport(f, Options("cube"), tmp.path + "/a", false);
    MakeReport(f, Options("cube"), tmp.path + "/b", false);
    const std::string md = Slurp(tmp.path + "/a/report.md");
    CHECK(md == Slurp(tmp.path + "/b/report.md"));
    CHECK(Slurp(tmp.path + "/a/report.html") == Slurp(tmp.path + "/b/report.html"));
    CHECK_THAT(md, !Contains("Decided in"));
    CHECK_THAT(md, !Contains(" ms)"));
    // "How to reproduce" replaces the existing directory when rerun.
    CHECK_THAT(md, Contains("bearing-cert report " + Example("cube") + " --out DIR --force\n"));
    CHECK_THAT(md, !Contains("report.pdf"));  // disabled here
  }
  SECTION("the default run: the sentence names the pair and the coordinates it used") {
    const ReportData r = ComputeReport(f, Options("cube"));
    REQUIRE(r.simulation.method == "Fehlberg 7(8)");
    REQUIRE(r.simulation.coordinates == "polar");
    const std::string md = ToMarkdown(BuildReportDocument(r, ReportFigures(r), "gnuplot (test)"));
    CHECK_THAT(md, Contains("a controlled Fehlberg 7(8) step in polar coordinates"));
    CHECK_THAT(md, !Contains("Dormand"));
    CHECK_THAT(md, !Contains("on the deviation"));
  }
  SECTION("another pair and coordinates: the sentence follows them") {
    ReportOptions o = Options("cube");
    o.simulate.method = analysis::SimulateOptions::Method::kDopri5;
    o.simulate.coordinates = analysis::SimulateOptions::Coordinates::kDeviation;
    o.simulate.rtol = 1e-9;
    const ReportData r = ComputeReport(f, o);
    const std::string md = ToMarkdown(BuildReportDocument(r, ReportFigures(r), "gnuplot (test)"));
    CHECK_THAT(
        md,
        Contains(
            "a controlled Dormand–Prince 5(4) step on the deviation δ (relative tolerance 1e-09; docs/theory.md §5)"));
    CHECK_THAT(md, !Contains("Fehlberg"));
    CHECK_THAT(md, !Contains("polar"));
  }
}

// The "Trajectory certificate" section and its two tube figures: the claims with
// the certificate's own verdicts, every printed estimate inside its printed
// enclosure, the bands' data well formed and enclosing the simulation's curve.
TEST_CASE("Report: the trajectory certificate's section and the tube figures", "[reports][report][trajectory]") {
  for (const char* name : {"six_robots", "cube"}) {
    SECTION(name) {
      const Formation f = LoadFormation(Example(name));
      const ReportData r = ComputeReport(f, Options(name));
      const TrajectoryCertificate& t = r.trajectory;
      const std::vector<FigureSpec> figures = ReportFigures(r);
      const Document doc = BuildReportDocument(r, figures, "gnuplot (test)");
      const Section* section = nullptr;
      for (const Section& s : doc.sections)
        if (s.id == "trajectory") section = &s;
      REQUIRE(section != nullptr);
      std::vector<const Table*> tables;
      std::vector<std::string> shown;
      for (const Block& b : section->blocks) {
        if (b.kind == Block::Kind::kTable) tables.push_back(&b.table);
        if (b.kind == Block::Kind::kFigure) shown.push_back(b.figure.stem);
      }
      CHECK(shown == std::vector<std::string>{"tube_error", "tube_min_distance"});
      // The four claims, each with the certificate's verdict.
      REQUIRE(tables.size() >= 2);
      const Table& claims = *tables[0];
      REQUIRE(t.claims.size() == 4);
      REQUIRE(claims.rows.size() == t.claims.size());
      for (std::size_t k = 0; k < t.claims.size(); ++k) {
        CHECK_THAT(claims.rows[k][0], Contains(t.claims[k].name));
        CHECK_THAT(claims.rows[k][1], Contains(ToString(t.claims[k].verdict)));
      }
      // Certified values: the printed estimate lies inside the printed enclosure.
      const Table& values = *tables[1];
      int enclosed = 0;
      for (const auto& row : values.rows) {
        INFO(row[0] + " | " + row[1] + " | " + row[2]);
        double lo = 0, hi = 0;
        if (!ParseEnclosure(row[1], &lo, &hi)) {
          CHECK(row[1] == "not certified");
          continue;
        }
        ++enclosed;
        CHECK(lo <= hi);
        const double estimate = std::strtod(row[2].c_str(), nullptr);
        CHECK(lo <= estimate);
        CHECK(estimate <= hi);
      }
      // The minimum distance: the simulation's minimum over its samples is an
      // upper bound of the true minimum, so never below the certified lower end
      // (up to the integration's relative tolerance).
      if (t.min_distance.certified) CHECK(r.simulation.min_distance >= t.min_distance.range.lower() * (1 - 1e-6));
      // The other tables' enclosures (the basin under (3)) are well formed.
      for (std::size_t k = 2; k < tables.size(); ++k)
        for (const auto& row : tables[k]->rows) {
          double lo = 0, hi = 0;
          if (ParseEnclosure(row[1], &lo, &hi)) CHECK(lo <= hi);
        }
      // The done-when: the six robots' collision claim verified, with a
      // certified minimum distance and ‖δ(t0+T)‖; the cube's tube enters the basin.
      if (std::string(name) == "six_robots") {
        CHECK(t.Find("collision_avoided")->verdict == Verdict::kVerified);
        CHECK(t.min_distance.certified);
        CHECK(t.delta_at_T.certified);
        CHECK(enclosed >= 2);
      } else {
        CHECK(t.basin.entered);
      }
      // The figures: bands with lo <= hi over steps in s order, and every sample
      // of the simulation's curve inside the band of its step (relative slack
      // 1e-6 for the integration error of the estimate).
      REQUIRE_FALSE(t.samples.empty());
      for (const char* stem : {"tube_error", "tube_min_distance"}) {
        INFO(stem);
        const auto band = Rows(FigureData(figures, stem, std::string(stem) + "_band.dat"));
        const auto sim = Rows(FigureData(figures, stem, std::string(stem) + "_simulation.dat"));
        REQUIRE(!band.empty());
        REQUIRE(!sim.empty());
        CHECK(band.size() % 2 == 0);
        double floor = INFINITY;
        for (const auto& b : band) {
          REQUIRE(b.size() == 3);
          CHECK(b[1] <= b[2]);
          floor = std::min(floor, b[1]);
        }
        for (std::size_t k = 1; k < band.size(); ++k) CHECK(band[k - 1][0] <= band[k][0]);
        for (const auto& p : sim) {
          REQUIRE(p.size() == 2);
          bool inside = false;
          for (std::size_t k = 0; k + 1 < band.size() && !inside; k += 2) {
            if (p[0] < band[k][0] || p[0] > band[k + 1][0]) continue;
            // On the log axis of ‖δ‖ a lower end at the axis floor stands for 0.
            const bool at_floor = std::string(stem) == "tube_error" && band[k][1] == floor;
            inside = p[1] <= band[k][2] * (1 + 1e-6) && (at_floor || p[1] >= band[k][1] * (1 - 1e-6));
          }
          INFO("simulation at s = " << p[0] << ": " << p[1]);
          CHECK(inside);
        }
      }
      // And the figures of the whole report, in order, each once.
      std::vector<std::string> all;
      for (const Section& s : doc.sections)
        for (const Block& b : s.blocks)
          if (b.kind == Block::Kind::kFigure) all.push_back(b.figure.stem);
      CHECK(all == FigureStems());
    }
  }
}
