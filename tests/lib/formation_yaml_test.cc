// Tests of YAML formation files (lib/formation_io.h ParseFormationYaml and
// lib/internal/yaml_to_json.h, issue 13 item 3): the same schema and the same
// messages as JSON apart from the source position, and every YAML hazard
// (aliases, merge keys, tags, non-string and repeated keys, several
// documents, deep nesting, non-finite numbers) refused in one line.
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "lib/errors.h"
#include "lib/formation_io.h"
#include "lib/internal/strict_json.h"
#include "lib/internal/yaml_to_json.h"
#include "lib/sha256.h"

namespace fs = std::filesystem;
using bearing_cert::Formation;
using bearing_cert::FormationToJson;
using bearing_cert::InputError;
using bearing_cert::ParseFormation;
using bearing_cert::ParseFormationYaml;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using nlohmann::json;

namespace {

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

// The InputError message of parsing text as YAML ("" and a failed check if it parses).
std::string YamlError(const std::string& text, const bearing_cert::FormationLimits& limits = {}) {
  try {
    ParseFormationYaml(text, "in.yaml", limits);
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.find('\n') == std::string::npos);
    return m;
  } catch (const std::exception& e) {
    FAIL("wrong exception type: " << e.what());
  }
  FAIL("no InputError for: " << text);
  return "";
}

std::string JsonError(const std::string& text) {
  try {
    ParseFormation(text, "in.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A JSON value written as block-style YAML: mappings and sequences of
// collections as indented blocks, sequences of scalars in flow style, keys and
// strings double-quoted (JSON's escapes are YAML's), numbers as JSON writes
// them (so 2.0 stays a float and 2 an integer under the core schema).
bool Inline(const json& v) {
  if (!v.is_structured() || v.empty()) return true;
  if (v.is_object()) return false;
  for (const json& x : v)
    if (x.is_structured()) return false;
  return true;
}
std::string Flow(const json& v) {
  if (v.is_array()) {
    std::string s = "[";
    for (size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + Flow(v[k]);
    return s + "]";
  }
  if (v.is_object()) return v.empty() ? "{}" : v.dump();
  if (v.is_null()) return "null";
  return v.dump();
}
void Block(const json& v, int indent, std::string* out) {
  const std::string pad(static_cast<size_t>(indent), ' ');
  auto entry = [&](const std::string& head, const json& x) {
    if (Inline(x)) {
      *out += pad + head + " " + Flow(x) + "\n";
    } else {
      *out += pad + head + "\n";
      Block(x, indent + 2, out);
    }
  };
  if (v.is_object())
    for (auto it = v.begin(); it != v.end(); ++it) entry(json(it.key()).dump() + ":", it.value());
  else
    for (const json& x : v) entry("-", x);
}
std::string ToYaml(const json& v) {
  if (Inline(v) && !(v.is_array() && !v.empty())) return Flow(v) + "\n";
  std::string out = "# written by formation_yaml_test\n";
  Block(v, 0, &out);
  return out;
}

// The message without "SOURCE" and the position that may follow it.
std::string AfterSource(const std::string& m, const std::string& source) {
  REQUIRE(m.rfind(source, 0) == 0);
  size_t k = source.size();
  if (k < m.size() && m[k] == ':' && k + 1 < m.size() && std::isdigit(static_cast<unsigned char>(m[k + 1]))) {
    size_t colons = 0;
    while (k < m.size() && colons < 2) {
      ++k;
      while (k < m.size() && std::isdigit(static_cast<unsigned char>(m[k]))) ++k;
      ++colons;
    }
  }
  return m.substr(k);
}

// The same file as JSON and as block YAML must give the same message (the
// YAML one with a position), or parse to the same formation.
void CheckParity(const json& j) {
  const std::string text_json = j.dump(2);
  const std::string text_yaml = ToYaml(j);
  INFO("JSON: " << text_json);
  INFO("YAML:\n" << text_yaml);
  const std::string mj = JsonError(text_json);
  if (mj.empty()) {
    const Formation a = ParseFormation(text_json, "in.json");
    const Formation b = ParseFormationYaml(text_yaml, "in.yaml");
    CHECK(FormationToJson(a) == FormationToJson(b));
    return;
  }
  const std::string my = YamlError(text_yaml);
  CHECK(AfterSource(my, "in.yaml") == AfterSource(mj, "in.json"));
}

// A valid leader-follower formation in R², every optional key present.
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

bool IsFormationExample(const fs::path& p) {
  const std::string name = p.filename().string();
  return p.extension() == ".json" && name.find(".profile.") == std::string::npos;
}

}  // namespace

TEST_CASE("examples/cube.yaml is examples/cube.json", "[lib][formation_yaml]") {
  const std::string dir = std::string(BC_SOURCE_DIR) + "/examples/";
  const Formation y = bearing_cert::LoadFormation(dir + "cube.yaml");
  const Formation j = bearing_cert::LoadFormation(dir + "cube.json");
  CHECK(y.name == j.name);
  CHECK(y.d == j.d);
  CHECK(y.target == j.target);
  REQUIRE(y.m() == j.m());
  for (int k = 0; k < y.m(); ++k) {
    CHECK(y.edges[k].i == j.edges[k].i);
    CHECK(y.edges[k].j == j.edges[k].j);
  }
  CHECK(y.leaders == j.leaders);
  REQUIRE(y.initial);
  CHECK(*y.initial == *j.initial);
  CHECK(*y.gains.a == *j.gains.a);
  CHECK(*y.gains.b == *j.gains.b);
  CHECK(*y.gains.h == *j.gains.h);
  CHECK(*y.gains.T == *j.gains.T);
  CHECK(!y.gains.T_bar);
  CHECK(*y.gamma == *j.gamma);
  CHECK(FormationToJson(y) == FormationToJson(j));
  // The converted document is the JSON value itself, number types included.
  CHECK(bearing_cert::internal::ParseStrictYaml(FileBytes(dir + "cube.yaml"), "cube.yaml", 32, "a formation file") ==
        bearing_cert::internal::ParseStrictJson(FileBytes(dir + "cube.json"), "cube.json", 32, "a formation file"));
  // LoadSource hashes the YAML bytes.
  const bearing_cert::Source s = bearing_cert::LoadSource(dir + "cube.yaml");
  CHECK(s.sha256 == bearing_cert::Sha256Hex(FileBytes(dir + "cube.yaml")));
}

TEST_CASE("every bundled formation reads the same as YAML (block style, and its JSON text as YAML flow)",
          "[lib][formation_yaml]") {
  int count = 0;
  for (const auto& e : fs::directory_iterator(std::string(BC_SOURCE_DIR) + "/examples")) {
    if (!IsFormationExample(e.path())) continue;
    INFO(e.path());
    const std::string text = FileBytes(e.path().string());
    const Formation j = ParseFormation(text, "in.json");
    CHECK(FormationToJson(ParseFormationYaml(text, "in.yaml")) == FormationToJson(j));  // JSON is YAML 1.2
    CHECK(FormationToJson(ParseFormationYaml(ToYaml(json::parse(text)), "in.yaml")) == FormationToJson(j));
    CHECK(FormationToJson(ParseFormationYaml(FormationToJson(j), "in.yaml")) == FormationToJson(j));
    ++count;
  }
  CHECK(count >= 4);
}

TEST_CASE("the bad JSON inputs written as YAML give the same messages apart from the position",
          "[lib][formation_yaml][bad_input]") {
  int compared = 0;
  for (const auto& e : fs::directory_iterator(std::string(BC_SOURCE_DIR) + "/tests/bad_inputs")) {
    if (e.path().extension() != ".json") continue;
    const std::string text = FileBytes(e.path().string());
    json j;
    try {
      j = bearing_cert::internal::ParseStrictJson(text, "in.json", 32, "a formation file");
    } catch (const InputError&) {
      continue;  // malformed JSON: nothing to translate
    }
    INFO(e.path());
    CheckParity(j);
    ++compared;
  }
  CHECK(compared >= 40);
}

TEST_CASE("mutations of a valid file give the same messages as YAML and as JSON", "[lib][formation_yaml][bad_input]") {
  const std::vector<std::function<void(json&)>> mutations = {
      [](json& j) { j["dimension"] = "2"; },
      [](json& j) { j["dimension"] = 2.5; },
      [](json& j) { j["dimension"] = 2.0; },
      [](json& j) { j["dimension"] = 1; },
      [](json& j) { j.erase("dimension"); },
      [](json& j) {
        j.erase("dimension");
        j["target"][2] = {0, 2, 0};
      },
      [](json& j) { j["name"] = 7; },
      [](json& j) { j["name"] = nullptr; },
      [](json& j) { j["target"] = "square"; },
      [](json& j) { j["target"][2][1] = "2"; },
      [](json& j) { j["target"][1] = 3; },
      [](json& j) { j["target"][1] = json::array(); },
      [](json& j) {
        j["target"][3] = {2, 0};
      },
      [](json& j) { j["target"][2][0] = 1e151; },
      [](json& j) { j["edges"] = json::object(); },
      [](json& j) {
        j["edges"][1] = {0, 1, 2};
      },
      [](json& j) {
        j["edges"][2] = {1, 2.5};
      },
      [](json& j) {
        j["edges"][3] = {2, 4};
      },
      [](json& j) {
        j["edges"][0] = {-1, 1};
      },
      [](json& j) {
        j["edges"].push_back({3, 1});
      },
      [](json& j) {
        j["edges"][1] = {2, 2};
      },
      [](json& j) { j["leaders"] = 0; },
      [](json& j) {
        j["leaders"] = {0, 9};
      },
      [](json& j) {
        j["leaders"] = {0, 0};
      },
      [](json& j) { j["leaders"] = {0}; },
      [](json& j) {
        j["leaders"] = {0, 1, 2, 3};
      },
      [](json& j) {
        j["initial"][1] = {2, 0.5};
      },
      [](json& j) {
        j["initial"][3] = {0.25, 2};
      },
      [](json& j) { j["initial"].erase(3); },
      [](json& j) {
        j["gains"] = {1, 2};
      },
      [](json& j) { j["gains"]["b"] = "big"; },
      [](json& j) { j["gains"]["c"] = 1; },
      [](json& j) { j["gains"]["T_bar"] = 3.5; },
      [](json& j) { j["gains"].erase("T"); },
      [](json& j) { j["gamma"] = {0.1}; },
      [](json& j) { j["gamma"] = 0; },
      [](json& j) { j["targets"] = 1; },
      [](json& j) { j["a\nb"] = 1; },
      [](json& j) { j["caf\xc3\xa9"] = true; },
      [](json& j) {  // many at once
        j["target"][1] = {2, "x"};
        j["edges"][1] = {0, 9};
        j["gains"]["a"] = -1;
        j["gamma"] = 0;
        j["zzz"] = 1;
      },
  };
  for (size_t k = 0; k < mutations.size(); ++k) {
    json j = Base();
    mutations[k](j);
    INFO("mutation " << k);
    CheckParity(j);
  }
  CheckParity(json::array({1, 2, 3}));
  CheckParity(json("a string"));
  CheckParity(json(nullptr));
}

TEST_CASE("YAML messages carry the line and column of the key they name", "[lib][formation_yaml][bad_input]") {
  const std::string head = "dimension: 2\ntarget:\n  - [0, 0]\n  - [1, 0]\n  - [0, 1]\n";
  SECTION("a sequence element") {
    CHECK(YamlError(head + "edges:\n  - [0, 1]\n  - [2, 2]\n") ==
          "in.yaml:8:5: edges[1]: [2,2]: is a self edge: an edge must join two different agents");
  }
  SECTION("a number inside a row") {
    CHECK_THAT(YamlError(head + "edges: [[0, 1], [1, 2.5]]\n"), StartsWith("in.yaml:6:21: edges[1][1]: 2.5:"));
  }
  SECTION("a mapping entry: the key") {
    CHECK_THAT(YamlError(head + "edges: [[0, 1]]\ngains:\n    b: -1\n"),
               StartsWith("in.yaml:8:5: gains.b: -1: must be > 0"));
    CHECK_THAT(YamlError(head + "edges: [[0, 1]]\nextra: 1\n"), StartsWith("in.yaml:7:1: extra: unknown key"));
  }
  SECTION("a missing key has no position") { CHECK_THAT(YamlError(head), StartsWith("in.yaml: edges: is missing")); }
  SECTION("the top level") {
    CHECK_THAT(YamlError("\n\n- 1\n"), StartsWith("in.yaml:3:1: (top level): [1]: must be a JSON object"));
  }
  SECTION("several errors: the position is the first one's") {
    CHECK(YamlError(head + "edges:\n  - [0, 7]\n  - [1, 1]\ngamma: -1\n") ==
          "in.yaml:7:5: edges[0]: [0,7]: agent index 7 is out of range: indices are 0-based, 0 <= i < 3; and 2 more: "
          "edges[1]: is a self edge: an edge must join two different agents; gamma: must be > 0");
  }
  SECTION("YamlPosition names what a message names") {
    const std::string text = "a:\n  b: [1, {c: 2}]\n";
    CHECK(bearing_cert::internal::YamlPosition(text, "(top level)") == ":1:1");
    CHECK(bearing_cert::internal::YamlPosition(text, "a") == ":1:1");
    CHECK(bearing_cert::internal::YamlPosition(text, "a.b") == ":2:3");
    CHECK(bearing_cert::internal::YamlPosition(text, "a.b[1]") == ":2:10");
    CHECK(bearing_cert::internal::YamlPosition(text, "a.b[1].c") == ":2:11");
    CHECK(bearing_cert::internal::YamlPosition(text, "a.x").empty());
    CHECK(bearing_cert::internal::YamlPosition("[", "x").empty());
  }
}

TEST_CASE("YAML hazards are refused in one line with their position", "[lib][formation_yaml][bad_input]") {
  const std::string ok = "dimension: 2\ntarget: [[0, 0], [1, 0]]\nedges: [[0, 1]]\n";
  REQUIRE_NOTHROW(ParseFormationYaml(ok, "in.yaml"));
  struct Case {
    const char* what;
    std::string text;
    std::string message;  // a prefix of the message
  };
  const std::vector<Case> cases = {
      {"anchor and alias", "dimension: 2\ntarget:\n  - &o [0, 0]\n  - [1, 0]\nedges: [[0, 1]]\ninitial: [*o, [1, 0]]\n",
       "in.yaml:3:5: target[0]: &o: anchors and aliases are not allowed in formation files"},
      {"alias bomb", "a: &a [x, x]\nb: &b [*a, *a]\nc: [*b, *b]\n",
       "in.yaml:1:4: a: &a: anchors and aliases are not allowed in formation files"},
      {"an anchor on a key", ok + "&k gamma: 1\n", "in.yaml:4:1: (top level): &k: anchors and aliases are not allowed"},
      {"an alias of nothing", ok + "gamma: *r\n",
       "in.yaml:4:8: an alias (*): aliases are not allowed in formation files"},
      {"merge key", ok + "gains:\n  <<: {a: 1}\n",
       "in.yaml:5:3: gains: <<: merge keys and aliases are not allowed in formation files"},
      {"core tag", "dimension: !!int 2\n", "in.yaml:1:12: dimension: !!int: tags are not allowed in formation files"},
      {"string tag", "name: !!str x\n", "in.yaml:1:7: name: !!str: tags are not allowed"},
      {"local tag", ok + "gains: !g {a: 1}\n", "in.yaml:4:8: gains: !g: tags are not allowed"},
      {"verbatim tag", "name: !<tag:x.org:y> v\n", "in.yaml:1:7: name: tag:x.org:y: tags are not allowed"},
      {"integer key", ok + "gains: {1: 2}\n",
       "in.yaml:4:9: gains: 1: is not a string but a YAML number: keys in formation files must be strings"},
      {"float key", "1.5: x\n", "in.yaml:1:1: (top level): 1.5: is not a string but a YAML number"},
      {"boolean key", "True: x\n", "in.yaml:1:1: (top level): True: is not a string but a YAML boolean"},
      {"null key", "~: x\n", "in.yaml:1:1: (top level): an empty or null key"},
      {"empty key", ": x\n", "in.yaml:1:1: (top level): an empty or null key"},
      {"sequence key", "? [a, b]\n: x\n", "in.yaml:1:3: (top level): a sequence as a key"},
      {"mapping key", "{a: 1}: x\n", "in.yaml:1:1: (top level): a mapping as a key"},
      {"duplicate key", ok + "edges: [[1, 0]]\n", "in.yaml:4:1: edges: duplicate key: each key may appear only once"},
      {"duplicate key, quoted", "\"dimension\": 2\ndimension: 2\n", "in.yaml:2:1: dimension: duplicate key"},
      {"duplicate key, escaped", "\"g\\x61mma\": 1\ngamma: 1\n", "in.yaml:2:1: gamma: duplicate key"},
      {"duplicate key, nested", ok + "gains: {a: 1, b: 2, a: 3}\n", "in.yaml:4:21: gains.a: duplicate key"},
      {"duplicate key under an unknown key", "x:\n  - {y: 1, y: 2}\n", "in.yaml:2:12: x[0].y: duplicate key"},
      {"two documents", ok + "---\n" + ok, "in.yaml:4:1: a second YAML document: a formation file is exactly one"},
      {"a document after '...'", ok + "...\ngamma: 1\n", "in.yaml:5:1: a second YAML document"},
      {"an empty second document", ok + "---\n", "in.yaml:4:1: a second YAML document"},
      {"deep block nesting",
       [] {
         std::string s;
         for (int k = 0; k < 40; ++k) s += std::string(static_cast<size_t>(2 * k), ' ') + "a:\n";
         return s + std::string(80, ' ') + "1\n";
       }(),
       "in.yaml:33:65: YAML nested deeper than 32 levels: not a formation file"},
      {"deep flow nesting", "name: " + std::string(40, '[') + std::string(40, ']') + "\n",
       "in.yaml:1:39: YAML nested deeper than 32 levels: not a formation file"},
      {"a million brackets", std::string(1000000, '['), "in.yaml:1:33: YAML nested deeper than 32 levels"},
      {"infinity", ok + "gamma: .inf\n", "in.yaml:4:8: gamma: .inf: infinite and NaN numbers are not allowed"},
      {"minus infinity", ok + "gamma: -.INF\n", "in.yaml:4:8: gamma: -.INF: infinite and NaN"},
      {"NaN", ok + "gamma: .NaN\n", "in.yaml:4:8: gamma: .NaN: infinite and NaN numbers are not allowed"},
      {"overflow", ok + "gamma: 1e400\n", "in.yaml:4:8: gamma: 1e400: number overflow"},
      {"ill-formed UTF-8", ok + "name: \"\xc3\x28\"\n",
       "in.yaml:4:8: ill-formed UTF-8 byte 0xC3: YAML formation files are UTF-8"},
      {"a surrogate escape", ok + "name: \"\\ud800\"\n", "in.yaml:4:"},
      {"malformed: unclosed flow", "target: [[0, 0]\nedges: x\n", "in.yaml:2:1: malformed YAML: end of sequence flow"},
      {"malformed: indentation", "gains:\n  a: 1\n b: 2\n", "in.yaml:3:2: malformed YAML: end of map not found"},
      {"malformed: a tab", "gains:\n\ta: 1\n", "in.yaml:2:3: malformed YAML"},
      {"malformed: unknown escape", "name: \"\\q\"\n", "in.yaml:1:10: malformed YAML: unknown escape character"},
      {"empty", "", "in.yaml: the file is empty: expected a YAML mapping"},
      {"blank", " \n\t\n", "in.yaml: the file is empty"},
      {"comments only", "# nothing\n", "in.yaml: the file is empty (no YAML document)"},
      {"a null document", "---\n", "in.yaml:2:1: (top level): null: must be a JSON object"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    CHECK_THAT(YamlError(c.text), StartsWith(c.message));
  }
}

TEST_CASE("plain scalars follow the YAML 1.2 core schema", "[lib][formation_yaml]") {
  const std::string ok = "target: [[0, 0], [1, 0]]\nedges: [[0, 1]]\n";
  auto dimension = [&](const std::string& v) {
    return ParseFormationYaml("dimension: " + v + "\ntarget: [[0, 0], [1, 0]]\nedges: [[0, 1]]\n", "in.yaml").d;
  };
  CHECK(dimension("2") == 2);
  CHECK(dimension("+2") == 2);
  CHECK(dimension("0o2") == 2);
  CHECK(dimension("0x2") == 2);
  CHECK(dimension("002") == 2);
  auto gamma = [&](const std::string& v) { return *ParseFormationYaml(ok + "gamma: " + v + "\n", "in.yaml").gamma; };
  CHECK(gamma("0.5") == 0.5);
  CHECK(gamma(".5") == 0.5);
  CHECK(gamma("+.5") == 0.5);
  CHECK(gamma("5.") == 5.0);
  CHECK(gamma("5e-1") == 0.5);
  CHECK(gamma("5E-1") == 0.5);
  CHECK(gamma("0.1") == 0.1);  // correctly rounded, as JSON's
  // As in JSON, an underflow is zero (and gamma = 0 is refused).
  CHECK_THAT(YamlError(ok + "gamma: 1e-400\n"), StartsWith("in.yaml:3:1: gamma: 0.0: must be > 0"));
  // What YAML 1.1 or a typo would read as something else is a string here.
  CHECK_THAT(YamlError("dimension: 2.0\n" + ok), StartsWith("in.yaml:1:1: dimension: 2.0: must be an integer"));
  CHECK_THAT(YamlError("dimension: 1e0\n" + ok), StartsWith("in.yaml:1:1: dimension: 1.0: must be an integer"));
  CHECK_THAT(YamlError("dimension: \"2\"\n" + ok), StartsWith("in.yaml:1:1: dimension: \"2\": must be an integer"));
  CHECK_THAT(YamlError("dimension: '2'\n" + ok), StartsWith("in.yaml:1:1: dimension: \"2\": must be an integer"));
  CHECK_THAT(YamlError("dimension: 0b10\n" + ok), StartsWith("in.yaml:1:1: dimension: \"0b10\": must be an integer"));
  CHECK_THAT(YamlError("dimension: 1_0\n" + ok), StartsWith("in.yaml:1:1: dimension: \"1_0\": must be an integer"));
  CHECK_THAT(YamlError(ok + "gamma: yes\n"), StartsWith("in.yaml:3:1: gamma: \"yes\": must be a number"));
  CHECK_THAT(YamlError(ok + "gamma: on\n"), StartsWith("in.yaml:3:1: gamma: \"on\": must be a number"));
  CHECK_THAT(YamlError(ok + "gamma: True\n"), StartsWith("in.yaml:3:1: gamma: true: must be a number"));
  CHECK_THAT(YamlError(ok + "gamma: FALSE\n"), StartsWith("in.yaml:3:1: gamma: false: must be a number"));
  CHECK_THAT(YamlError(ok + "gamma: ~\n"), StartsWith("in.yaml:3:1: gamma: null: must be a number"));
  CHECK_THAT(YamlError(ok + "gamma: Null\n"), StartsWith("in.yaml:3:1: gamma: null: must be a number"));
  CHECK_THAT(YamlError(ok + "gamma:\n"), StartsWith("in.yaml:3:1: gamma: null: must be a number"));
  CHECK_THAT(YamlError(ok + "gamma: \"0.5\"\n"), StartsWith("in.yaml:3:1: gamma: \"0.5\": must be a number"));
  CHECK_THAT(YamlError(ok + "gamma: 1:30\n"), StartsWith("in.yaml:3:1: gamma: \"1:30\": must be a number"));
  // Integers out of 64-bit range become doubles, as in JSON.
  CHECK_THAT(YamlError("dimension: 100000000000000000000\n" + ok),
             StartsWith("in.yaml:1:1: dimension: 1e+20: must be an integer"));
  CHECK_THAT(YamlError("dimension: 0xFFFFFFFFFFFFFFFFFF\n" + ok),
             StartsWith("in.yaml:1:1: dimension: 4.722366482869645e+21:"));
  // Strings: quoted, plain and block scalars.
  CHECK(ParseFormationYaml("name: plain words\n" + ok, "in.yaml").name == "plain words");
  CHECK(ParseFormationYaml("name: 'it''s'\n" + ok, "in.yaml").name == "it's");
  CHECK(ParseFormationYaml("name: \"caf\\u00e9\"\n" + ok, "in.yaml").name == "caf\xc3\xa9");
  CHECK(ParseFormationYaml("name: |\n  two\n  lines\n" + ok, "in.yaml").name == "two\nlines\n");
  CHECK(ParseFormationYaml("name: >-\n  folded\n  line\n" + ok, "in.yaml").name == "folded line");
  CHECK(ParseFormationYaml("name: ! 5\n" + ok, "in.yaml").name == "5");  // the non-specific tag: a string
}

TEST_CASE("what YAML allows and JSON has no need of still parses", "[lib][formation_yaml]") {
  const Formation f = ParseFormationYaml(
      "%YAML 1.2\n---\n# a comment\nname: square  # trailing comment\ntarget:\n- [0, 0]\n- [1, 0]\n-\n  - 1\n  - 1\n"
      "edges: [[0, 1], [1, 2]]\n'gamma': 0.5\n...\n",
      "in.yaml");
  CHECK(f.name == "square");
  CHECK(f.d == 2);
  CHECK(f.n() == 3);
  CHECK(f.target[5] == 1.0);
  CHECK(*f.gamma == 0.5);
  // A byte-order mark, CRLF line ends.
  CHECK(ParseFormationYaml("\xef\xbb\xbftarget: [[0, 0], [1, 0]]\r\nedges: [[0, 1]]\r\n", "in.yaml").n() == 2);
  // Brackets in comments, quoted and block scalars are not nesting.
  const std::string brackets(40, '[');
  CHECK(ParseFormationYaml(
            "# " + brackets + "\nname: \"" + brackets + "\"\ntarget: [[0, 0], [1, 0]]\nedges: [[0, 1]]\n", "in.yaml")
            .name == brackets);
  CHECK(
      ParseFormationYaml("name: |\n  " + brackets + "\ntarget: [[0, 0], [1, 0]]\nedges: [[0, 1]]\n", "in.yaml").name ==
      brackets + "\n");
  CHECK(ParseFormationYaml("name: a " + brackets + "\ntarget: [[0, 0], [1, 0]]\nedges: [[0, 1]]\n", "in.yaml").name ==
        "a " + brackets);
}

TEST_CASE("the limits hold for YAML", "[lib][formation_yaml][bad_input]") {
  bearing_cert::FormationLimits limits;
  SECTION("bytes") {
    limits.max_yaml_bytes = 40;
    CHECK_THAT(
        YamlError("target: [[0, 0], [1, 0]]\nedges: [[0, 1]]\nname: long enough\n", limits),
        StartsWith(
            "in.yaml: is 59 bytes: YAML formation files are limited to 40 bytes: write larger formations as JSON"));
  }
  SECTION("agents, edges, depth") {
    limits.max_agents = 2;
    CHECK_THAT(YamlError("target: [[0, 0], [1, 0], [2, 0]]\nedges: [[0, 1]]\n", limits),
               StartsWith("in.yaml:1:1: target: has 3 rows: at most 2 agents are supported"));
    limits = {};
    limits.max_edges = 1;
    CHECK_THAT(YamlError("target: [[0, 0], [1, 0], [2, 0]]\nedges: [[0, 1], [1, 2]]\n", limits),
               StartsWith("in.yaml:2:1: edges: has 2 entries: at most 1 are supported"));
    limits = {};
    limits.max_json_depth = 2;
    CHECK_THAT(YamlError("target: [[0, 0], [1, 0]]\n", limits),
               StartsWith("in.yaml:1:10: YAML nested deeper than 2 levels: not a formation file"));
  }
  SECTION("LoadSource reads at most max_yaml_bytes of a .yaml file") {
    const std::string path = "bc_formation_yaml_test_" + std::to_string(::getpid()) + ".yml";
    std::ofstream(path) << "target: [[0, 0], [1, 0]]\nedges: [[0, 1]]\n";
    limits.max_yaml_bytes = 10;
    CHECK_THROWS_WITH(bearing_cert::LoadSource(path, limits),
                      Contains("is 41 bytes: YAML formation files are limited to 10 bytes"));
    CHECK(bearing_cert::LoadSource(path).formation.n() == 2);
    std::remove(path.c_str());
  }
}

TEST_CASE("the syntax is chosen by the file name", "[lib][formation_yaml]") {
  using bearing_cert::IsYamlPath;
  CHECK(IsYamlPath("f.yaml"));
  CHECK(IsYamlPath("dir/f.yml"));
  CHECK(IsYamlPath("F.YAML"));
  CHECK(IsYamlPath("f.Yml"));
  CHECK(!IsYamlPath("f.json"));
  CHECK(!IsYamlPath("yaml"));
  CHECK(!IsYamlPath("f.yaml.json"));
  CHECK(!IsYamlPath("f.yamlx"));
  CHECK(!IsYamlPath("/dev/stdin"));
  CHECK(!IsYamlPath("/dev/fd/63"));
  // A .json file holding YAML is refused as malformed JSON.
  const std::string path = "bc_formation_yaml_test_" + std::to_string(::getpid()) + ".json";
  std::ofstream(path) << "target: [[0, 0], [1, 0]]\nedges: [[0, 1]]\n";
  CHECK_THROWS_WITH(bearing_cert::LoadSource(path), Contains("malformed JSON"));
  std::remove(path.c_str());
}

TEST_CASE("mutated YAML parses or throws InputError, and what parses round-trips", "[lib][formation_yaml]") {
  const std::string cube = FileBytes(std::string(BC_SOURCE_DIR) + "/examples/cube.yaml");
  REQUIRE(!cube.empty());
  std::mt19937 rng(13);
  const std::string alphabet = "[]{},:-?&*!|>'\"#%@` \n\t0123456789.eE+-xoabnTtrufl~<";
  int parsed = 0;
  for (int k = 0; k < 1500; ++k) {
    std::string text = cube;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
        default: text.erase(at, 1 + rng() % 8); break;
      }
    }
    try {
      const Formation f = ParseFormationYaml(text, "in.yaml");
      const Formation g = ParseFormation(FormationToJson(f), "round-trip");
      CHECK(FormationToJson(g) == FormationToJson(f));
      ++parsed;
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
    }
  }
  CHECK(parsed > 0);
}

namespace {

// digits (base 8 or 16) as a decimal string, exactly (schoolbook).
std::string ToDecimal(const std::string& digits, int base) {
  std::vector<int> dec{0};  // least significant first
  for (char c : digits) {
    int carry = std::isdigit(static_cast<unsigned char>(c)) ? c - '0' : (c | 0x20) - 'a' + 10;
    for (int& d : dec) {
      const int x = d * base + carry;
      d = x % 10;
      carry = x / 10;
    }
    for (; carry; carry /= 10) dec.push_back(carry % 10);
  }
  std::string s;
  for (auto it = dec.rbegin(); it != dec.rend(); ++it) s += static_cast<char>('0' + *it);
  return s;
}

uint64_t Bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

json YamlValue(const std::string& scalar) {
  return bearing_cert::internal::ParseStrictYaml("x: " + scalar + "\n", "in.yaml", 32, "a formation file")["x"];
}
json JsonValue(const std::string& number) {
  return bearing_cert::internal::ParseStrictJson("{\"x\": " + number + "}", "in.json", 32, "a formation file")["x"];
}

}  // namespace

TEST_CASE("YAML integers beyond 64 bits round once, to the double JSON gives their decimal digits",
          "[lib][formation_yaml]") {
  std::mt19937_64 rng(21);
  std::vector<std::pair<std::string, int>> cases = {
      {"20000000000000001", 16},                 // 2^65 + 1
      {"100000000000000080000000000001", 16},    // just above a tie
      {"100000000000000080000000000000", 16},    // a tie: to even
      {"100000000000001180000000000000", 16},    // a tie: to even (up)
      {"1fffffffffffffbfffffffffffffffff", 16},  // per-digit rounding goes wrong here
      {"FFFFFFFFFFFFFFFFFF", 16},
      {"7777777777777777777777777", 8},
      {"2000000000000000000001", 8},
      {"0000000000000000000000000000000001", 16},  // leading zeros, in range
  };
  const std::string hex = "0123456789abcdef";
  for (int k = 0; k < 400; ++k) {
    const int base = k % 2 ? 8 : 16;
    const size_t len = base == 16 ? 17 + rng() % 40 : 22 + rng() % 60;
    std::string d(1, hex[1 + rng() % (base - 1)]);
    // Runs of equal digits make ties and near-ties likely.
    while (d.size() < len)
      d += std::string(1 + rng() % 12, hex[rng() % 3 == 0 ? rng() % base : (rng() % 2 ? 0 : base - 1)]);
    cases.emplace_back(d.substr(0, len), base);
  }
  int wrong = 0;
  for (const auto& [digits, base] : cases) {
    INFO((base == 16 ? "0x" : "0o") << digits);
    const json y = YamlValue((base == 16 ? "0x" : "0o") + digits);
    const json j = JsonValue(ToDecimal(digits, base));
    REQUIRE(y.type() == j.type());
    if (j.is_number_float()) {
      if (Bits(y.get<double>()) != Bits(j.get<double>())) ++wrong;
      CHECK(Bits(y.get<double>()) == Bits(j.get<double>()));
    } else {
      CHECK(y == j);
    }
  }
  CHECK(wrong == 0);
  // Decimal integers beyond 64 bits: the same as JSON, both signs.
  for (const std::string s : {"18446744073709551616", "36893488147419103233", "-9223372036854775809",
                              "-170141183460469231731687303715884105729", "9007199254740993000000000000001"}) {
    INFO(s);
    CHECK(Bits(YamlValue(s).get<double>()) == Bits(JsonValue(s).get<double>()));
  }
  CHECK(Bits(YamlValue("+18446744073709551617").get<double>()) ==
        Bits(JsonValue("18446744073709551617").get<double>()));
  // Too large for a double: refused as JSON refuses it.
  CHECK_THAT(
      YamlError("dimension: 2\ntarget: [[0, 0], [1, 0]]\nedges: [[0, 1]]\ngamma: 0x1" + std::string(300, '0') + "\n"),
      StartsWith("in.yaml:4:8: gamma: 0x1000"));
  CHECK_THAT(
      YamlError("dimension: 2\ntarget: [[0, 0], [1, 0]]\nedges: [[0, 1]]\ngamma: 1" + std::string(400, '0') + "\n"),
      Contains("number overflow: numbers in formation files must be finite"));
  CHECK_THROWS_WITH(JsonValue("1" + std::string(400, '0')), Contains("number overflow"));
  // Signed or upper-case prefixes are strings in the YAML 1.2 core schema.
  for (const std::string s : {"-0x10", "+0x10", "0X10", "-0o7", "0O7"}) {
    INFO(s);
    CHECK(YamlValue(s) == json(s));
  }
}

TEST_CASE("a hex start equal to a decimal target is the target, bit for bit", "[lib][formation_yaml]") {
  // 2^70 + 2^17 + 1 and 2^66 - 1: a per-digit rounding gives other doubles.
  const std::string a = "1180591620717411434497", b = "73786976294838206463";
  const std::string ha = "0x400000000000020001", hb = "0x3ffffffffffffffff";
  const std::string text =
      "dimension: 2\ntarget: [[0, 0], [" + a + ", 0], [0, " + b + "]]\nedges: [[0, 1], [1, 2], [0, 2]]\n";
  const Formation f = ParseFormationYaml(text + "initial: [[0, 0], [" + ha + ", 0], [0, " + hb + "]]\n", "in.yaml");
  REQUIRE(f.initial);
  for (Eigen::Index k = 0; k < f.target.size(); ++k) CHECK(Bits((*f.initial)[k]) == Bits(f.target[k]));
  // And the decimal target is JSON's.
  const Formation g = ParseFormation(
      "{\"target\": [[0, 0], [" + a + ", 0], [0, " + b + "]], \"edges\": [[0, 1], [1, 2], [0, 2]]}", "in.json");
  for (Eigen::Index k = 0; k < f.target.size(); ++k) CHECK(Bits(g.target[k]) == Bits(f.target[k]));
}

namespace {

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t k = s.find(from); k != std::string::npos; k = s.find(from, k + to.size())) s.replace(k, from.size(), to);
  return s;
}

}  // namespace

TEST_CASE("CR, CRLF and LF are each one YAML line break", "[lib][formation_yaml]") {
  const std::string dir = std::string(BC_SOURCE_DIR) + "/examples/";
  // A file with comments after values, a block scalar, a multi-line quoted scalar and flow rows.
  const std::string lf =
      "# a comment [[[\nname: |\n  two\n  lines\ndimension: 2  # trailing comment\ntarget:\n  - [0, 0]  # the origin\n"
      "  - [1, 0]\n  - [0, 1]\nedges: [[0, 1],  # the first\n  [1, 2], [0, 2]]\ngains: {\"a\": 0.5,\n  b: 2, h: 3, "
      "T: 4}\ngamma: 0.25\n";
  for (const std::string& text : {lf, FileBytes(dir + "cube.yaml")}) {
    const std::string cr = Replace(text, "\n", "\r"), crlf = Replace(text, "\n", "\r\n");
    const Formation a = ParseFormationYaml(text, "in.yaml");
    const Formation b = ParseFormationYaml(cr, "in.yaml");
    const Formation c = ParseFormationYaml(crlf, "in.yaml");
    CHECK(FormationToJson(a) == FormationToJson(b));
    CHECK(FormationToJson(a) == FormationToJson(c));
    CHECK(a.m() == b.m());
    CHECK(a.name == b.name);
    CHECK(bearing_cert::internal::ParseStrictYaml(cr, "in.yaml", 32, "a formation file") ==
          bearing_cert::internal::ParseStrictYaml(text, "in.yaml", 32, "a formation file"));
  }
  CHECK(ParseFormationYaml(Replace(lf, "\n", "\r"), "in.yaml").m() == 3);
  CHECK(ParseFormationYaml(Replace(lf, "\n", "\r"), "in.yaml").name == "two\nlines\n");
  // Messages count CR, CRLF and LF as one break each: the parser's, yaml-cpp's,
  // the UTF-8 check's, the nesting guard's.
  const std::string bad = "dimension: 2\ntarget: [[0, 0], [1, 0]]\nedges:\n  - [0, 1]\n  - [1, 1]\n";
  const std::string utf8 = "dimension: 2\nname: \"\xc3\x28\"\n";
  const std::string deep = "dimension: 2\nname: " + std::string(40, '[') + "\n";
  const std::string malformed = "dimension: 2\ntarget: [[0, 0]\nedges: x\n";
  for (const std::string br : {"\n", "\r", "\r\n"}) {
    INFO("break " << json(br).dump());
    CHECK_THAT(YamlError(Replace(bad, "\n", br)), StartsWith("in.yaml:5:5: edges[1]: [1,1]: is a self edge"));
    CHECK_THAT(YamlError(Replace(utf8, "\n", br)), StartsWith("in.yaml:2:8: ill-formed UTF-8 byte 0xC3"));
    CHECK_THAT(YamlError(Replace(deep, "\n", br)), StartsWith("in.yaml:2:39: YAML nested deeper than 32 levels"));
    CHECK_THAT(YamlError(Replace(malformed, "\n", br)), StartsWith("in.yaml:3:1: malformed YAML"));
    CHECK(bearing_cert::internal::YamlPosition(Replace(bad, "\n", br), "edges[1]") == ":5:5");
    CHECK(YamlError(Replace("\n\n\n", "\n", br)) == "in.yaml: the file is empty: expected a YAML mapping");
    // JSON allows all three as whitespace; its positions count them the same way.
    CHECK_THAT(JsonError(Replace("{\n\"dimension\": 2,\n\"dimension\": 3\n}", "\n", br)),
               StartsWith("in.json:3:1: dimension: duplicate key"));
    CHECK_THAT(JsonError(Replace("{\n\"dimension\": 2,\n\"x\": }", "\n", br)),
               StartsWith("in.json:3:6: malformed JSON: parse error: syntax error"));
  }
}

TEST_CASE("only the %YAML 1.2 directive is allowed", "[lib][formation_yaml][bad_input]") {
  const std::string ok = "target: [[0, 0], [1, 0]]\nedges: [[0, 1]]\n";
  CHECK(ParseFormationYaml("%YAML 1.2\n---\n" + ok, "in.yaml").n() == 2);
  CHECK(ParseFormationYaml("# first\n%YAML 1.2   # the version\n---\n" + ok, "in.yaml").n() == 2);
  CHECK(ParseFormationYaml("%YAML 1.2\r---\r" + ok, "in.yaml").n() == 2);
  // '%' at the start of a line inside a quoted or block scalar is text.
  CHECK(ParseFormationYaml("name: \"a\n%YAML 1.1\"\n" + ok, "in.yaml").name == "a %YAML 1.1");
  CHECK(ParseFormationYaml("name: |\n  %TAG\n" + ok, "in.yaml").name == "%TAG\n");
  CHECK_THAT(YamlError("%YAML 1.1\n---\n" + ok),
             StartsWith("in.yaml:1:1: %YAML: only YAML 1.2 is read (under YAML 1.1, 010 is 8 and yes is true)"));
  CHECK_THAT(YamlError("# c\n%YAML 1.1\n---\n" + ok), StartsWith("in.yaml:2:1: %YAML: only YAML 1.2 is read"));
  CHECK_THAT(YamlError("%YAML 1.0\n---\n" + ok), StartsWith("in.yaml:1:1: %YAML: only YAML 1.2"));
  CHECK_THAT(YamlError("%YAML 2.0\n---\n" + ok), StartsWith("in.yaml:1:1: %YAML: only YAML 1.2"));
  CHECK_THAT(YamlError("%YAML 1.2 extra\n---\n" + ok), StartsWith("in.yaml:1:1: %YAML: only YAML 1.2"));
  CHECK_THAT(YamlError("%YAML\n---\n" + ok), StartsWith("in.yaml:1:1: %YAML: only YAML 1.2"));
  CHECK_THAT(YamlError("%YAML 1.2\n%YAML 1.1\n---\n" + ok), StartsWith("in.yaml:2:1: %YAML: only YAML 1.2"));
  CHECK_THAT(YamlError("%YAML 1.1\r---\r" + ok), StartsWith("in.yaml:1:1: %YAML: only YAML 1.2"));
  CHECK_THAT(YamlError("%TAG ! tag:example.com,2000:\n---\n" + ok),
             StartsWith("in.yaml:1:1: %TAG: tag directives are not allowed in formation files"));
  CHECK_THAT(YamlError("%FOO bar\n---\n" + ok),
             StartsWith("in.yaml:1:1: %FOO: unknown YAML directive: the only one allowed is %YAML 1.2"));
  CHECK_THAT(YamlError(ok + "...\n%YAML 1.1\n---\n" + ok), StartsWith("in.yaml:4:1: %YAML: only YAML 1.2"));
}

namespace {

// The growth of the peak resident set (VmHWM, reset by clear_refs) of a forked
// child while it parses text as YAML, in MiB, and the child's one-line message
// ("" if it parsed). -1 when the peak cannot be measured here.
std::pair<long, std::string> ChildParse(const std::string& text) {
  int fd[2];
  REQUIRE(::pipe(fd) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(fd[0]);
    auto kib = [](const char* field) {
      std::ifstream st("/proc/self/status");
      std::string line;
      while (std::getline(st, line))
        if (line.rfind(field, 0) == 0) return std::atol(line.c_str() + std::strlen(field));
      return -1L;
    };
    std::ofstream("/proc/self/clear_refs") << "5";  // the peak is now the current size
    const long before = kib("VmRSS:");
    std::string message;
    try {
      ParseFormationYaml(text, "in.yaml");
    } catch (const std::exception& e) {
      message = e.what();
    }
    const long peak = kib("VmHWM:");
    const std::string out = std::to_string(before < 0 || peak < 0 ? -1 : (peak - before) / 1024) + "\n" + message;
    (void)!::write(fd[1], out.data(), out.size());
    ::_exit(0);
  }
  ::close(fd[1]);
  std::string out;
  char buf[4096];
  for (ssize_t got; (got = ::read(fd[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<size_t>(got));
  ::close(fd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  const size_t nl = out.find('\n');
  REQUIRE(nl != std::string::npos);
  return {std::atol(out.substr(0, nl).c_str()), out.substr(nl + 1)};
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

}  // namespace

TEST_CASE("the YAML nesting guard tokenises as yaml-cpp does and memory stays bounded",
          "[lib][formation_yaml][bad_input]") {
  const size_t limit = static_cast<size_t>(bearing_cert::FormationLimits{}.max_yaml_bytes);
  // Fills text up to the size limit with s.
  auto fill = [&](std::string head, const std::string& s) {
    while (head.size() + s.size() <= limit) head += s;
    return head;
  };
  const std::string deep = "YAML nested deeper than 32 levels: not a formation file";
  struct Case {
    const char* what;
    std::string text;
    std::string message;  // a prefix of the message
  };
  const std::vector<Case> cases = {
      // In flow context `a:'` is a plain scalar: the quote opens nothing.
      {"a quote after ':' in flow", fill("{a:'", "["), "in.yaml:1:36: " + deep},
      {"a quote after ':' in a nested flow map", fill("x: [{a: 1, b:\"", "["), "in.yaml:1:45: " + deep},
      {"a quote after a space inside a flow plain scalar", fill("[a '", "["), "in.yaml:1:36: " + deep},
      {"a quote after '?' without a space", fill("[a?'", "["), "in.yaml:1:36: " + deep},
      {"a quote in a comment right after ','", fill("[a,#'\n", "["), "in.yaml:2:32: " + deep},
      {"a quote in a comment ended by a lone CR", fill("x: 1 # '\ry: ", "["), "in.yaml:2:36: " + deep},
      {"brackets on the line after a flow collection", fill("[a]\n[", "["), "in.yaml:2:33: " + deep},
      // A quoted scalar after a flow collection is one: eight MiB of it is held at once, no more.
      {"a quote after a flow collection at the top", fill("[a] '", "["), "in.yaml:1:1: more than 524288 bytes"},
      {"brackets after a block scalar's end", fill("- a: |\n    x\n  b: ", "["), "in.yaml:3:38: " + deep},
      {"deep nesting mixed with quoted scalars", fill(std::string(20, '[') + "\"a\", 'b', ", "["),
       "in.yaml:1:43: " + deep},
      {"a tag holding a quote", fill("[!a'", "["), "in.yaml:1:36: " + deep},
      // Not nesting: a quoted scalar after a JSON-like key is one (unterminated here).
      {"a quote after a quoted key", fill("{\"a\":'", "["), "in.yaml:"},
      // No bracket past the limit, but a flow collection that could be a key: yaml-cpp
      // holds every token of it (about 150 bytes per byte) until it closes.
      {"a long flow sequence in a flow sequence", fill("x: [[", "1,"), "in.yaml:1:4: more than 524288 bytes of YAML"},
      {"a long flow map as a block entry", fill("- {", "a: 1, "), "in.yaml:1:"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const auto [mib, message] = ChildParse(c.text);
    CHECK_THAT(message, StartsWith(c.message));
    CHECK(message.find('\n') == std::string::npos);
    if (!kSanitized && mib >= 0) CHECK(mib <= 200);
  }
  // A long flow collection where no key can start is read (rows of a block mapping's value).
  std::string rows = "dimension: 2\nedges: [[0, 1]]\ntarget: [[0, 0]";
  for (int i = 1; i < 150000; ++i) rows += ", [" + std::to_string(i) + ", 0]";
  REQUIRE(rows.size() > (1u << 20));
  const auto [mib, message] = ChildParse(rows + "]\n");
  CHECK(message.empty());
  if (!kSanitized && mib >= 0) CHECK(mib <= 256);
}
