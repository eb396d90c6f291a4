// End-to-end tests of the bearing-cert CLI on the bundled formations.
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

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

void RequireEnclosed(const nlohmann::json& q) {
  REQUIRE(q.contains("value"));
  REQUIRE(q["lower"].is_number());
  REQUIRE(q["upper"].is_number());
  CHECK(q["lower"].get<double>() <= q["value"].get<double>());
  CHECK(q["value"].get<double>() <= q["upper"].get<double>());
}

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
  CHECK(j["rigid"] == "verified");
  CHECK(!j.contains("lambda_min_ff"));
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
  CHECK(j["rigid"] == "refuted");
  CHECK(j["rigidity"]["flex"].size() == 24);
  CHECK(j["rank"]["value"].get<int>() < 20);
  CHECK(j["lambda_d2"]["lower"].get<double>() == 0.0);
}

TEST_CASE("check on the six robots: leader-follower keys", "[cli]") {
  auto j = Json(Exec("check " + Ex("six_robots.json") + " --json"));
  CHECK(j["mode"] == "leader-follower");
  CHECK(j["rigid"] == "verified");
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
  CHECK(t.out.rfind("Theorem 2: verified", 0) == 0);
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
  CHECK(Json(c)["rigid"] == "refuted");
}
