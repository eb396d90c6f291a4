// End-to-end tests of the bearing-cert CLI on the bundled formations.
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

namespace {

struct Run {
  int status = -1;
  std::string out;
};

Run Exec(const std::string& args) {
  const std::string cmd = std::string(BEARING_CERT_BIN) + " " + args + " 2>/dev/null";
  Run r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf;
  size_t k;
  while ((k = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), k);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string Ex(const char* name) { return std::string(BC_SOURCE_DIR) + "/examples/" + name; }

nlohmann::json Json(const Run& r) {
  // Exactly one JSON object on stdout: parse must consume everything.
  nlohmann::json j = nlohmann::json::parse(r.out);
  REQUIRE(j.is_object());
  return j;
}

// A quantity of the output contract with a proven enclosure around its value.
void RequireEnclosed(const nlohmann::json& q) {
  REQUIRE(q.contains("value"));
  CHECK(q["certified"] == true);
  REQUIRE(q["lower"].is_number());
  REQUIRE(q["upper"].is_number());
  CHECK(q["lower"].get<double>() <= q["value"].get<double>());
  CHECK(q["value"].get<double>() <= q["upper"].get<double>());
}

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

// A fresh scratch directory under the system temporary directory, removed at scope exit.
struct Scratch {
  std::string dir;
  Scratch() {
    std::string tmpl = (fs::temp_directory_path() / "bc_cli_test_XXXXXX").string();
    REQUIRE(mkdtemp(tmpl.data()) != nullptr);
    dir = fs::canonical(tmpl).string();
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string operator/(const std::string& name) const { return dir + "/" + name; }
};

struct RunErr : Run {
  std::string err;
};

// Runs the shell command `cmd` with stderr redirected to the scratch directory, keeping it.
RunErr ShellIn(const Scratch& s, const std::string& cmd) {
  const std::string err = s / "stderr.txt";
  RunErr r;
  FILE* p = popen(("{ " + cmd + "; } 2>'" + err + "'").c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf;
  size_t k;
  while ((k = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), k);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = Slurp(err);
  std::remove(err.c_str());
  return r;
}

// Runs bearing-cert ARGS in directory `cwd`, keeping stderr (in the scratch directory).
RunErr ExecIn(const Scratch& s, const std::string& cwd, const std::string& args) {
  return ShellIn(s, "cd '" + cwd + "' && " + std::string(BEARING_CERT_BIN) + " " + args);
}

// Exit status 2 and exactly one line on stderr that names `path` and says `why`.
void RequireRefused(const RunErr& r, const std::string& path, const std::string& why) {
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(r.err.find(path) != std::string::npos);
  CHECK(r.err.find(why) != std::string::npos);
}

// A directory the user wrote: docs/thesis.tex in it.
void Thesis(const std::string& dir) {
  fs::create_directories(dir + "/docs");
  std::ofstream(dir + "/docs/thesis.tex") << "\\documentclass{book}\n";
}

bool ThesisIntact(const std::string& dir) { return Slurp(dir + "/docs/thesis.tex") == "\\documentclass{book}\n"; }

}  // namespace

TEST_CASE("version and help", "[cli]") {
  Run v = Exec("--version");
  CHECK(v.status == 0);
  CHECK(v.out.find("bearing-cert 0.") == 0);
  Run h = Exec("--help");
  CHECK(h.status == 0);
  for (const char* sub : {"check", "design", "certify"}) CHECK(h.out.find(sub) != std::string::npos);
  CHECK(Exec("").status == 2);
  CHECK(Exec("frobnicate").status == 2);
  CHECK(Exec("check --help").status == 0);
}

TEST_CASE("check on the bundled cube: rigid, lambda_d2 = 4 for K8 on the cube", "[cli]") {
  Run r = Exec("check " + Ex("cube.json") + " --json");
  REQUIRE(r.status == 0);
  auto j = Json(r);
  CHECK(j["n"] == 8);
  CHECK(j["d"] == 3);
  CHECK(j["m"] == 28);
  CHECK(j["mode"] == "leaderless");
  CHECK(j["rank"]["value"] == 20);
  CHECK(j["expected_rank"] == 20);
  CHECK(j["rigidity"]["verdict"] == "verified");
  CHECK(!j.contains("lambda_min_ff"));
  // The envelope of the output contract (docs/schema/README.md).
  CHECK(j["schema"] == "bearing-cert/1");
  CHECK(j["command"] == "check");
  CHECK(j["name"].get<std::string>().rfind("paper-V-cube:", 0) == 0);
  CHECK(j["input_sha256"].get<std::string>().size() == 64);
  CHECK(!j["rigidity"].contains("seconds"));
  CHECK(j["timing"]["rigidity_s"].is_number());
  for (const char* k : {"lambda_d2", "lambda_w", "H_norm2", "B_norm", "min_distance", "scale"}) RequireEnclosed(j[k]);
  // K8 on the cube: B* = Σ_{pairs} P = 8 I − (11ᵀ⊗I) − (pair terms); λ_{d+2} = 4 and ‖H‖² = n = 8.
  CHECK(j["lambda_d2"]["value"].get<double>() == Approx(4.0).epsilon(1e-12));
  CHECK(j["H_norm2"]["lower"].get<double>() <= 8.0);
  CHECK(j["H_norm2"]["upper"].get<double>() >= 8.0);
  CHECK(j["min_distance"]["lower"].get<double>() <= 2.0);
  CHECK(j["min_distance"]["upper"].get<double>() >= 2.0);
  // Relative width of the certified λ_{d+2} enclosure (issue 3: ≤ 1e-8).
  const double lo = j["lambda_d2"]["lower"], hi = j["lambda_d2"]["upper"];
  CHECK((hi - lo) / lo <= 1e-8);
}

TEST_CASE("check on the box: not rigid, refuted with an exact flex", "[cli]") {
  Run r = Exec("check " + Ex("box_not_rigid.json") + " --json");
  REQUIRE(r.status == 0);
  auto j = Json(r);
  CHECK(j["rigidity"]["verdict"] == "refuted");
  CHECK(j["rigidity"]["flex"].size() == 24);
  CHECK(j["rank"]["value"].get<int>() < 20);
  CHECK(j["lambda_d2"]["lower"].get<double>() == 0.0);
}

TEST_CASE("check on the six robots: leader-follower keys", "[cli]") {
  auto j = Json(Exec("check " + Ex("six_robots.json") + " --json"));
  CHECK(j["mode"] == "leader-follower");
  CHECK(j["rigidity"]["verdict"] == "verified");
  RequireEnclosed(j["lambda_min_ff"]);
  RequireEnclosed(j["lambda_w_ff"]);
  CHECK(j["lambda_min_ff"]["lower"].get<double>() > 0);
}

TEST_CASE("design and certify on the cube verify Theorem 2", "[cli]") {
  Run d = Exec("design " + Ex("cube.json") + " --json");
  REQUIRE(d.status == 0);
  auto j = Json(d);
  for (const char* k : {"b_min", "b_sharp_bounded", "b_sharp_c1", "gamma_max", "alpha", "beta", "peak_input_bound"})
    RequireEnclosed(j[k]);
  for (const char* k : {"collision_7", "gain_9", "centroid", "scale", "not_reflected"}) {
    INFO(k);
    CHECK(j["conditions"][k]["verdict"] == "verified");
    REQUIRE(j["conditions"][k].contains("lhs"));
    REQUIRE(j["conditions"][k].contains("rhs"));
  }
  // b_min(9) = 8(n−1)s*²/(h λ sin²θ0 d*_min) = 168/(5·4·sin²θ0·2) with sin²θ0 close to 1.
  CHECK(j["b_min"]["value"].get<double>() > 4.2);
  CHECK(j["b_min"]["value"].get<double>() < 4.21);
  Run c = Exec("certify " + Ex("cube.json") + " --json");
  CHECK(c.status == 0);
  auto k = Json(c);
  CHECK(k["theorem"] == "2");
  CHECK(k["conclusion"] == "verified");
  Run t = Exec("certify " + Ex("cube.json"));
  CHECK(t.out.rfind("Theorem 2 hypotheses: verified", 0) == 0);
}

TEST_CASE("overrides: b below b_min refutes (9)", "[cli]") {
  Run c = Exec("certify " + Ex("cube.json") + " --b 1 --json");
  CHECK(c.status == 1);
  auto j = Json(c);
  CHECK(j["conditions"]["gain_9"]["verdict"] == "refuted");
  CHECK(j["gains"]["b"] == 1.0);
  CHECK(j["conclusion"] == "refuted");
}

TEST_CASE("certify on the six robots: the paper's gains fail (20)", "[cli]") {
  Run c = Exec("certify " + Ex("six_robots.json") + " --json");
  CHECK(c.status == 1);
  auto j = Json(c);
  CHECK(j["theorem"] == "4");
  CHECK(j["conditions"]["gain_20"]["verdict"] == "refuted");
  CHECK(j["conditions"]["collision_7"]["verdict"] == "verified");
  CHECK(!j["conditions"].contains("centroid"));
  CHECK(j["b_min"]["lower"].get<double>() > 0.3);
}

TEST_CASE("certify on the box: Assumption 1 refuted", "[cli]") {
  Run c = Exec("certify " + Ex("box_not_rigid.json") + " --json");
  CHECK(c.status == 1);
  CHECK(Json(c)["rigidity"]["verdict"] == "refuted");
}

TEST_CASE("report --force replaces only a directory bearing-cert wrote", "[cli][force]") {
  Scratch s;
  SECTION("a directory holding docs/thesis.tex is refused and untouched") {
    Thesis(s / "mine");
    const RunErr r = ExecIn(s, s.dir, "report " + Ex("cube.json") + " --out mine --force");
    RequireRefused(r, "mine", "mine: was not written by bearing-cert");
    CHECK(ThesisIntact(s / "mine"));
  }
  SECTION("the current directory, named by its full path, is refused and its folders kept") {
    const std::string work = s / "work";
    fs::create_directory(work);
    std::ofstream(work + "/.bearing-cert-output") << "bearing-cert report\n";  // even stamped
    Thesis(work + "/alpha");
    Thesis(work + "/beta");
    const RunErr r = ExecIn(s, work, "report " + Ex("cube.json") + " --out " + work + " --force");
    RequireRefused(r, work, work + ": is the current directory");
    CHECK(ThesisIntact(work + "/alpha"));
    CHECK(ThesisIntact(work + "/beta"));
  }
  SECTION("run twice with --force: the stamp makes its own output replaceable") {
    const RunErr first = ExecIn(s, s.dir, "report " + Ex("cube.json") + " --out rep --force");
    INFO(first.err);
    REQUIRE(first.status == 0);
    CHECK(Slurp(s / "rep/.bearing-cert-output") == "bearing-cert report\n");
    std::ofstream(s / "rep/marker") << "from the first run";
    const RunErr second = ExecIn(s, s.dir, "report " + Ex("cube.json") + " --out rep --force");
    INFO(second.err);
    CHECK(second.status == 0);
    CHECK(second.err.empty());
    CHECK(fs::is_regular_file(s / "rep/report.html"));
    CHECK(!fs::exists(s / "rep/marker"));
    CHECK(Slurp(s / "rep/.bearing-cert-output") == "bearing-cert report\n");
  }
}

TEST_CASE("reproduce --force replaces only a directory bearing-cert wrote", "[cli][force]") {
  Scratch s;
  const std::string examples = " --examples " + std::string(BC_SOURCE_DIR) + "/examples";
  Thesis(s / "mine");
  RequireRefused(ExecIn(s, s.dir, "reproduce --out mine --force" + examples), "mine",
                 "mine: was not written by bearing-cert");
  CHECK(ThesisIntact(s / "mine"));
  const RunErr first = ExecIn(s, s.dir, "reproduce --out repro --force" + examples);
  INFO(first.err);
  REQUIRE(first.status == 0);
  CHECK(Slurp(s / "repro/.bearing-cert-output") == "bearing-cert reproduce\n");
  const RunErr second = ExecIn(s, s.dir, "reproduce --out repro --force" + examples);
  INFO(second.err);
  CHECK(second.status == 0);
  CHECK(fs::is_regular_file(s / "repro/reproduce.html"));
}

TEST_CASE("simulate --out creates its directory; --force replaces only one bearing-cert wrote", "[cli][force]") {
  Scratch s;
  const std::string mine = s / "mine";
  fs::create_directory(mine);
  std::ofstream(mine + "/trajectory.csv") << "my,own,data\n";
  const std::string sim = "simulate " + Ex("cube.json") + " --grid 10 --out ";
  // An existing directory: refused without --force, and with it unless bearing-cert wrote it.
  RequireRefused(ExecIn(s, s.dir, sim + "mine"), "--out mine", "already exists: pass --force to replace it");
  RequireRefused(ExecIn(s, s.dir, sim + "mine --force"), "--out mine", "was not written by bearing-cert");
  CHECK(Slurp(mine + "/trajectory.csv") == "my,own,data\n");
  // A new directory, stamped; rerun: refused, then replaced with --force.
  const RunErr first = ExecIn(s, s.dir, sim + "runs --json");
  INFO(first.err);
  REQUIRE(first.status == 0);
  CHECK(Json(first)["trajectory_csv"] == "runs/trajectory.csv");
  CHECK(Slurp(s / "runs/trajectory.csv").rfind("phase,t,t_remaining,s,", 0) == 0);
  CHECK(Slurp(s / "runs/.bearing-cert-output") == "bearing-cert simulate\n");
  std::ofstream(s / "runs/marker") << "from the first run";
  RequireRefused(ExecIn(s, s.dir, sim + "runs"), "--out runs", "already exists");
  CHECK(fs::exists(s / "runs/marker"));
  const RunErr second = ExecIn(s, s.dir, sim + "runs --force");
  INFO(second.err);
  CHECK(second.status == 0);
  CHECK(!fs::exists(s / "runs/marker"));
  CHECK(Slurp(s / "runs/trajectory.csv").rfind("phase,t,t_remaining,s,", 0) == 0);
}

namespace {

// `sha256sum FILE`'s digest: an implementation independent of the program's.
std::string Sha256Sum(const std::string& path) {
  FILE* p = popen(("sha256sum '" + path + "'").c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[65] = {};
  const size_t k = fread(buf, 1, 64, p);
  pclose(p);
  REQUIRE(k == 64);
  return std::string(buf, 64);
}

// Runs `script` with bash in the scratch directory, keeping stderr.
RunErr Bash(const Scratch& s, const std::string& script) {
  const std::string file = s / "script.sh";
  std::ofstream(file) << script << "\n";
  return ShellIn(s, "cd '" + s.dir + "' && bash '" + file + "'");
}

const char* const kEmptySha256 = "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";

}  // namespace

TEST_CASE("report on a pipe records the SHA-256 of the bytes it read, not of a second read", "[cli][identity]") {
  // Issue 12: the report re-opened the path to hash it, so a process
  // substitution or a FIFO (readable once) was recorded as the empty string.
  Scratch s;
  const std::string cube = Ex("cube.json");
  const std::string expected = Sha256Sum(cube);
  REQUIRE(expected != kEmptySha256);
  const std::string bin = BEARING_CERT_BIN;
  std::string script;
  SECTION("bash process substitution <(cat FILE)") {
    script = "timeout 120 '" + bin + "' report <(cat '" + cube + "') --out r";
  }
  SECTION("a named pipe filled by a background writer") {
    script = "mkfifo in.fifo && { cat '" + cube + "' > in.fifo & } && timeout 120 '" + bin +
             "' report in.fifo --out r; st=$?; wait; exit $st";
  }
  const RunErr r = Bash(s, script);
  INFO(script << "\n" << r.err);
  REQUIRE(r.status == 0);
  const std::string md = Slurp(s / "r/report.md");
  CHECK(md.find("`" + expected + "`") != std::string::npos);
  CHECK(md.find(kEmptySha256) == std::string::npos);
  const nlohmann::json cert = nlohmann::json::parse(Slurp(s / "r/certificate.json"));
  if (cert.contains("input_sha256")) CHECK(cert["input_sha256"] == expected);
}

namespace {
// Exit status and stderr of a command line run through the shell.
Run ExecStderr(const std::string& args, const std::string& stdout_to = "/dev/null") {
  const std::string cmd = std::string(BEARING_CERT_BIN) + " " + args + " 2>&1 >" + stdout_to;
  Run r;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf;
  size_t k;
  while ((k = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), k);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}
}  // namespace

TEST_CASE("a mistyped subcommand is named, with the nearest one", "[cli][ergonomics]") {
  const Run typo = ExecStderr("chek " + Ex("cube.json"));
  CHECK(typo.status == 2);
  CHECK(typo.out ==
        "bearing-cert: error: unknown subcommand 'chek'; did you mean 'check'? (see bearing-cert --help)\n");
  const Run far = ExecStderr("frobnicate " + Ex("cube.json"));
  CHECK(far.status == 2);
  CHECK(far.out == "bearing-cert: error: unknown subcommand 'frobnicate' (see bearing-cert --help)\n");
  CHECK(ExecStderr("hardwre " + Ex("six_robots.json")).out.find("did you mean 'hardware'?") != std::string::npos);
}

TEST_CASE("a result that cannot be written is an error, not success", "[cli][ergonomics]") {
  for (const char* args : {"certify --json", "certify", "check"}) {
    const std::string cmd = std::string(BEARING_CERT_BIN) + " " + args + " " + Ex("cube.json") + " >/dev/full 2>&1";
    INFO(cmd);
    const int st = std::system(cmd.c_str());
    REQUIRE(WIFEXITED(st));
    CHECK(WEXITSTATUS(st) == 2);
    const Run err = ExecStderr(std::string(args) + " " + Ex("cube.json"), "/dev/full");
    CHECK(err.out.find("cannot write the result to standard output") != std::string::npos);
  }
}

namespace {

// The names in `dir`, sorted (hidden ones included).
std::vector<std::string> Entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// `cube.json` without its `initial` (and otherwise the same), in the scratch directory.
std::string WithoutInitial(const Scratch& s, const char* example) {
  nlohmann::json j = nlohmann::json::parse(Slurp(Ex(example)));
  REQUIRE(j.contains("initial"));
  j.erase("initial");
  const std::string path = s / (std::string("no_initial_") + example);
  std::ofstream(path) << j.dump(2) << "\n";
  return path;
}

}  // namespace

TEST_CASE("check --export writes B*, B*_w, the follower blocks and the flex as .mtx and matrices.mat",
          "[cli][export]") {
  Scratch s;
  const RunErr cube = ExecIn(s, s.dir, "check " + Ex("cube.json") + " --export cube");
  INFO(cube.err);
  REQUIRE(cube.status == 0);
  CHECK(Entries(s / "cube") == std::vector<std::string>{".bearing-cert-output", "B.mtx", "B_w.mtx", "matrices.mat"});
  CHECK(Slurp(s / "cube/.bearing-cert-output") == "bearing-cert check\n");
  CHECK(Slurp(s / "cube/B.mtx").rfind("%%MatrixMarket matrix coordinate", 0) == 0);
  CHECK(Slurp(s / "cube/matrices.mat").rfind("MATLAB 5.0 MAT-file", 0) == 0);
  CHECK(cube.out.find("exported to cube: B.mtx, B_w.mtx, matrices.mat") != std::string::npos);
  // Leaders: the follower blocks; --json still prints exactly one object.
  const RunErr six = ExecIn(s, s.dir, "check " + Ex("six_robots.json") + " --export six --json");
  INFO(six.err);
  REQUIRE(six.status == 0);
  CHECK(Json(six)["mode"] == "leader-follower");
  CHECK(Entries(s / "six") ==
        std::vector<std::string>{".bearing-cert-output", "B.mtx", "B_ff.mtx", "B_w.mtx", "B_w_ff.mtx", "matrices.mat"});
  // Rigidity refuted: the exact flex.
  const RunErr box = ExecIn(s, s.dir, "check " + Ex("box_not_rigid.json") + " --export box");
  INFO(box.err);
  REQUIRE(box.status == 0);
  CHECK(Slurp(s / "box/flex.csv").rfind("coordinate,agent,axis,exact,value\n0,0,x,", 0) == 0);
  CHECK(fs::is_regular_file(s / "box/matrices.mat"));
}

TEST_CASE("check --export: the one --out rule (exists, --force, a file in the way, unwritable parent)",
          "[cli][export][force]") {
  Scratch s;
  const std::string check = "check " + Ex("cube.json") + " --export ";
  REQUIRE(ExecIn(s, s.dir, check + "m").status == 0);
  std::ofstream(s / "m/marker") << "first run";
  RequireRefused(ExecIn(s, s.dir, check + "m"), "--export m", "already exists: pass --force to replace it");
  CHECK(fs::exists(s / "m/marker"));
  const RunErr forced = ExecIn(s, s.dir, check + "m --force");
  INFO(forced.err);
  CHECK(forced.status == 0);
  CHECK(forced.err.empty());
  CHECK(!fs::exists(s / "m/marker"));
  CHECK(fs::is_regular_file(s / "m/B.mtx"));
  // A directory bearing-cert did not write: never replaced.
  Thesis(s / "mine");
  RequireRefused(ExecIn(s, s.dir, check + "mine --force"), "--export mine", "was not written by bearing-cert");
  CHECK(ThesisIntact(s / "mine"));
  // A file in the way, with or without --force.
  std::ofstream(s / "file.txt") << "mine\n";
  RequireRefused(ExecIn(s, s.dir, check + "file.txt"), "--export file.txt", "exists and is not a directory");
  RequireRefused(ExecIn(s, s.dir, check + "file.txt --force"), "--export file.txt", "exists and is not a directory");
  CHECK(Slurp(s / "file.txt") == "mine\n");
  // No parent, an unwritable parent (/sys refuses even root), an empty path, the input's directory.
  RequireRefused(ExecIn(s, s.dir, check + "no/such/dir"), "--export no/such/dir", "does not exist");
  RequireRefused(ExecIn(s, s.dir, check + "/sys/bc_cli_test_export"), "--export /sys/bc_cli_test_export",
                 "cannot create the output directory");
  CHECK(!fs::exists("/sys/bc_cli_test_export"));
  RequireRefused(ExecIn(s, s.dir, check + "''"), "--export", "an empty path is not an output directory");
  fs::create_directory(s / "in");
  fs::copy_file(Ex("cube.json"), s / "in/cube.json");
  std::ofstream(s / "in/.bearing-cert-output") << "bearing-cert check\n";
  RequireRefused(ExecIn(s, s.dir, "check in/cube.json --export in --force"), "in", "refusing to write over the input");
  CHECK(fs::is_regular_file(s / "in/cube.json"));
  // Nothing left behind by the refusals: no staging directory, no partial output.
  CHECK(Entries(s.dir) == std::vector<std::string>{"file.txt", "in", "m", "mine"});
}

TEST_CASE("simulate --export writes trajectory.csv, inputs.csv and trajectory.mat", "[cli][export]") {
  Scratch s;
  const std::string sim = "simulate " + Ex("cube.json") + " --grid 10 ";
  const RunErr r = ExecIn(s, s.dir, sim + "--export x --out o");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(Entries(s / "x") ==
        std::vector<std::string>{".bearing-cert-output", "inputs.csv", "trajectory.csv", "trajectory.mat"});
  CHECK(Entries(s / "o") == std::vector<std::string>{".bearing-cert-output", "trajectory.csv"});
  CHECK(Slurp(s / "x/trajectory.csv") == Slurp(s / "o/trajectory.csv"));
  CHECK(Slurp(s / "x/inputs.csv").rfind("phase,t,t_remaining,s,u0_x,u0_y,u0_z,", 0) == 0);
  CHECK(Slurp(s / "x/trajectory.mat").rfind("MATLAB 5.0 MAT-file", 0) == 0);
  CHECK(r.out.find("Exported to x: trajectory.csv, inputs.csv, trajectory.mat") != std::string::npos);
  // The rule: exists without --force; --out and --export the same or nested; then --force.
  RequireRefused(ExecIn(s, s.dir, sim + "--export x"), "--export x", "already exists: pass --force");
  RequireRefused(ExecIn(s, s.dir, sim + "--export y --out y"), "--out y and --export y", "same directory");
  RequireRefused(ExecIn(s, s.dir, sim + "--export y/z --out y"), "--out y and --export y/z", "one inside the other");
  RequireRefused(ExecIn(s, s.dir, sim + "--export /sys/bc_cli_test_export"), "--export /sys/bc_cli_test_export",
                 "cannot create the output directory");
  const RunErr forced = ExecIn(s, s.dir, sim + "--export x --force");
  INFO(forced.err);
  CHECK(forced.status == 0);
  CHECK(Entries(s.dir) == std::vector<std::string>{"o", "x"});
}

TEST_CASE("campaign draws its own starts: a file without initial is enough", "[cli][ergonomics]") {
  Scratch s;
  for (const char* example : {"cube.json", "six_robots.json"}) {
    INFO(example);
    const std::string file = WithoutInitial(s, example);
    const RunErr r = ExecIn(s, s.dir, "campaign " + file + " --samples 4 --seed 3 --falsify-evals 4 --json");
    INFO(r.err);
    CHECK((r.status == 0 || r.status == 1));  // 1 only if the falsifier beat the bound
    const nlohmann::json j = Json(r);
    CHECK(j["samples"] == 4);
    CHECK(j.contains("falsifier"));
    // One sample alone, from its seed.
    const RunErr one = ExecIn(s, s.dir, "campaign " + file + " --sample-seed 12345 --json");
    INFO(one.err);
    CHECK((one.status == 0 || one.status == 1));
    CHECK(Json(one)["initial"].size() == Json(ExecIn(s, s.dir, "check " + file + " --json"))["n"]);
    // The commands that start from the file's p0 still require it.
    RequireRefused(ExecIn(s, s.dir, "design " + file), "initial", "initial is missing");
  }
}

TEST_CASE("progress goes to stderr on a terminal only, with the rate; --quiet silences it", "[cli][ergonomics]") {
  // `script` gives the command a terminal; stdout goes to a file as in `> out.txt`.
  if (std::system("command -v script >/dev/null 2>&1") != 0) {
    WARN("script(1) is not installed: skipped");
    return;
  }
  const fs::path dir = fs::temp_directory_path() / ("bc-progress-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto terminal = [&](const std::string& extra) {
    const std::string inner = "BC_PROGRESS_AFTER=0 " + std::string(BEARING_CERT_BIN) + " campaign " + Ex("cube.json") +
                              " --samples 1500 " + extra + " > " + (dir / "out.txt").string();
    const std::string cmd = "script -qec '" + inner + "' /dev/null 2>&1";
    Run r;
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p != nullptr);
    std::array<char, 4096> buf;
    size_t k;
    while ((k = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), k);
    const int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
  };
  auto file = [&] {
    std::ifstream in(dir / "out.txt");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const Run shown = terminal("");
  CHECK(shown.status == 0);
  CHECK(shown.out.find("bearing-cert campaign: Monte Carlo samples") != std::string::npos);
  CHECK(shown.out.find("samples/s") != std::string::npos);
  CHECK(shown.out.find("left") != std::string::npos);
  CHECK(shown.out.find("bearing-cert campaign: NLopt falsifier of the peak-input bound") != std::string::npos);
  const std::string result = file();
  CHECK(result.find("Campaign:") != std::string::npos);
  CHECK(result.find("samples/s") == std::string::npos);  // the result file has no progress
  CHECK(result.find('\033') == std::string::npos);
  const Run quiet = terminal("--quiet");
  CHECK(quiet.status == 0);
  CHECK(quiet.out.find("bearing-cert campaign:") == std::string::npos);
  // Not a terminal: nothing on stderr.
  const std::string plain = std::string("BC_PROGRESS_AFTER=0 ") + BEARING_CERT_BIN + " campaign " + Ex("cube.json") +
                            " --samples 1500 2>" + (dir / "err.txt").string() + " >/dev/null";
  CHECK(std::system(plain.c_str()) == 0);
  CHECK(fs::file_size(dir / "err.txt") == 0);
  fs::remove_all(dir);
}

TEST_CASE("certify --retarget: the target moved to the start's centroid and scale; --normalize excludes it", "[cli]") {
  // The cube's start is exact dyadic with the target's centroid and scale: p*' = p*.
  Run same = Exec("certify " + Ex("cube.json") + " --retarget --json");
  CHECK(same.status == Exec("certify " + Ex("cube.json") + " --json").status);
  const nlohmann::json j = Json(same);
  REQUIRE(j.contains("retarget"));
  CHECK(j["retarget"]["certified_for"] == "p*'");
  RequireEnclosed(j["retarget"]["scale_ratio"]);
  Run text = Exec("certify " + Ex("cube.json") + " --retarget");
  CHECK(text.out.find("--retarget") != std::string::npos);
  CHECK(Exec("certify " + Ex("cube.json") + " --retarget --normalize").status == 2);
}

namespace {

const std::set<std::string> kVerdicts = {"verified", "refuted", "inconclusive"};

int ExitOf(const std::string& verdict) { return verdict == "verified" ? 0 : verdict == "refuted" ? 1 : 3; }

// A quantity of the trajectory certificate: certified, lower <= value <= upper
// (a null bound is an infinite one); otherwise no bounds and a note.
void RequireTubeValue(const nlohmann::json& q) {
  INFO(q.dump());
  REQUIRE(q.is_object());
  REQUIRE(q.contains("value"));
  if (q["certified"] == true) {
    REQUIRE(q.contains("lower"));
    REQUIRE(q.contains("upper"));
    if (q["lower"].is_number() && q["upper"].is_number()) CHECK(q["lower"].get<double>() <= q["upper"].get<double>());
    if (q["value"].is_number() && q["lower"].is_number()) CHECK(q["lower"].get<double>() <= q["value"].get<double>());
    if (q["value"].is_number() && q["upper"].is_number()) CHECK(q["value"].get<double>() <= q["upper"].get<double>());
  } else {
    CHECK(q["certified"] == false);
    CHECK_FALSE(q.contains("lower"));
    CHECK_FALSE(q.contains("upper"));
    CHECK(q["value"].is_null());
    CHECK(q.contains("note"));
  }
}

// The keys of a trajectory certificate (prove, certify --trajectory) and the
// rules between them: four named claims, the conclusion they give, the
// target, the schedule's keys, enclosures around their estimates.
void RequireTrajectoryCertificate(const nlohmann::json& t, bool leaderless) {
  INFO(t.dump().substr(0, 2000));
  REQUIRE(t["claims"].is_array());
  std::set<std::string> names;
  bool all_verified = true, any_refuted = false;
  for (const auto& c : t["claims"]) {
    names.insert(c["name"].get<std::string>());
    const std::string v = c["verdict"].get<std::string>();
    CHECK(kVerdicts.count(v) == 1);
    CHECK_FALSE(c["evidence"].get<std::string>().empty());
    all_verified = all_verified && v == "verified";
    any_refuted = any_refuted || v == "refuted";
  }
  CHECK(names == std::set<std::string>{"collision_avoided", "converges", "input_bounded", "input_c1"});
  CHECK(t["claims"].size() == 4);
  CHECK(t["conclusion"] == (all_verified ? "verified" : any_refuted ? "refuted" : "inconclusive"));
  CHECK(t["leaderless"] == leaderless);
  if (!leaderless) CHECK(t["retargeted"] == false);
  CHECK(t["target"] == (t["retargeted"] == true ? "p*'" : "p*"));
  CHECK(t["radius"].get<double>() >= 0);
  for (const char* k : {"min_distance", "peak_input", "peak_agent_input"}) RequireTubeValue(t[k]);
  if (t["schedule"] == "3") {
    CHECK(t["delta_at_T"].is_null());
    REQUIRE(t["basin"].is_object());
    for (const char* k : {"radius", "rate", "bh_kappa"}) {
      RequireTubeValue(t["basin"][k]);
      CHECK(t["basin"][k]["certified"] == t["basin"]["entered"]);
    }
  } else {
    CHECK(t["schedule"] == "23");
    CHECK(t["basin"].is_null());
    RequireTubeValue(t["delta_at_T"]);
  }
  // A verified claim rests on certified enclosures.
  for (const auto& c : t["claims"])
    if (c["name"] == "collision_avoided" && c["verdict"] == "verified") CHECK(t["min_distance"]["certified"] == true);
  CHECK(t["steps"].get<long>() >= 0);
  for (const auto& row : t["tube"]) {
    CHECK(row["s_lo"].get<double>() <= row["s_hi"].get<double>());
    for (const char* k : {"delta_norm", "min_distance", "input_norm"}) {
      REQUIRE(row[k].size() == 2);
      if (row[k][0].is_number() && row[k][1].is_number()) CHECK(row[k][0].get<double>() <= row[k][1].get<double>());
    }
  }
}

// The bounds "[lo, hi]" printed on the first line of `text` that starts with `label`.
bool PrintedEnclosure(const std::string& text, const std::string& label, double* lo, double* hi) {
  const size_t at = text.find("\n  " + label);
  if (at == std::string::npos) return false;
  const size_t open = text.find('[', at), end = text.find('\n', at + 1);
  if (open == std::string::npos || open > end) return false;
  return std::sscanf(text.c_str() + open, "[%lf, %lf]", lo, hi) == 2;
}

}  // namespace

TEST_CASE("prove: claims, conclusion and exit status keep the trajectory certificate's rules", "[cli][prove]") {
  struct Case {
    std::string args;
    bool leaderless;
  };
  for (const Case& c :
       {Case{Ex("cube.json"), true}, Case{Ex("six_robots.json"), false}, Case{Ex("cube.json") + " --T-bar 5", true},
        Case{Ex("six_robots.json") + " --radius 0.001", false}, Case{Ex("cube_leaders.json"), false}}) {
    INFO(c.args);
    const Run r = Exec("prove " + c.args + " --json");
    const nlohmann::json j = Json(r);
    CHECK(j["command"] == "prove");
    RequireTrajectoryCertificate(j, c.leaderless);
    CHECK(r.status == ExitOf(j["conclusion"].get<std::string>()));
    CHECK(j["timing"].contains("tube_s"));
    CHECK(j["timing"].contains("total_s"));
    CHECK(j["schedule"] == (j["gains"]["T_bar"].is_null() ? "3" : "23"));
    // The text says the same: each claim with its verdict, the target, the conclusion.
    const Run text = Exec("prove " + c.args);
    CHECK(text.status == r.status);
    for (const auto& claim : j["claims"])
      CHECK(text.out.find(claim["verdict"].get<std::string>() +
                          std::string(13 - claim["verdict"].get<std::string>().size(), ' ') +
                          claim["name"].get<std::string>()) != std::string::npos);
    CHECK(text.out.find("convergence target               " + j["target"].get<std::string>() +
                        (j["target"] == "p*" ? "," : " ")) != std::string::npos);
    CHECK(text.out.find("conclusion (trajectory certificate): " + j["conclusion"].get<std::string>()) !=
          std::string::npos);
    // A printed enclosure is the certified one rounded outward.
    double lo = 0, hi = 0;
    if (j["min_distance"]["certified"] == true && j["min_distance"]["lower"].is_number() &&
        j["min_distance"]["upper"].is_number()) {
      REQUIRE(PrintedEnclosure(text.out, "min_{t, i!=j}", &lo, &hi));
      CHECK(lo <= j["min_distance"]["lower"].get<double>());
      CHECK(hi >= j["min_distance"]["upper"].get<double>());
    }
  }
}

TEST_CASE("prove --radius: the box is echoed, and a box holds the single start", "[cli][prove]") {
  const nlohmann::json one = Json(Exec("prove " + Ex("six_robots.json") + " --json"));
  const nlohmann::json box = Json(Exec("prove " + Ex("six_robots.json") + " --radius 0.001 --json"));
  CHECK(one["radius"] == 0.0);
  CHECK(box["radius"] == 0.001);
  // The box contains p0: a certified band for the box encloses the single start's.
  for (const char* k : {"min_distance", "peak_input", "peak_agent_input"}) {
    if (one[k]["certified"] != true || box[k]["certified"] != true) continue;
    if (!one[k]["lower"].is_number() || !box[k]["lower"].is_number()) continue;
    INFO(k);
    // Both contain the single start's exact value, so they intersect.
    CHECK(box[k]["lower"].get<double>() <= one[k]["upper"].get<double>());
    CHECK(one[k]["lower"].get<double>() <= box[k]["upper"].get<double>());
  }
}

TEST_CASE("prove: bad flags are one-line errors naming the flag, exit 2", "[cli][prove]") {
  Scratch s;
  const std::string cube = Ex("cube.json");
  for (const char* bad :
       {"--radius -1", "--radius nan", "--radius inf", "--radius -inf", "--radius abc", "--radius 1e999", "--order 3",
        "--order 25", "--order x", "--s-max nan", "--basin-loss -1", "--basin-loss nan"}) {
    const std::string flag = std::string(bad).substr(0, std::string(bad).find(' '));
    const RunErr r = ExecIn(s, s.dir, std::string("prove ") + cube + " " + bad);
    INFO(bad);
    RequireRefused(r, flag, flag);
    CHECK(r.out.empty());
  }
  RequireRefused(ExecIn(s, s.dir, "prove " + cube + " --normalize"), "--normalize", "--normalize");
  RequireRefused(ExecIn(s, s.dir, "prove " + cube + " --b -1"), "gains.b", "must be a finite number > 0");
  RequireRefused(ExecIn(s, s.dir, "prove " + s.dir + "/none.json"), "none.json", "cannot read");
}

TEST_CASE("prove --help answers what is proven, for which starts, and to which target", "[cli][prove]") {
  const Run h = Exec("prove --help");
  CHECK(h.status == 0);
  for (const char* s : {"--radius", "--json", "--order", "--s-max", "--basin-loss", "--a", "--T-bar", "--gamma",
                        "--spectrum-path", "collision_avoided", "converges", "input_bounded", "input_c1",
                        "p*' = centroid(p0) + (s0/s*)(p* - centroid(p*))", "leaders stay as written", "Exit status"})
    CHECK(h.out.find(s) != std::string::npos);
  CHECK(Exec("--help").out.find("prove") != std::string::npos);
}

TEST_CASE("certify --trajectory: the trajectory certificate as one more section; certify's exit status",
          "[cli][prove]") {
  for (const char* name : {"cube.json", "six_robots.json"}) {
    INFO(name);
    const Run plain = Exec(std::string("certify ") + Ex(name) + " --json");
    const Run with = Exec(std::string("certify ") + Ex(name) + " --trajectory --radius 0.001 --json");
    CHECK(with.status == plain.status);
    nlohmann::json a = Json(plain), b = Json(with);
    REQUIRE(b.contains("trajectory"));
    RequireTrajectoryCertificate(b["trajectory"], a["mode"] == "leaderless");
    CHECK(b["trajectory"]["radius"] == 0.001);
    CHECK(b["timing"].contains("trajectory_s"));
    CHECK_FALSE(b["trajectory"].contains("timing"));
    // Everything else is certify's own object.
    b.erase("trajectory");
    a.erase("timing");
    b.erase("timing");
    CHECK(a == b);
    const Run text = Exec(std::string("certify ") + Ex(name) + " --trajectory");
    CHECK(text.out.find("Theorem") == 0);
    CHECK(text.out.find("trajectory certificate") != std::string::npos);
  }
  Scratch s;
  const std::string cube = Ex("cube.json");
  RequireRefused(ExecIn(s, s.dir, "certify " + cube + " --trajectory --normalize"), "--trajectory", "--normalize");
  RequireRefused(ExecIn(s, s.dir, "certify " + cube + " --trajectory --retarget"), "--trajectory", "--retarget");
  RequireRefused(ExecIn(s, s.dir, "certify " + cube + " --radius 0.1"), "--radius", "--trajectory");
  RequireRefused(ExecIn(s, s.dir, "certify " + cube + " --trajectory --radius -1"), "--radius", "--radius");
}
