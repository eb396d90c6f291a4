#include "lib/formation_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "lib/errors.h"
#include "lib/internal/format.h"
#include "lib/sha256.h"

namespace bearing_cert {
namespace {

using nlohmann::json;

// A key as it may appear in a one-line message: as is when it is printable
// ASCII, else JSON-quoted with \u escapes (never raw control or non-ASCII bytes).
std::string PrintableKey(const std::string& key) {
  const bool plain = !key.empty() && std::all_of(key.begin(), key.end(), [](char c) {
    return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f;
  });
  if (plain) return key;
  try {
    return json(key).dump(-1, ' ', true, json::error_handler_t::replace);
  } catch (...) {
    return "<unprintable key>";
  }
}

class Parser {
 public:
  Parser(const std::string& source, const FormationLimits& limits) : source_(source), limits_(limits) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& msg) const {
    throw InputError(source_ + ": " + key + ": " + msg);
  }
  [[noreturn]] void Fail(const std::string& key, const json& value, const std::string& rule) const {
    Fail(key, Show(value) + ": " + rule);
  }

  static std::string Show(const json& v) {
    std::string s;
    try {
      s = v.dump(-1, ' ', false, json::error_handler_t::replace);
    } catch (...) {
      s = "<unprintable>";
    }
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
  }

  double Number(const std::string& key, const json& v) const {
    if (!v.is_number()) Fail(key, v, "must be a number");
    double x = v.get<double>();
    if (!std::isfinite(x)) Fail(key, v, "must be a finite number");
    return x;
  }

  // Coordinates are bounded so that squared distances and their products stay
  // finite doubles: |x| <= 1e150.
  double Coordinate(const std::string& key, const json& v) const {
    const double x = Number(key, v);
    if (std::abs(x) > kMaxCoordinate)
      Fail(key, v, "|coordinate| must be at most 1e150 so that squared distances stay finite");
    return x;
  }
  static constexpr double kMaxCoordinate = 1e150;
  static constexpr double kMinEdgeLength = 1e-140;

  long long Integer(const std::string& key, const json& v) const {
    if (!v.is_number_integer()) Fail(key, v, "must be an integer");
    if (v.is_number_unsigned()) {
      auto u = v.get<unsigned long long>();
      if (u > static_cast<unsigned long long>(1LL << 62)) Fail(key, v, "is out of range");
      return static_cast<long long>(u);
    }
    return v.get<long long>();
  }

  VecX Rows(const std::string& key, const json& v, int d, int expect_rows) const {
    if (!v.is_array()) Fail(key, v, "must be an array of rows, each of " + std::to_string(d) + " numbers");
    if (expect_rows >= 0 && static_cast<int>(v.size()) != expect_rows)
      Fail(key, "has " + std::to_string(v.size()) + " rows: must have one row per agent of target (" +
                    std::to_string(expect_rows) + ")");
    if (v.size() > static_cast<size_t>(limits_.max_agents))
      Fail(key, "has " + std::to_string(v.size()) + " rows: at most " + std::to_string(limits_.max_agents) +
                    " agents are supported");
    VecX p(static_cast<Eigen::Index>(v.size()) * d);
    for (size_t i = 0; i < v.size(); ++i) {
      std::string ki = key + "[" + std::to_string(i) + "]";
      const json& row = v[i];
      if (!row.is_array()) Fail(ki, row, "must be an array of " + std::to_string(d) + " numbers");
      if (static_cast<int>(row.size()) != d)
        Fail(ki, row, "has " + std::to_string(row.size()) + " numbers: must have dimension = " + std::to_string(d));
      for (int k = 0; k < d; ++k)
        p[static_cast<Eigen::Index>(i) * d + k] = Coordinate(ki + "[" + std::to_string(k) + "]", row[k]);
    }
    return p;
  }

  std::optional<double> Gain(const json& gains, const char* name) const {
    if (!gains.contains(name)) return std::nullopt;
    std::string key = std::string("gains.") + name;
    double x = Number(key, gains[name]);
    if (!(x > 0)) Fail(key, gains[name], "must be > 0");
    return x;
  }

  Formation Parse(const json& root) const {
    if (!root.is_object()) Fail("(top level)", root, "must be a JSON object");
    static const std::set<std::string> kKeys = {"name",    "dimension", "target", "edges",
                                                "leaders", "initial",   "gains",  "gamma"};
    for (auto it = root.begin(); it != root.end(); ++it)
      if (!kKeys.count(it.key()))
        Fail(PrintableKey(it.key()),
             "unknown key: allowed keys are name, dimension, target, edges, leaders, "
             "initial, gains, gamma");
    Formation f;
    if (root.contains("name")) {
      if (!root["name"].is_string()) Fail("name", root["name"], "must be a string");
      f.name = root["name"].get<std::string>();
    }
    if (!root.contains("dimension")) Fail("dimension", "is missing: must be an integer >= 2");
    long long d = Integer("dimension", root["dimension"]);
    if (d < 2) Fail("dimension", root["dimension"], "must be >= 2");
    if (d > limits_.max_dimension)
      Fail("dimension", root["dimension"], "must be <= " + std::to_string(limits_.max_dimension));
    f.d = static_cast<int>(d);

    if (!root.contains("target")) Fail("target", "is missing: must be n rows of d numbers (p*)");
    f.target = Rows("target", root["target"], f.d, -1);
    const int n = f.n();
    if (n < 2) Fail("target", root["target"], "must have at least 2 agents");

    if (!root.contains("edges")) Fail("edges", "is missing: must be a list of [i, j] pairs");
    const json& edges = root["edges"];
    if (!edges.is_array()) Fail("edges", edges, "must be an array of [i, j] pairs of agent indices");
    if (static_cast<long long>(edges.size()) > limits_.max_edges)
      Fail("edges", "has " + std::to_string(edges.size()) + " entries: at most " + std::to_string(limits_.max_edges) +
                        " are supported");
    std::set<std::pair<int, int>> seen;
    for (size_t k = 0; k < edges.size(); ++k) {
      std::string key = "edges[" + std::to_string(k) + "]";
      const json& e = edges[k];
      if (!e.is_array() || e.size() != 2) Fail(key, e, "must be a pair [i, j] of agent indices");
      long long ij[2];
      for (int t = 0; t < 2; ++t) {
        ij[t] = Integer(key + "[" + std::to_string(t) + "]", e[t]);
        if (ij[t] < 0 || ij[t] >= n)
          Fail(key, e,
               "agent index " + std::to_string(ij[t]) + " is out of range: indices are 0-based, 0 <= i < " +
                   std::to_string(n));
      }
      if (ij[0] == ij[1]) Fail(key, e, "is a self edge: an edge must join two different agents");
      auto lo = std::min(ij[0], ij[1]), hi = std::max(ij[0], ij[1]);
      if (!seen.insert({static_cast<int>(lo), static_cast<int>(hi)}).second)
        Fail(key, e, "duplicates an earlier edge: list each undirected edge once");
      Edge edge{static_cast<int>(ij[0]), static_cast<int>(ij[1])};
      if (f.target.segment(edge.i * f.d, f.d) == f.target.segment(edge.j * f.d, f.d))
        Fail(key, e,
             "joins agents " + std::to_string(edge.i) + " and " + std::to_string(edge.j) +
                 " that coincide in target: the bearing is undefined");
      const double len = (f.target.segment(edge.j * f.d, f.d) - f.target.segment(edge.i * f.d, f.d)).norm();
      if (!(len >= kMinEdgeLength))
        Fail(key, e,
             "joins agents " + std::to_string(edge.i) + " and " + std::to_string(edge.j) + " only " +
                 internal::Num(len) + " apart in target: edge lengths must be at least 1e-140");
      f.edges.push_back(edge);
    }

    if (root.contains("leaders")) {
      const json& l = root["leaders"];
      if (!l.is_array()) Fail("leaders", l, "must be an array of agent indices");
      std::set<int> ls;
      for (size_t k = 0; k < l.size(); ++k) {
        std::string key = "leaders[" + std::to_string(k) + "]";
        long long i = Integer(key, l[k]);
        if (i < 0 || i >= n) Fail(key, l[k], "is out of range: indices are 0-based, 0 <= i < " + std::to_string(n));
        if (!ls.insert(static_cast<int>(i)).second) Fail(key, l[k], "is listed twice");
      }
      if (ls.size() < 2) Fail("leaders", l, "must list at least 2 agents (leader-follower mode needs n_l >= 2)");
      if (static_cast<int>(ls.size()) >= n) Fail("leaders", l, "must leave at least one follower");
      f.leaders.assign(ls.begin(), ls.end());
    }

    if (root.contains("initial")) {
      f.initial = Rows("initial", root["initial"], f.d, n);
      for (size_t k = 0; k < f.edges.size(); ++k) {
        const Edge& e = f.edges[k];
        const double len = (f.initial->segment(e.j * f.d, f.d) - f.initial->segment(e.i * f.d, f.d)).norm();
        if (!(len >= kMinEdgeLength))
          Fail("initial", "agents " + std::to_string(e.i) + " and " + std::to_string(e.j) + " of edges[" +
                              std::to_string(k) + "] " +
                              (len == 0 ? std::string("coincide") : "are only " + internal::Num(len) + " apart") +
                              ": the bearing is undefined (edge lengths must be at least 1e-140)");
      }
      if (f.leader_follower()) {
        for (int l : f.leaders)
          if (f.initial->segment(l * f.d, f.d) != f.target.segment(l * f.d, f.d))
            Fail("initial[" + std::to_string(l) + "]",
                 "leader " + std::to_string(l) + " must start at its target position (leaders stay still)");
      }
    }

    if (root.contains("gains")) {
      const json& g = root["gains"];
      if (!g.is_object()) Fail("gains", g, "must be an object with keys a, b, h, T and optionally T_bar");
      for (auto it = g.begin(); it != g.end(); ++it) {
        static const std::set<std::string> kGainKeys = {"a", "b", "h", "T", "T_bar"};
        if (!kGainKeys.count(it.key()))
          Fail("gains." + PrintableKey(it.key()), "unknown key: allowed keys are a, b, h, T, T_bar");
      }
      f.gains.a = Gain(g, "a");
      f.gains.b = Gain(g, "b");
      f.gains.h = Gain(g, "h");
      f.gains.T = Gain(g, "T");
      f.gains.T_bar = Gain(g, "T_bar");
      if (f.gains.T_bar && !f.gains.T) Fail("gains.T_bar", g["T_bar"], "needs gains.T as well");
      if (f.gains.T_bar && !(*f.gains.T_bar > *f.gains.T))
        Fail("gains.T_bar", g["T_bar"], "must be greater than gains.T = " + internal::Num(*f.gains.T));
    }
    if (root.contains("gamma")) {
      double g = Number("gamma", root["gamma"]);
      if (!(g > 0)) Fail("gamma", root["gamma"], "must be > 0");
      f.gamma = g;
    }
    return f;
  }

 private:
  std::string source_;
  FormationLimits limits_;
};

// Nesting depth without recursion, so that hostile input cannot exhaust the stack.
int MaxDepth(const std::string& text) {
  int depth = 0, best = 0;
  bool in_string = false, escape = false;
  for (char c : text) {
    if (in_string) {
      if (escape)
        escape = false;
      else if (c == '\\')
        escape = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '[' || c == '{')
      best = std::max(best, ++depth);
    else if (c == ']' || c == '}')
      --depth;
  }
  return best;
}

// Thrown by the parser callback when an object repeats a key.
struct DuplicateKey {
  std::string path;   // e.g. "edges" or "gains.a"
  size_t key_number;  // 1-based count of keys read so far, to find the position
};

// Parser callback that rejects a key repeated in the same object, at any depth:
// JSON (RFC 8259) leaves such a file's meaning open, and nlohmann would keep the
// last value silently. Tracks the path of the value being read for the message.
class DuplicateKeyGuard {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, const json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        NewElement();
        stack_.push_back(Frame{event == json::parse_event_t::object_start, {}, {}, 0});
        break;
      case json::parse_event_t::key: {
        ++keys_;
        Frame& top = stack_.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second) throw DuplicateKey{Path(), keys_};
        break;
      }
      case json::parse_event_t::value: NewElement(); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end: stack_.pop_back(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;  // objects: the keys read so far
    std::string key;             // objects: the current key
    size_t count;                // arrays: elements started so far
  };
  void NewElement() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().count;
  }
  std::string Path() const {
    std::string p;
    for (const Frame& f : stack_) {
      if (f.object)
        p += (p.empty() ? "" : ".") + PrintableKey(f.key);
      else
        p += "[" + std::to_string(f.count - 1) + "]";
    }
    return p;
  }
  std::vector<Frame> stack_;
  size_t keys_ = 0;
};

// 1-based line and column (in bytes) of the opening quote of the key_number-th
// object key of text. text is valid JSON up to that key (the parser read it), so
// a string is a key exactly when it follows '{' or ',' inside an object.
std::pair<size_t, size_t> KeyPosition(const std::string& text, size_t key_number) {
  std::vector<char> open;
  bool expect_key = false;
  size_t line = 1, col = 1, keys = 0;
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '"') {
      if (!open.empty() && open.back() == '{' && expect_key && ++keys == key_number) return {line, col};
      expect_key = false;
      for (++k, ++col; k < text.size() && text[k] != '"'; ++k, ++col)
        if (text[k] == '\\') ++k, ++col;  // strings hold no raw newline
    } else if (c == '{' || c == '[') {
      open.push_back(c);
      expect_key = c == '{';
    } else if (c == '}' || c == ']') {
      if (!open.empty()) open.pop_back();
    } else if (c == ',') {
      expect_key = !open.empty() && open.back() == '{';
    }
    if (c == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {0, 0};
}

}  // namespace

Formation ParseFormation(const std::string& text, const std::string& source, const FormationLimits& limits) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(source + ": the file is empty: expected a JSON object");
  if (MaxDepth(text) > limits.max_json_depth)
    throw InputError(source + ": JSON nested deeper than " + std::to_string(limits.max_json_depth) +
                     " levels: not a formation file");
  json root;
  DuplicateKeyGuard guard;
  try {
    root = json::parse(
        text, [&guard](int depth, json::parse_event_t event, json& parsed) { return guard(depth, event, parsed); });
  } catch (const DuplicateKey& dup) {
    const auto [line, col] = KeyPosition(text, dup.key_number);
    const std::string where = line == 0 ? "" : ":" + std::to_string(line) + ":" + std::to_string(col);
    throw InputError(source + where + ": " + dup.path +
                     ": duplicate key: each key may appear only once in an object (which value would "
                     "count is ambiguous)");
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based byte offset; turn it into line:column.
    size_t byte = e.byte == 0 ? 0 : e.byte - 1;
    size_t line = 1, col = 1;
    for (size_t k = 0; k < byte && k < text.size(); ++k) {
      if (text[k] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    auto pos = what.find("parse error");
    if (pos != std::string::npos) what = what.substr(pos);
    for (char& ch : what)  // never echo raw bytes of a hostile file
      if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) >= 0x7f) ch = '?';
    throw InputError(source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": malformed JSON: " + what);
  } catch (const json::exception& e) {
    throw InputError(source + ": malformed JSON: " + e.what());
  }
  return Parser(source, limits).Parse(root);
}

namespace {

// The file's bytes, read once, within the size limit.
std::string ReadFormationBytes(const std::string& path, const FormationLimits& limits) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0)
    throw InputError(path + ": cannot read the formation file: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path + ": is a directory, not a formation file");
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode) && !S_ISCHR(st.st_mode))
    throw InputError(path + ": is not a regular file");
  if (S_ISREG(st.st_mode) && st.st_size > limits.max_file_bytes)
    throw InputError(path + ": is " + std::to_string(st.st_size) + " bytes: formation files are limited to " +
                     std::to_string(limits.max_file_bytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the formation file: " + std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (static_cast<long long>(text.size()) > limits.max_file_bytes)
      throw InputError(path + ": is larger than " + std::to_string(limits.max_file_bytes) +
                       " bytes: not a formation file");
  }
  if (in.bad()) throw InputError(path + ": error while reading the formation file");
  return text;
}

}  // namespace

Source LoadSource(const std::string& path, const FormationLimits& limits) {
  Source s;
  s.path = path;
  const std::string bytes = ReadFormationBytes(path, limits);
  s.sha256 = Sha256Hex(bytes);
  s.formation = ParseFormation(bytes, path, limits);
  return s;
}

Formation LoadFormation(const std::string& path, const FormationLimits& limits) {
  return LoadSource(path, limits).formation;
}

std::string FormationToJson(const Formation& f) {
  json j;
  if (!f.name.empty()) j["name"] = f.name;
  j["dimension"] = f.d;
  auto rows = [&](const VecX& p) {
    json r = json::array();
    for (int i = 0; i < f.n(); ++i) {
      json row = json::array();
      for (int k = 0; k < f.d; ++k) row.push_back(p[i * f.d + k]);
      r.push_back(row);
    }
    return r;
  };
  j["target"] = rows(f.target);
  j["edges"] = json::array();
  for (const Edge& e : f.edges) j["edges"].push_back({e.i, e.j});
  if (!f.leaders.empty()) j["leaders"] = f.leaders;
  if (f.initial) j["initial"] = rows(*f.initial);
  json g = json::object();
  if (f.gains.a) g["a"] = *f.gains.a;
  if (f.gains.b) g["b"] = *f.gains.b;
  if (f.gains.h) g["h"] = *f.gains.h;
  if (f.gains.T) g["T"] = *f.gains.T;
  if (f.gains.T_bar) g["T_bar"] = *f.gains.T_bar;
  if (!g.empty()) j["gains"] = g;
  if (f.gamma) j["gamma"] = *f.gamma;
  return j.dump(1);
}

}  // namespace bearing_cert
