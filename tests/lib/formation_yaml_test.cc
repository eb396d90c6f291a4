// Tests of YAML formation files (lib/formation_io.h ParseFormationYaml and
// lib/internal/yaml_to_json.h, issue 13 item 3): the same schema and the same
// messages as JSON apart from the source position, and every YAML hazard
// (aliases, merge keys, tags, non-string and repeated keys, several
// documents, deep nesting, non-finite numbers) refused in one line.
#include <unistd.h>

#include <cctype>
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
