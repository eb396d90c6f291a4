// Tests of lib/formation_io.h: every rule of the formation file format (issue 2,
// item 3) gives an InputError whose message names the source, the key and the rule.
#include "lib/formation_io.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "lib/errors.h"
#include "lib/sha256.h"

using bearing_cert::Formation;
using bearing_cert::FormationToJson;
using bearing_cert::InputError;
using bearing_cert::ParseFormation;
using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;
using Catch::Matchers::Equals;
using Catch::Matchers::StartsWith;
using nlohmann::json;

namespace {

// A valid leader-follower triangle-plus-one in R², every optional key present.
json Base() {
  return json::parse(R"({
    "name": "base",
    "dimension": 2,
    "target": [[0, 0], [2, 0], [0, 2], [2, 2]],
    "edges": [[0, 1], [0, 2], [1, 3], [2, 3], [0, 3]],
    "leaders": [0, 1],
    "initial": [[0, 0], [2, 0], [0.25, 2], [2, 1.75]],
    "gains": {"a": 0.5, "b": 2, "h": 3, "T": 4, "T_bar": 5},
    "gamma": 0.25
  })");
}

Formation Parse(const json& j) { return ParseFormation(j.dump(), "in.json"); }

// The message of the InputError thrown for j (fails the test if none).
std::string ErrorOf(const std::string& text) {
  try {
    ParseFormation(text, "in.json");
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("wrong exception type: " << e.what());
  }
  FAIL("no InputError for: " << text);
  return "";
}
std::string ErrorOfJson(const json& j) { return ErrorOf(j.dump()); }

}  // namespace

TEST_CASE("a valid file parses into the formation it describes", "[lib][formation_io]") {
  const Formation f = Parse(Base());
  CHECK(f.name == "base");
  CHECK(f.d == 2);
  CHECK(f.n() == 4);
  CHECK(f.m() == 5);
  REQUIRE(f.target.size() == 8);
  CHECK(f.target[2] == 2.0);  // agent 1 = (2, 0)
  CHECK(f.target[5] == 2.0);  // agent 2 = (0, 2)
  CHECK(f.edges[4].i == 0);
  CHECK(f.edges[4].j == 3);
  CHECK(f.leaders == std::vector<int>{0, 1});
  REQUIRE(f.initial);
  CHECK((*f.initial)[4] == 0.25);
  CHECK(*f.gains.a == 0.5);
  CHECK(*f.gains.T_bar == 5.0);
  CHECK(*f.gamma == 0.25);
}

TEST_CASE("optional keys may be absent; leaders are sorted", "[lib][formation_io]") {
  json j = Base();
  j.erase("name");
  j.erase("initial");
  j.erase("gains");
  j.erase("gamma");
  j["leaders"] = {1, 0};
  const Formation f = Parse(j);
  CHECK(f.name.empty());
  CHECK(!f.initial);
  CHECK(!f.gains.a);
  CHECK(!f.gamma);
  CHECK(f.leaders == std::vector<int>{0, 1});
  j.erase("leaders");
  CHECK_FALSE(Parse(j).leader_follower());
}

TEST_CASE("a disconnected graph is not an input error", "[lib][formation_io]") {
  json j = Base();
  j.erase("leaders");
  j.erase("initial");
  j["edges"] = {{0, 1}, {2, 3}};
  CHECK(Parse(j).m() == 2);
}

TEST_CASE("FormationToJson round-trips through ParseFormation", "[lib][formation_io]") {
  json j = Base();
  // 0.1 is not exactly representable: the round trip must keep the exact double.
  j["target"][3] = {0.1, 2.3};
  j["initial"][3] = {0.1, 2.3};
  const Formation f = Parse(j);
  const Formation g = ParseFormation(FormationToJson(f), "round-trip");
  CHECK(g.target == f.target);
  CHECK(*g.initial == *f.initial);
  CHECK(g.leaders == f.leaders);
  REQUIRE(g.m() == f.m());
  for (int k = 0; k < f.m(); ++k) {
    CHECK(g.edges[k].i == f.edges[k].i);
    CHECK(g.edges[k].j == f.edges[k].j);
  }
  CHECK(*g.gains.b == *f.gains.b);
  CHECK(*g.gains.T_bar == *f.gains.T_bar);
  CHECK(*g.gamma == *f.gamma);
}

TEST_CASE("malformed JSON names the position", "[lib][formation_io][bad_input]") {
  SECTION("truncated object") {
    const std::string m = ErrorOf("{\n  \"dimension\": 2,\n  \"target\": [[0, 0]");
    CHECK_THAT(m, Contains("in.json:") && Contains("malformed JSON"));
  }
  SECTION("trailing garbage, line and column") {
    const std::string m = ErrorOf("{\"dimension\": 2}\nxyz");
    CHECK_THAT(m, Contains("in.json:2:") && Contains("malformed JSON"));
  }
  SECTION("NaN is not JSON") { CHECK_THAT(ErrorOf("{\"dimension\": NaN}"), Contains("malformed JSON")); }
  SECTION("empty file") { CHECK_THAT(ErrorOf("  \n"), Contains("empty")); }
  SECTION("deep nesting is refused before parsing") {
    CHECK_THAT(ErrorOf(std::string(100, '[') + std::string(100, ']')), Contains("nested deeper"));
  }
  SECTION("top level must be an object") {
    CHECK_THAT(ErrorOf("[1, 2]"), Contains("(top level)") && Contains("object"));
  }
}

TEST_CASE("wrong types name the key", "[lib][formation_io][bad_input]") {
  json j = Base();
  SECTION("dimension") {
    j["dimension"] = "2";
    CHECK_THAT(ErrorOfJson(j), Contains("dimension") && Contains("integer"));
  }
  SECTION("dimension not an integer") {
    j["dimension"] = 2.5;
    CHECK_THAT(ErrorOfJson(j), Contains("dimension") && Contains("2.5") && Contains("integer"));
  }
  SECTION("name") {
    j["name"] = 7;
    CHECK_THAT(ErrorOfJson(j), Contains("name") && Contains("string"));
  }
  SECTION("target") {
    j["target"] = "square";
    CHECK_THAT(ErrorOfJson(j), Contains("target") && Contains("array"));
  }
  SECTION("target coordinate") {
    j["target"][2][1] = "2";
    CHECK_THAT(ErrorOfJson(j), Contains("target[2][1]") && Contains("number"));
  }
  SECTION("target row") {
    j["target"][1] = 3;
    CHECK_THAT(ErrorOfJson(j), Contains("target[1]") && Contains("array"));
  }
  SECTION("edges") {
    j["edges"] = json::object();
    CHECK_THAT(ErrorOfJson(j), Contains("edges") && Contains("array"));
  }
  SECTION("edge not a pair") {
    j["edges"][1] = {0, 1, 2};
    CHECK_THAT(ErrorOfJson(j), Contains("edges[1]") && Contains("pair"));
  }
  SECTION("edge index not an integer") {
    j["edges"][2] = {1, 2.5};
    CHECK_THAT(ErrorOfJson(j), Contains("edges[2][1]") && Contains("integer"));
  }
  SECTION("leaders") {
    j["leaders"] = 0;
    CHECK_THAT(ErrorOfJson(j), Contains("leaders") && Contains("array"));
  }
  SECTION("gains") {
    j["gains"] = {1, 2};
    CHECK_THAT(ErrorOfJson(j), Contains("gains") && Contains("object"));
  }
  SECTION("gain value") {
    j["gains"]["b"] = "big";
    CHECK_THAT(ErrorOfJson(j), Contains("gains.b") && Contains("number"));
  }
  SECTION("gamma") {
    j["gamma"] = {0.1};
    CHECK_THAT(ErrorOfJson(j), Contains("gamma") && Contains("number"));
  }
  SECTION("unknown key") {
    j["targets"] = 1;
    CHECK_THAT(ErrorOfJson(j), Contains("targets") && Contains("unknown key"));
  }
  SECTION("unknown gain") {
    j["gains"]["c"] = 1;
    CHECK_THAT(ErrorOfJson(j), Contains("gains.c") && Contains("unknown key"));
  }
}

TEST_CASE("missing required keys are named", "[lib][formation_io][bad_input]") {
  for (const char* key : {"target", "edges"}) {
    json j = Base();
    j.erase(key);
    CHECK_THAT(ErrorOfJson(j), Contains(std::string(key) + ": is missing"));
  }
}

TEST_CASE("rows must match the dimension and the number of agents", "[lib][formation_io][bad_input]") {
  json j = Base();
  SECTION("target row too short") {
    j["target"][3] = {2};
    CHECK_THAT(ErrorOfJson(j), Contains("target[3]") && Contains("1 numbers") && Contains("dimension = 2"));
  }
  SECTION("target row too long") {
    j["target"][0] = {0, 0, 0};
    CHECK_THAT(ErrorOfJson(j), Contains("target[0]") && Contains("3 numbers"));
  }
  SECTION("initial row wrong length") {
    j["initial"][2] = {0.25, 2, 1};
    CHECK_THAT(ErrorOfJson(j), Contains("initial[2]") && Contains("dimension = 2"));
  }
  SECTION("initial has the wrong number of rows") {
    j["initial"].erase(3);
    CHECK_THAT(ErrorOfJson(j), Contains("initial") && Contains("3 rows") && Contains("(4)"));
  }
}

TEST_CASE("numbers must be finite", "[lib][formation_io][bad_input]") {
  // JSON has no NaN/Infinity literals; an overflowing literal is the way to
  // write an infinite number. It must be refused, never become inf.
  json j = Base();
  std::string text = j.dump();
  const std::string from = "[2,2]]";  // last target row
  REQUIRE(text.find(from) != std::string::npos);
  text.replace(text.find(from), from.size(), "[2,1e400]]");
  const std::string m = ErrorOf(text);
  CHECK_THAT(m, Contains("in.json"));
  CHECK_THAT(m, Contains("1e400"));
  SECTION("an infinite gain") {
    std::string t2 = j.dump();
    const std::string g = "\"b\":2";
    REQUIRE(t2.find(g) != std::string::npos);
    t2.replace(t2.find(g), g.size(), "\"b\":-1e999");
    CHECK_THAT(ErrorOf(t2), Contains("1e999"));
  }
}

TEST_CASE("indices must be in range", "[lib][formation_io][bad_input]") {
  json j = Base();
  SECTION("edge index too large") {
    j["edges"][3] = {2, 4};
    CHECK_THAT(ErrorOfJson(j),
               Contains("edges[3]") && Contains("agent index 4 is out of range") && Contains("0 <= i < 4"));
  }
  SECTION("negative edge index") {
    j["edges"][0] = {-1, 1};
    CHECK_THAT(ErrorOfJson(j), Contains("edges[0]") && Contains("-1 is out of range"));
  }
  SECTION("leader index") {
    j["leaders"] = {0, 9};
    CHECK_THAT(ErrorOfJson(j), Contains("leaders[1]") && Contains("out of range"));
  }
}

TEST_CASE("self and duplicate edges are refused", "[lib][formation_io][bad_input]") {
  json j = Base();
  SECTION("self edge") {
    j["edges"][1] = {2, 2};
    CHECK_THAT(ErrorOfJson(j), Contains("edges[1]") && Contains("self edge"));
  }
  SECTION("duplicate in the same orientation") {
    j["edges"].push_back({0, 1});
    CHECK_THAT(ErrorOfJson(j), Contains("edges[5]") && Contains("duplicates"));
  }
  SECTION("duplicate in the opposite orientation") {
    j["edges"].push_back({3, 1});
    CHECK_THAT(ErrorOfJson(j), Contains("edges[5]") && Contains("[3,1]") && Contains("duplicates"));
  }
}

TEST_CASE("an edge whose agents coincide has no bearing", "[lib][formation_io][bad_input]") {
  json j = Base();
  SECTION("in the target") {
    j["target"][3] = {2, 0};  // agent 3 on top of agent 1, edge [1, 3]
    CHECK_THAT(ErrorOfJson(j), Contains("edges[2]") && Contains("coincide") && Contains("agents 1 and 3"));
  }
  SECTION("agent 3 on top of agent 2, joined by edge [2, 3]") {
    j["target"][3] = {0, 2};
    CHECK_THAT(ErrorOfJson(j), Contains("edges[3]") && Contains("coincide"));
  }
  SECTION("in the initial condition") {
    j["initial"][3] = {0.25, 2};  // on top of agent 2, edge [2, 3]
    CHECK_THAT(ErrorOfJson(j), Contains("initial") && Contains("coincide") && Contains("edges[3]"));
  }
}

TEST_CASE("agents, leaders and dimension have lower bounds", "[lib][formation_io][bad_input]") {
  json j = Base();
  SECTION("one agent") {
    j = json::parse(R"({"dimension": 2, "target": [[0, 0]], "edges": []})");
    CHECK_THAT(ErrorOfJson(j), Contains("target") && Contains("at least 2 agents"));
  }
  SECTION("zero agents") {
    j = json::parse(R"({"dimension": 3, "target": [], "edges": []})");
    CHECK_THAT(ErrorOfJson(j), Contains("at least 2 agents"));
  }
  SECTION("dimension 1") {
    j["dimension"] = 1;
    CHECK_THAT(ErrorOfJson(j), Contains("dimension") && Contains(">= 2"));
  }
  SECTION("one leader") {
    j["leaders"] = {0};
    CHECK_THAT(ErrorOfJson(j), Contains("leaders") && Contains("at least 2"));
  }
  SECTION("a leader listed twice counts once") {
    j["leaders"] = {0, 0};
    CHECK_THAT(ErrorOfJson(j), Contains("leaders[1]") && Contains("twice"));
  }
  SECTION("no follower left") {
    j["leaders"] = {0, 1, 2, 3};
    CHECK_THAT(ErrorOfJson(j), Contains("leaders") && Contains("follower"));
  }
  SECTION("a leader must start at its target") {
    j["initial"][1] = {2, 0.5};
    CHECK_THAT(ErrorOfJson(j), Contains("initial[1]") && Contains("leader 1"));
  }
}

TEST_CASE("gains and gamma must be positive; T_bar must exceed T", "[lib][formation_io][bad_input]") {
  for (const char* key : {"a", "b", "h", "T", "T_bar"}) {
    for (double bad : {0.0, -1.0}) {
      json j = Base();
      j["gains"][key] = bad;
      INFO(key << " = " << bad);
      CHECK_THAT(ErrorOfJson(j), Contains(std::string("gains.") + key) && Contains("> 0"));
    }
  }
  json j = Base();
  SECTION("gamma zero") {
    j["gamma"] = 0;
    CHECK_THAT(ErrorOfJson(j), Contains("gamma") && Contains("> 0"));
  }
  SECTION("T_bar equal to T") {
    j["gains"]["T_bar"] = 4;
    CHECK_THAT(ErrorOfJson(j), Contains("gains.T_bar") && Contains("greater than gains.T"));
  }
  SECTION("T_bar below T") {
    j["gains"]["T_bar"] = 3.5;
    CHECK_THAT(ErrorOfJson(j), Contains("gains.T_bar") && Contains("3.5") && Contains("greater than gains.T"));
  }
  SECTION("T_bar without T") {
    j["gains"].erase("T");
    CHECK_THAT(ErrorOfJson(j), Contains("gains.T_bar") && Contains("gains.T"));
  }
}

TEST_CASE("LoadFormation reports unreadable paths", "[lib][formation_io][bad_input]") {
  CHECK_THROWS_AS(bearing_cert::LoadFormation("/nonexistent/file.json"), InputError);
  CHECK_THROWS_WITH(bearing_cert::LoadFormation("/"), Contains("directory"));
  CHECK_NOTHROW(bearing_cert::LoadFormation(std::string(BC_SOURCE_DIR) + "/examples/cube.json"));
}

namespace {

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

// A named pipe in the current directory that a thread fills with `bytes`
// (opening it for writing blocks until the reader opens it). SIGPIPE is
// ignored meanwhile: a reader that stops early must not kill the test.
struct Fifo {
  std::string path;
  std::thread writer;
  void (*old_sigpipe)(int) = std::signal(SIGPIPE, SIG_IGN);
  explicit Fifo(const std::string& bytes) {
    path = "bc_formation_io_fifo_" + std::to_string(::getpid());
    std::remove(path.c_str());
    REQUIRE(::mkfifo(path.c_str(), 0600) == 0);
    writer = std::thread([p = path, bytes] { std::ofstream(p, std::ios::binary) << bytes; });
  }
  ~Fifo() {
    writer.join();
    std::remove(path.c_str());
    std::signal(SIGPIPE, old_sigpipe);
  }
};

}  // namespace

TEST_CASE("LoadSource hashes exactly the bytes it parses", "[lib][formation_io]") {
  const std::string cube = std::string(BC_SOURCE_DIR) + "/examples/cube.json";
  const std::string bytes = FileBytes(cube);
  REQUIRE(!bytes.empty());
  SECTION("a regular file") {
    const bearing_cert::Source s = bearing_cert::LoadSource(cube);
    CHECK(s.path == cube);
    CHECK(s.sha256 == bearing_cert::Sha256Hex(bytes));
    CHECK(s.sha256.size() == 64);
    CHECK(s.formation.n() == 8);
    CHECK(FormationToJson(s.formation) == FormationToJson(bearing_cert::LoadFormation(cube)));
  }
  SECTION("a named pipe, which can be read only once") {
    bearing_cert::Source s;
    {
      Fifo fifo(bytes);
      s = bearing_cert::LoadSource(fifo.path);
    }
    CHECK(s.sha256 == bearing_cert::Sha256Hex(bytes));
    CHECK(s.sha256 != bearing_cert::Sha256Hex(""));
    CHECK(s.formation.n() == 8);
    CHECK(s.formation.name == bearing_cert::LoadFormation(cube).name);
  }
  SECTION("a pipe longer than the limit is refused while it is read") {
    bearing_cert::FormationLimits limits;
    limits.max_file_bytes = 100;
    Fifo fifo(bytes);
    CHECK_THROWS_WITH(bearing_cert::LoadSource(fifo.path, limits), Contains("is larger than 100 bytes"));
  }
  SECTION("an empty pipe is the empty-file error, not a hash of nothing") {
    Fifo fifo("");
    CHECK_THROWS_WITH(bearing_cert::LoadSource(fifo.path), Contains("the file is empty"));
  }
}

TEST_CASE("coordinates are bounded so squared distances stay finite", "[lib][formation_io][bad_input]") {
  json j = Base();
  SECTION("a huge target coordinate") {
    j["target"][2][0] = 1e151;
    CHECK_THAT(ErrorOfJson(j), Contains("target[2][0]") && Contains("1e150"));
  }
  SECTION("a huge initial coordinate") {
    j["initial"][2][1] = -2e150;
    CHECK_THAT(ErrorOfJson(j), Contains("initial[2][1]") && Contains("1e150"));
  }
  SECTION("1e150 itself is allowed") {
    j.erase("leaders");
    j.erase("initial");
    j["target"][3] = {1e150, -1e150};
    CHECK(Parse(j).target[6] == 1e150);
  }
  SECTION("an edge shorter than 1e-140") {
    j.erase("initial");
    j["target"][3] = {2, 1e-141};  // edge [1, 3] has length 1e-141
    CHECK_THAT(ErrorOfJson(j), Contains("edges[2]") && Contains("1e-140"));
  }
}

TEST_CASE("a key repeated in an object is refused at every depth, with its position",
          "[lib][formation_io][bad_input]") {
  const std::string head = "{\n  \"dimension\": 2,\n  \"target\": [[0, 0], [1, 0], [0, 1]],\n";
  SECTION("two edges at the top level: the second one is named, line and column") {
    const std::string m = ErrorOf(head + "  \"edges\": [[0, 1], [1, 2], [0, 2]],\n  \"edges\": [[0, 1]]\n}");
    CHECK_THAT(m, Contains("in.json:5:3: edges: duplicate key"));
    CHECK(m.find('\n') == std::string::npos);
  }
  SECTION("a repeated gain") {
    const std::string m =
        ErrorOf(head + "  \"edges\": [[0, 1], [1, 2], [0, 2]],\n  \"gains\": {\"a\": 1, \"b\": 2, \"a\": 3}\n}");
    CHECK_THAT(m, Contains("in.json:5:29: gains.a: duplicate key"));
  }
  SECTION("the same value twice is still a duplicate") {
    CHECK_THAT(ErrorOf(R"({"dimension": 2, "dimension": 2, "target": [[0, 0], [1, 0]], "edges": [[0, 1]]})"),
               Contains("in.json:1:18: dimension: duplicate key"));
  }
  SECTION("escapes are decoded before comparing") {
    CHECK_THAT(ErrorOf(R"({"gamma": 1, "g\u0061mma": 2})"), Contains(":1:14: gamma: duplicate key"));
  }
  SECTION("duplicates are refused before the keys are checked") {
    // Inside a value no formation key allows, and under an unknown key.
    CHECK_THAT(ErrorOf(R"({"target": [[0, 0], {"x": 1, "x": 2}]})"), Contains("target[1].x: duplicate key"));
    CHECK_THAT(ErrorOf(R"({"extra": {"a": {"b": 1, "c": [], "b": 2}}})"), Contains("extra.a.b: duplicate key"));
  }
  SECTION("a key containing a newline is shown escaped, on one line") {
    const std::string m = ErrorOf("{\"a\\nb\": 1, \"a\\nb\": 2}");
    CHECK_THAT(m, Contains("\"a\\nb\": duplicate key"));
    CHECK(m.find('\n') == std::string::npos);
    const std::string u = ErrorOf("{\"dimension\": 2, \"x\\ny\": 1}");
    CHECK_THAT(u, Contains("\"x\\ny\": unknown key"));
    CHECK(u.find('\n') == std::string::npos);
  }
  SECTION("equal keys in different objects are fine") {
    CHECK_NOTHROW(ParseFormation(R"({"dimension": 2, "target": [[0, 0], [1, 0]], "edges": [[0, 1]],
                                    "gains": {"a": 1, "b": 2, "h": 3, "T": 4}, "gamma": 0.5})",
                                 "in.json"));
    // Keys are strings in arrays, not duplicates.
    CHECK_THAT(ErrorOf(R"({"dimension": 2, "target": [[0, 0], [1, 0]], "edges": [[0, 1]], "name": "edges",
                           "leaders": ["edges", "edges"]})"),
               Contains("leaders[0]") && Contains("integer"));
  }
}

// Issue 13: "dimension" may be omitted; it is then the length of target's rows.
TEST_CASE("dimension is inferred from target's rows when it is absent", "[lib][formation_io]") {
  SECTION("planar and spatial") {
    json j = Base();
    j.erase("dimension");
    const Formation f = Parse(j);
    CHECK(f.d == 2);
    CHECK(f.n() == 4);
    CHECK(FormationToJson(f) == FormationToJson(Parse(Base())));
    const Formation cube = ParseFormation(R"({"target": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
                                             "edges": [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]})",
                                          "in.json");
    CHECK(cube.d == 3);
    CHECK(cube.n() == 4);
    CHECK(cube.m() == 6);
    // The serialisation states the dimension.
    CHECK(json::parse(FormationToJson(cube))["dimension"] == 3);
  }
  SECTION("only target and edges is a valid file for check") {
    const Formation f =
        ParseFormation(R"({"target": [[0, 0], [1, 0], [0, 1]], "edges": [[0, 1], [1, 2], [0, 2]]})", "in.json");
    CHECK(f.d == 2);
    CHECK(!f.initial);
    CHECK(!f.gains.a);
  }
  SECTION("rows that disagree: the first one that differs is named") {
    json j = Base();
    j.erase("dimension");
    j["target"][2] = {0, 2, 1};
    j["target"][3] = {2};
    const std::string m = ErrorOfJson(j);
    CHECK(m.rfind("in.json: target[2]: [0,2,1]: has 3 numbers but target[0] has 2: give \"dimension\" or make the rows "
                  "agree",
                  0) == 0);
    CHECK_THAT(m, Contains("; and 1 more: target[3]: has 1 numbers but target[0] has 2"));
  }
  SECTION("a given dimension keeps its own message") {
    json j = Base();
    j["target"][1] = {2, 0, 0};
    CHECK_THAT(ErrorOfJson(j), Contains("in.json: target[1]: [2,0,0]: has 3 numbers: must have dimension = 2"));
  }
  SECTION("the dimension comes from the first row that is an array") {
    json j = Base();
    j.erase("dimension");
    j["target"][0] = 5;
    CHECK_THAT(ErrorOfJson(j), StartsWith("in.json: target[0]: 5: must be an array of 2 numbers"));
  }
  SECTION("initial rows are checked against the inferred dimension") {
    json j = Base();
    j.erase("dimension");
    j["initial"][2] = {0.25, 2, 0};
    CHECK_THAT(ErrorOfJson(j), StartsWith("in.json: initial[2]: [0.25,2,0]: has 3 numbers: must have dimension = 2"));
  }
  SECTION("an inferred dimension obeys the dimension's rules") {
    CHECK_THAT(ErrorOf(R"({"target": [[0], [1]], "edges": [[0, 1]]})"),
               StartsWith("in.json: dimension: is missing and target[0] has 1 numbers: must be an integer >= 2"));
    json j = json::parse(R"({"edges": [[0, 1]]})");
    j["target"] = {std::vector<double>(65, 0.0), std::vector<double>(65, 1.0)};
    CHECK_THAT(ErrorOfJson(j),
               StartsWith("in.json: dimension: is missing and target[0] has 65 numbers: must be <= 64"));
  }
  SECTION("nothing to infer from: target's own errors") {
    CHECK_THAT(ErrorOf(R"({"target": [], "edges": []})"),
               StartsWith("in.json: target: []: must have at least 2 agents"));
    CHECK_THAT(ErrorOf(R"({"edges": [[0, 1]]})"), StartsWith("in.json: target: is missing"));
    CHECK_THAT(ErrorOf(R"({"target": {"a": 1}, "edges": [[0, 1]]})"),
               StartsWith("in.json: target: {\"a\":1}: must be an array of rows, each of d numbers"));
  }
}

// Issue 13: all the errors of a file at once, on one line.
TEST_CASE("independent errors are reported together on one line", "[lib][formation_io][bad_input]") {
  SECTION("the first in full, then '; and N more: KEY: RULE; ...'") {
    json j = Base();
    j["target"][1] = {2, "x"};
    j["edges"][1] = {0, 9};
    j["edges"][3] = {2, 2};
    j["leaders"] = {0, 0};
    j["gains"]["a"] = -1;
    j["gains"]["h"] = "5";
    j["gamma"] = 0;
    const std::string m = ErrorOfJson(j);
    CHECK(m ==
          "in.json: target[1][1]: \"x\": must be a number; and 6 more: "
          "edges[1]: agent index 9 is out of range: indices are 0-based, 0 <= i < 4; "
          "edges[3]: is a self edge: an edge must join two different agents; "
          "leaders[1]: is listed twice; gains.a: must be > 0; gains.h: must be a number; gamma: must be > 0");
    CHECK(m.find('\n') == std::string::npos);
  }
  SECTION("a file with one error reads as before") {
    json j = Base();
    j["gamma"] = -0.5;
    CHECK(ErrorOfJson(j) == "in.json: gamma: -0.5: must be > 0");
  }
  SECTION("every unknown key, every bad row, every bad edge") {
    json j = Base();
    j["x"] = 1;
    j["y"] = 2;
    j["initial"][0] = {0, 0, 0};
    j["initial"][3] = "far";
    j["edges"].push_back({0, 1});
    j["edges"].push_back({3, 0});
    const std::string m = ErrorOfJson(j);
    CHECK_THAT(m, StartsWith("in.json: x: unknown key"));
    CHECK_THAT(m, Contains("; and 5 more: y: unknown key"));
    CHECK_THAT(m, Contains("; edges[5]: duplicates an earlier edge: list each undirected edge once; edges[6]: "
                           "duplicates an earlier edge"));
    CHECK_THAT(m, Contains("; initial[0]: has 3 numbers: must have dimension = 2; initial[3]: must be an array of 2 "
                           "numbers"));
  }
  SECTION("errors that follow from an earlier one are not reported") {
    json j = Base();
    j["dimension"] = "2";  // rows cannot be checked against it: no row errors
    CHECK(ErrorOfJson(j) == "in.json: dimension: \"2\": must be an integer");
    j = Base();
    j["target"] = "square";  // no number of agents: no index is out of range
    CHECK(ErrorOfJson(j) == "in.json: target: \"square\": must be an array of rows, each of 2 numbers");
    j = Base();
    j["edges"][0] = {1.5, 9};  // one error per edge: the first rule it breaks
    CHECK(ErrorOfJson(j) == "in.json: edges[0][0]: 1.5: must be an integer");
    j = Base();
    j["gains"]["T"] = -1;  // T_bar > T is not checked against a bad T
    CHECK(ErrorOfJson(j) == "in.json: gains.T: -1: must be > 0");
  }
  SECTION("an edge is checked against the rows of target that are valid") {
    json j = Base();
    j["target"][0] = {0, "x"};
    j["target"][3] = {0, 2};  // agent 3 on top of agent 2, edge [2, 3]
    const std::string m = ErrorOfJson(j);
    CHECK_THAT(m, StartsWith("in.json: target[0][1]: \"x\": must be a number; and 1 more: edges[3]: joins agents 2 "
                             "and 3 that coincide in target"));
  }
  SECTION("at most max_errors, then '...'") {
    json j = Base();
    j.erase("leaders");
    j.erase("initial");
    for (int k = 0; k < 30; ++k) j["edges"].push_back({0, 10 + k});
    bearing_cert::FormationLimits limits;
    std::string m;
    try {
      ParseFormation(j.dump(), "in.json", limits);
    } catch (const InputError& e) {
      m = e.what();
    }
    CHECK_THAT(m, StartsWith("in.json: edges[5]: [0,10]: agent index 10 is out of range"));
    CHECK_THAT(m, Contains("; and 19 more: edges[6]: agent index 11 is out of range"));
    CHECK_THAT(m, EndsWith("edges[24]: agent index 29 is out of range: indices are 0-based, 0 <= i < 4; ..."));
    limits.max_errors = 2;
    CHECK_THROWS_WITH(ParseFormation(j.dump(), "in.json", limits),
                      EndsWith("; and 1 more: edges[6]: agent index 11 is out of range: indices are 0-based, "
                               "0 <= i < 4; ..."));
    limits.max_errors = 1;
    CHECK_THROWS_WITH(ParseFormation(j.dump(), "in.json", limits),
                      Equals("in.json: edges[5]: [0,10]: agent index 10 is out of range: indices are 0-based, "
                             "0 <= i < 4; ..."));
  }
  SECTION("a size limit stops at once, with the errors before it") {
    bearing_cert::FormationLimits limits;
    limits.max_edges = 2;
    json j = Base();
    j["gamma"] = "wide";  // reported after the edges: not reached
    j["name"] = 1;
    CHECK_THROWS_WITH(ParseFormation(j.dump(), "in.json", limits),
                      Equals("in.json: name: 1: must be a string; and 1 more: edges: has 5 entries: at most 2 are "
                             "supported"));
  }
}
