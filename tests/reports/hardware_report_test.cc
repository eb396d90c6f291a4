// The hardware section of the certification report (`report FILE --profile
// PROFILE`): the section with its verdict, profile, gains, requirements,
// validation and figure; hardware.json equal to what `hardware --json` prints;
// the report without a profile unchanged; a bad profile refused before
// anything is written.
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "analysis/hardware.h"
#include "analysis/json_contract.h"
#include "lib/errors.h"
#include "lib/formation_io.h"
#include "lib/problem.h"
#include "lib/sha256.h"
#include "reports/hardware_render.h"
#include "reports/report.h"
#include "reports/versions.h"

#ifndef BC_SOURCE_DIR
#define BC_SOURCE_DIR "."
#endif

namespace fs = std::filesystem;
using namespace bearing_cert;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

std::string Example(const std::string& name) { return std::string(BC_SOURCE_DIR) + "/examples/" + name; }

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

struct TempDir {
  std::string path;
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "bc_hardware_report_test.XXXXXX").string();
    REQUIRE(mkdtemp(templ.data()) != nullptr);
    path = templ;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

constexpr int kRuns = 4;  // a small validation keeps the tests fast

ReportOptions Options(const std::string& formation, const std::string& profile) {
  ReportOptions o;
  o.input_path = Example(formation);
  o.input_sha256 = Sha256File(o.input_path);
  o.profile_path = profile.empty() ? "" : Example(profile);
  o.hardware_validation.runs = kRuns;
  o.hardware_validation.threads = 2;
  o.hardware_trajectory = false;  // the tube of this case costs seconds; the route is tested in hardware_render_test
  o.pdf.enabled = false;          // report.pdf is tested in render_in_chromium.sh
  return o;
}

// What `bearing-cert hardware FORMATION --profile PROFILE --runs 4 --json` prints
// (apps/hardware_command.cc): HardwareJson in the envelope.
json HardwareObject(const std::string& formation, const std::string& profile) {
  const Problem p = ResolveProblem(LoadSource(Example(formation)), {}, Needs::kTarget);
  const ProfileSource ps = LoadRobotProfile(Example(profile));
  analysis::HardwareOptions o;
  o.validation.runs = kRuns;
  o.validation.threads = 3;  // results do not depend on it
  o.trajectory = false;      // as Options below
  const analysis::HardwareResult r = analysis::RunHardware(p, ps.profile, o);
  json j = HardwareJson(p.formation(), ps, r);
  contract::Stamp(j, "hardware", ToolVersion(), p.source.sha256);
  return j;
}

const Section* FindSection(const Document& doc, const std::string& id) {
  for (const auto& s : doc.sections)
    if (s.id == id) return &s;
  return nullptr;
}

std::vector<std::string> Ids(const Document& doc) {
  std::vector<std::string> ids;
  for (const auto& s : doc.sections) ids.push_back(s.id);
  return ids;
}

std::vector<std::string> ShownFigures(const Document& doc) {
  std::vector<std::string> shown;
  for (const auto& s : doc.sections)
    for (const auto& b : s.blocks)
      if (b.kind == Block::Kind::kFigure) shown.push_back(b.figure.stem);
  return shown;
}

}  // namespace

TEST_CASE("Hardware section: verdict, profile, gains, requirements, validation, figure", "[reports][hardware_report]") {
  const Formation f = LoadFormation(Example("cube_leaders_near.json"));
  const ReportData r = ComputeReport(f, Options("cube_leaders_near.json", "quadrotor.profile.json"));
  REQUIRE(r.hardware);
  const analysis::HardwareResult& h = r.hardware->result;
  CHECK(h.certificate.verdict == Verdict::kVerified);
  CHECK(h.ExitCode() == 0);
  REQUIRE(h.validation);
  CHECK(h.validation->runs == kRuns);
  const std::vector<FigureSpec> figures = ReportFigures(r);
  const Document doc = BuildReportDocument(r, figures, "gnuplot (test)");
  // The verdict stays certify's (the file's own gains, b = 5, fail (20)).
  CHECK(doc.verdict_class == ToString(r.certificate.conclusion));
  CHECK(Ids(doc) == ReportSectionIds(true));
  CHECK(ShownFigures(doc) == FigureStems(true));
  const Section* hw = FindSection(doc, "hardware");
  REQUIRE(hw != nullptr);
  CHECK(hw->title == "Hardware deployment");
  REQUIRE_FALSE(hw->blocks.empty());
  CHECK_THAT(hw->blocks[0].text, Contains("Hardware verdict: certified (verified)"));
  // The requirements table: one row per requirement, each verified, with its enclosures and margin.
  const Table* req = nullptr;
  for (const auto& b : hw->blocks)
    if (b.kind == Block::Kind::kTable && !b.table.header.empty() && b.table.header[0] == "requirement") req = &b.table;
  REQUIRE(req != nullptr);
  CHECK(req->header ==
        std::vector<std::string>{"requirement", "verdict", "left side", "relation", "right side", "margin", "note"});
  REQUIRE(req->rows.size() == h.certificate.requirements.size());
  for (std::size_t k = 0; k < req->rows.size(); ++k) {
    const HardwareRequirement& q = h.certificate.requirements[k];
    INFO(q.name);
    CHECK_THAT(req->rows[k][0], Contains(q.name));
    CHECK(req->rows[k][1] == "verified");
    CHECK(req->rows[k][3] == q.relation);
  }
  const std::string md = ToMarkdown(doc);
  // The profile's defaults are marked; the gains and the validation labelled.
  CHECK_THAT(md, Contains("default**: 4σ"));
  CHECK_THAT(md, Contains("default**: 1 % of s"));
  CHECK_THAT(md, Contains("Gains chosen by the search, **certified**"));
  CHECK_THAT(md, Contains("measurements of simulated robots, not certificates"));
  CHECK_THAT(md, Contains("peak commanded speed"));
  CHECK_THAT(md, Contains("runs hitting the limit"));
  // How to reproduce names the profile, and the hardware command of hardware.json.
  const Section* rep = FindSection(doc, "reproduce");
  REQUIRE(rep != nullptr);
  bool has_code = false;
  for (const auto& b : rep->blocks)
    if (b.kind == Block::Kind::kCode) {
      has_code = true;
      CHECK_THAT(b.text, Contains("--profile " + Example("quadrotor.profile.json")));
      CHECK_THAT(b.text, Contains("--runs 4"));
      CHECK_THAT(b.text, Contains("bearing-cert hardware " + Example("cube_leaders_near.json")));
    }
  CHECK(has_code);
  // The figure: data from the worst run, the limit and the certified bound as lines.
  const FigureSpec& fig = figures.back();
  CHECK(fig.plot.stem == kHardwareFigureStem);
  REQUIRE_FALSE(fig.plot.data.empty());
  CHECK(fig.plot.data[0].first == "hardware_speed.dat");
  CHECK_THAT(fig.plot.commands, Contains("limit 8 m/s"));
  CHECK_THAT(fig.plot.commands, Contains("certified bound"));
  CHECK_THAT(fig.plot.commands, Contains("set key outside"));
  // Speeds from about 0.02 to the 8 m/s limit: more than two decades, a log axis.
  CHECK_THAT(fig.plot.commands, Contains("set logscale y"));
  CHECK_THAT(fig.caption, Contains("Measurements of simulated robots"));
  // hardware.json is the `hardware --json` object.
  CHECK(r.hardware->json == HardwareObject("cube_leaders_near.json", "quadrotor.profile.json"));
}

TEST_CASE("Hardware section: without a profile the report has none", "[reports][hardware_report]") {
  const Formation f = LoadFormation(Example("cube_leaders_near.json"));
  const ReportData r = ComputeReport(f, Options("cube_leaders_near.json", ""));
  CHECK_FALSE(r.hardware);
  const std::vector<FigureSpec> figures = ReportFigures(r);
  const Document doc = BuildReportDocument(r, figures, "gnuplot (test)");
  CHECK(Ids(doc) == ReportSectionIds());
  CHECK(ShownFigures(doc) == FigureStems());
  const std::string md = ToMarkdown(doc);
  CHECK(md.find("Hardware deployment") == std::string::npos);
  CHECK(md.find("hardware.json") == std::string::npos);
  CHECK(md.find("--profile") == std::string::npos);
}

TEST_CASE("Hardware report directory: the figure and hardware.json", "[reports][hardware_report][gnuplot]") {
  TempDir tmp;
  const std::string out = tmp.path + "/report";
  const Formation f = LoadFormation(Example("cube_leaders_near.json"));
  const ReportOutcome r = MakeReport(f, Options("cube_leaders_near.json", "quadrotor.profile.json"), out, false);
  // The exit status stays certify's for the formation; hardware's is beside it.
  CHECK(r.exit_code == Certify(f, ComputeSpectrum(f)).ExitCode());
  REQUIRE(r.hardware_exit_code);
  CHECK(*r.hardware_exit_code == 0);
  REQUIRE(r.hardware_verdict);
  CHECK(*r.hardware_verdict == "certified (verified)");
  for (const char* file : {"hardware.json", "hardware_speed.png", "hardware_speed.svg", "gnuplot/hardware_speed.gp",
                           "gnuplot/hardware_speed.dat"}) {
    INFO(file);
    CHECK(fs::is_regular_file(out + "/" + file));
  }
  CHECK(std::find(r.files.begin(), r.files.end(), "hardware.json") != r.files.end());
  CHECK(std::find(r.files.begin(), r.files.end(), "hardware_speed.png") != r.files.end());
  CHECK(std::find(r.files.begin(), r.files.end(), "hardware_speed.svg") != r.files.end());
  CHECK_THAT(Slurp(out + "/hardware_speed.svg"), Contains("</svg>"));
  const json hw = json::parse(Slurp(out + "/hardware.json"));
  CHECK(hw == HardwareObject("cube_leaders_near.json", "quadrotor.profile.json"));
  CHECK(hw.at("certified") == "verified");
  // report.html: the hardware section before "How to reproduce", every figure shown.
  const std::string html = Slurp(out + "/report.html");
  std::size_t at = 0;
  for (const std::string& id : ReportSectionIds(true)) {
    INFO(id);
    const auto pos = html.find("<section id=\"" + id + "\">");
    CHECK(pos != std::string::npos);
    CHECK(pos > at);
    at = pos;
  }
  int images = 0;
  for (std::size_t p = html.find("<img src=\""); p != std::string::npos; p = html.find("<img src=\"", p + 1)) ++images;
  CHECK(images == static_cast<int>(FigureStems(true).size()));
  CHECK_THAT(Slurp(out + "/report.md"), Contains("## 8. Hardware deployment"));
}

TEST_CASE("Hardware report: a bad profile is refused before anything is written", "[reports][hardware_report]") {
  TempDir tmp;
  const std::string out = tmp.path + "/r";
  const Formation f = LoadFormation(Example("cube_leaders_near.json"));
  SECTION("a missing profile: the error `hardware` gives") {
    ReportOptions o = Options("cube_leaders_near.json", "");
    o.profile_path = tmp.path + "/no-such.profile.json";
    std::string expected;
    try {
      LoadRobotProfile(o.profile_path);
    } catch (const InputError& e) {
      expected = e.what();
    }
    REQUIRE_FALSE(expected.empty());
    CHECK_THROWS_AS(MakeReport(f, o, out, false), InputError);
    CHECK_THROWS_WITH(MakeReport(f, o, out, false), expected);
    CHECK_THROWS_AS(ComputeReport(f, o), InputError);
    CHECK_FALSE(fs::exists(out));
    CHECK(fs::is_empty(tmp.path));
  }
  SECTION("an invalid profile") {
    const std::string bad = tmp.path + "/bad.profile.json";
    std::ofstream(bad) << R"({"model": "single-integrator", "max_speed": -1, "control_rate": 100,
                               "bearing_noise": 0.002, "latency": 0.01, "T": 60})";
    ReportOptions o = Options("cube_leaders_near.json", "");
    o.profile_path = bad;
    CHECK_THROWS_WITH(MakeReport(f, o, out, false), Contains("max_speed"));
    CHECK_FALSE(fs::exists(out));
  }
  SECTION("a unicycle profile for a formation in 3D") {
    ReportOptions o = Options("cube_leaders_near.json", "mona.profile.json");
    CHECK_THROWS_WITH(MakeReport(f, o, out, false), Contains("needs a planar formation"));
    CHECK_FALSE(fs::exists(out));
    CHECK(fs::is_empty(tmp.path));
  }
  SECTION("bad validation options") {
    ReportOptions o = Options("cube_leaders_near.json", "quadrotor.profile.json");
    o.hardware_validation.runs = 0;
    CHECK_THROWS_WITH(MakeReport(f, o, out, false), Contains("--runs"));
    CHECK_FALSE(fs::exists(out));
    CHECK(fs::is_empty(tmp.path));
  }
}
