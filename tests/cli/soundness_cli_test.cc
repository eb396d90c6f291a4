// Issue 9 at the command line: on every bundled and hostile formation, every
// subcommand's printed values lie inside their printed enclosures (JSON and
// text), nothing prints NaN, nothing exits 4; and the regression cases of the
// defects, as a user meets them.
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <cctype>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Run {
  int status = -1;
  std::string out, err;
};

Run Exec(const std::string& args) {
  const std::string errfile =
      (fs::temp_directory_path() / ("bc_soundness_cli_err_" + std::to_string(getpid()))).string();
  const std::string cmd = std::string(BEARING_CERT_BIN) + " " + args + " 2>" + errfile;
  Run r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf;
  size_t k;
  while ((k = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), k);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  std::ifstream in(errfile);
  std::ostringstream o;
  o << in.rdbuf();
  r.err = o.str();
  fs::remove(errfile);
  return r;
}

std::string Src(const std::string& rel) { return std::string(BC_SOURCE_DIR) + "/" + rel; }

std::vector<std::string> Formations() {
  std::vector<std::string> files;
  for (const char* dir : {"examples", "tests/bad_inputs/hostile"})
    for (const auto& e : fs::directory_iterator(Src(dir)))
      if (e.path().extension() == ".json" && e.path().stem().extension() != ".profile")  // not robot profiles
        files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// Every {"value", "lower", "upper"} object: lower ≤ value ≤ upper.
void CheckJsonValuesEnclosed(const json& x, const std::string& at, std::vector<std::string>* bad) {
  if (x.is_object()) {
    if (x.contains("value") && x.contains("lower") && x.contains("upper") && x["value"].is_number() &&
        x["lower"].is_number() && x["upper"].is_number()) {
      const double v = x["value"], lo = x["lower"], hi = x["upper"];
      if (!(lo <= v && v <= hi)) bad->push_back(at + ": value " + std::to_string(v) + " outside its enclosure");
    }
    for (auto it = x.begin(); it != x.end(); ++it) CheckJsonValuesEnclosed(it.value(), at + "/" + it.key(), bad);
  } else if (x.is_array()) {
    for (size_t i = 0; i < x.size(); ++i) CheckJsonValuesEnclosed(x[i], at + "/" + std::to_string(i), bad);
  }
}

// Text lines "name   VALUE   [certified] [LO, HI]" with one enclosure: LO ≤ VALUE ≤ HI.
// (Plain string scanning: <regex> trips GCC 12's -Wmaybe-uninitialized under ASan.)
int CheckTextValuesEnclosed(const std::string& text, std::vector<std::string>* bad) {
  int checked = 0;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (std::count(line.begin(), line.end(), '[') != 1) continue;
    const size_t open = line.find('['), comma = line.find(", ", open), close = line.find(']', open);
    if (comma == std::string::npos || close == std::string::npos || comma > close) continue;
    std::istringstream before(line.substr(0, open));
    std::vector<std::string> words;
    for (std::string w; before >> w;) words.push_back(w);
    if (!words.empty() && words.back() == "certified") words.pop_back();
    if (words.empty()) continue;
    char* end = nullptr;
    const double v = std::strtod(words.back().c_str(), &end);
    if (end == words.back().c_str() || *end != '\0') continue;  // "=", "n/a", a label: not a value
    const double lo = std::strtod(line.substr(open + 1, comma - open - 1).c_str(), nullptr);
    const double hi = std::strtod(line.substr(comma + 2, close - comma - 2).c_str(), nullptr);
    ++checked;
    if (!(lo <= v && v <= hi)) bad->push_back("text: " + line);
  }
  return checked;
}

// "nan" as a word, any case.
bool PrintsNan(const std::string& s) {
  auto letter = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; };
  for (size_t i = 0; i + 3 <= s.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(s[i])) != 'n' ||
        std::tolower(static_cast<unsigned char>(s[i + 1])) != 'a' ||
        std::tolower(static_cast<unsigned char>(s[i + 2])) != 'n')
      continue;
    if ((i == 0 || !letter(s[i - 1])) && (i + 3 == s.size() || !letter(s[i + 3]))) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("printed values lie in their enclosures, for every subcommand and formation", "[cli][soundness]") {
  for (const std::string& file : Formations()) {
    const json f = json::parse(std::ifstream(file));
    const bool leaderless = !f.contains("leaders");
    std::vector<std::string> runs = {"check", "design", "certify", "certify --spectrum-path sparse"};
    if (leaderless) runs.push_back("certify --normalize");
    for (const std::string& sub : runs) {
      for (bool as_json : {true, false}) {
        const Run r = Exec(sub + " " + file + (as_json ? " --json" : ""));
        INFO(sub << " " << file << (as_json ? " --json" : "") << "\n" << r.err);
        CHECK(r.status != 4);
        CHECK(r.status < 128);
        if (r.status == 2) {  // only --normalize of a start at one point is refused
          CHECK(sub == "certify --normalize");
          CHECK_THAT(r.err, Catch::Contains("one point"));
          continue;
        }
        CHECK_FALSE(PrintsNan(r.out));
        std::vector<std::string> bad;
        if (as_json)
          CheckJsonValuesEnclosed(json::parse(r.out), "", &bad);
        else
          CHECK(CheckTextValuesEnclosed(r.out, &bad) >= 4);  // at least the spectral lines
        for (const auto& b : bad) FAIL_CHECK(b);
      }
    }
  }
}

TEST_CASE("simulate and report print values inside their enclosures", "[cli][soundness]") {
  const std::string dir = (fs::temp_directory_path() / ("bc_soundness_cli_" + std::to_string(getpid()))).string();
  fs::remove_all(dir);
  fs::create_directory(dir);
  for (const char* ex : {"examples/cube.json", "examples/six_robots.json"}) {
    INFO(ex);
    const Run s = Exec(std::string("simulate ") + Src(ex) + " --json --method dopri5 --rtol 1e-8");
    REQUIRE(s.status == 0);
    std::vector<std::string> bad;
    CheckJsonValuesEnclosed(json::parse(s.out), "simulate", &bad);
    const std::string out = dir + "/" + fs::path(ex).stem().string();
    const Run r = Exec(std::string("report ") + Src(ex) + " --out " + out);
    REQUIRE((r.status == 0 || r.status == 1 || r.status == 3));  // the certificate's verdict
    CheckJsonValuesEnclosed(json::parse(std::ifstream(out + "/certificate.json")), "certificate.json", &bad);
    for (const auto& b : bad) FAIL_CHECK(b);
  }
  fs::remove_all(dir);
}

TEST_CASE("issue 9 regressions at the command line", "[cli][soundness]") {
  const std::string H = Src("tests/bad_inputs/hostile/");
  SECTION("d*_min of agents 1.4e-170 apart is enclosed, so (7) with gamma = 0.1 is refuted") {
    const Run r = Exec("certify --json " + H + "underflow_pair.json");
    REQUIRE(r.status == 1);
    const json j = json::parse(r.out);
    CHECK(j["min_distance"]["upper"].get<double>() < 1e-169);
    CHECK(j["min_distance"]["lower"].get<double>() > 1e-171);
    CHECK(j["conditions"]["collision_7"]["verdict"] == "refuted");
    CHECK(j["conclusion"] == "refuted");
  }
  SECTION("a centroid 12 ulps off is refuted as written; --normalize says p0' everywhere") {
    const Run r = Exec("certify --json " + H + "centroid_12ulps_1e15.json");
    REQUIRE(r.status == 1);
    const json j = json::parse(r.out);
    CHECK(j["conditions"]["centroid"]["verdict"] == "refuted");
    CHECK(j["claims"]["convergence_at_t0_plus_T"]["verdict"] == "refuted");
    CHECK_THAT(j["normalization"].get<std::string>(), Catch::Contains("--normalize"));
    CHECK(j["normalized"] == false);
    const Run t = Exec("certify " + H + "centroid_12ulps_1e15.json");
    CHECK(t.out.find("reaches p* at t0 + T, every") == std::string::npos);  // never concluded
    const Run n = Exec("certify --normalize --json " + H + "centroid_12ulps_1e15.json");
    REQUIRE(n.status != 4);
    const json k = json::parse(n.out);
    CHECK(k["normalized"] == true);
    CHECK_THAT(k["start"].get<std::string>(), Catch::Contains("p0'"));
    CHECK(k["normalization_distance"]["upper"].get<double>() > 1.0);  // agent 0 moves by about 1.3
    for (const auto& c : k["conditions"]) CHECK(c["for"] == "p0'");
    for (const auto& c : k["claims"]) CHECK(c["for"] == "p0'");
    const Run nt = Exec("certify --normalize " + H + "centroid_12ulps_1e15.json");
    std::istringstream lines(nt.out);
    std::string line;
    int condition_lines = 0;
    while (std::getline(lines, line))
      if (line.find("collision_7:") != std::string::npos || line.find("gain_9:") != std::string::npos) {
        ++condition_lines;
        CHECK_THAT(line, Catch::Contains("[for p0']"));
      }
    CHECK(condition_lines == 2);
  }
  SECTION("--normalize of a start with every agent at one point: exit 2, one line") {
    const Run r = Exec("certify --normalize " + H + "start_one_point.json");
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_THAT(r.err, Catch::Contains("s(t0) = 0"));
  }
  SECTION("claims are not copied from the conclusion") {
    // six_robots: the paper's gains miss (20) by far, but (7) and rigidity hold.
    const Run r = Exec("certify --json " + Src("examples/six_robots.json"));
    REQUIRE(r.status == 1);
    const json j = json::parse(r.out);
    REQUIRE(j["conditions"]["gain_20"]["verdict"] == "refuted");
    // Its schedule (23) (T_bar = 35.4) refutes exact convergence and a C1
    // input whatever the gains: a finite gain reaches no equilibrium in finite
    // time, and u jumps at t0+T (found by reading the theory, issue 12).
    CHECK(j["claims"]["input_bounded_and_C1"]["verdict"] == "refuted");
    CHECK_THAT(j["claims"]["input_bounded_and_C1"]["reason"].get<std::string>(), Catch::Contains("schedule (23)"));
    CHECK(j["claims"]["convergence_at_t0_plus_T"]["verdict"] == "refuted");
    CHECK_THAT(j["claims"]["convergence_at_t0_plus_T"]["reason"].get<std::string>(), Catch::Contains("schedule (23)"));
    if (j["conditions"]["collision_7"]["verdict"] == "verified" && j["rigidity"]["verdict"] == "verified")
      CHECK(j["claims"]["distance_above_gamma"]["verdict"] == "verified");
  }
  SECTION("all agents at one point, no edges: check 0, certify 1, never 4") {
    CHECK(Exec("check " + H + "one_point_no_edges.json").status == 0);
    const Run r = Exec("certify --json " + H + "one_point_no_edges.json");
    CHECK(r.status == 1);
    CHECK(json::parse(r.out)["rigidity"]["verdict"] == "refuted");
  }
}

TEST_CASE("issue 21: check --json on a zig-zag strip is one JSON object with useful spectra", "[cli][soundness]") {
  // 2000 agents at (i, (i mod 2)/2), edges i~i+1 and i~i+2 (dn = 4000, the
  // sparse path). The top of the spectra of HᵀH and B* is a dense cluster, so
  // Lanczos did not converge: the estimates were 0, the shift of the
  // shift-invert solve was 0, CHOLMOD printed "matrix not positive definite"
  // on stdout, and ‖H‖² got the trivial enclosure [0, 8].
  const fs::path file = fs::temp_directory_path() / ("bc_zigzag_" + std::to_string(getpid()) + ".json");
  {
    json f;
    f["name"] = "zig-zag strip";
    f["dimension"] = 2;
    json target = json::array(), edges = json::array();
    const int n = 2000;
    for (int i = 0; i < n; ++i) target.push_back({static_cast<double>(i), 0.5 * (i % 2)});
    for (int i = 0; i + 1 < n; ++i) edges.push_back({i, i + 1});
    for (int i = 0; i + 2 < n; ++i) edges.push_back({i, i + 2});
    f["target"] = target;
    f["edges"] = edges;
    std::ofstream(file) << f.dump();
  }
  const Run r = Exec("check --json " + file.string());
  fs::remove(file);
  CHECK(r.status == 0);
  REQUIRE_FALSE(r.out.empty());
  CHECK(r.out.front() == '{');
  const json j = json::parse(r.out);  // throws if stdout is not one JSON object
  CHECK(j["spectrum_ok"] == true);
  for (const char* q : {"H_norm2", "B_norm"}) {
    INFO(q << ": " << j[q].dump());
    CHECK(j[q]["lower_trivial"] == false);
    CHECK(j[q]["lower"].get<double>() > 0);
  }
  // ‖H‖² to 1e-6 (check bounds ‖B*‖ above by ‖H‖² alone, so only its lower end is tight).
  const double lo = j["H_norm2"]["lower"], hi = j["H_norm2"]["upper"];
  CHECK(hi - lo <= 1e-6 * hi);
  CHECK(j["rigidity"]["verdict"] == "verified");
}

TEST_CASE("issue 21: an equilibrium start under (23) at the command line", "[cli][soundness][equilibrium]") {
  // The reflection of a leaderless rectangle, and a follower slid past the
  // leader it hangs on (its bearing reversed): F(delta(t0)) = 0, so u = 0.
  const std::string H = Src("tests/bad_inputs/hostile/");
  for (const char* file : {"equilibrium_reflected_tbar.json", "equilibrium_follower_flipped.json"}) {
    INFO(file);
    const Run r = Exec("certify --json " + H + file);
    REQUIRE(r.status == 1);  // a hypothesis is refuted
    const json j = json::parse(r.out);
    CHECK(j["claims"]["input_bounded_and_C1"]["verdict"] == "verified");
    CHECK_THAT(j["claims"]["input_bounded_and_C1"]["reason"].get<std::string>(), Catch::Contains("equilibrium"));
    CHECK(j["claims"]["convergence_at_t0_plus_T"]["verdict"] == "refuted");
    CHECK(j["claims"]["distance_above_gamma"]["verdict"] == "verified");
    const Run s = Exec("simulate --json " + H + file);
    REQUIRE(s.status == 0);
    const json k = json::parse(s.out);
    CHECK(k["judgements"]["peak_within_bound"]["holds"] == true);
    CHECK(k["judgements"]["input_bounded"]["holds"] == true);
    CHECK(k["judgements"]["input_c1"]["holds"] == true);
    CHECK_THAT(k["judgements"]["converged_at_T"]["evidence"].get<std::string>(), !Catch::Contains("small"));
  }
}
