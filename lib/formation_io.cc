#include "lib/formation_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "lib/errors.h"
#include "lib/internal/format.h"
#include "lib/internal/strict_json.h"
#include "lib/internal/yaml_to_json.h"
#include "lib/sha256.h"

namespace bearing_cert {
namespace {

using nlohmann::json;

using internal::PrintableKey;

// One violation: the key, what follows it in the full message (the value when
// it is shown, then the rule), and the rule alone (for the summary of the
// further errors).
struct Issue {
  std::string key, detail, rule;
};

// Checks a formation file's JSON value (parsed from JSON or converted from
// YAML) against the schema of README "Formation files". Errors are collected:
// every check that does not depend on an earlier failure still runs (every bad
// row, edge, leader and gain is reported), and at the end they are thrown
// together as one line, the first in full, the others as "KEY: RULE"; at most
// limits.max_errors, and a size limit stops the parse at once.
class Parser {
 public:
  // ":LINE:COL" of the value a key names in the file, or "" (JSON files: none).
  using Locate = std::function<std::string(const std::string& key)>;

  Parser(const std::string& source, const FormationLimits& limits, Locate locate = nullptr)
      : source_(source), limits_(limits), locate_(std::move(locate)) {}

  Formation Parse(const json& root);

 private:
  static constexpr double kMaxCoordinate = 1e150;
  static constexpr double kMinEdgeLength = 1e-140;

  // The rows of `target` or `initial` as read.
  struct Rows {
    bool array = false;  // the value is an array: `size` rows
    size_t size = 0;
    VecX p;                // size * d coordinates when d is known
    std::vector<char> ok;  // row i is d valid coordinates
    bool all_ok = false;   // every row and the number of rows are right
  };

  static std::string Show(const json& v) { return internal::ShowJson(v); }

  // Records an error; the parse goes on with what does not depend on it.
  void Error(const std::string& key, const std::string& msg) { Add(Issue{key, msg, msg}); }
  void Error(const std::string& key, const json& value, const std::string& rule) {
    Add(Issue{key, Show(value) + ": " + rule, rule});
  }
  // Records an error after which nothing is worth checking (a size limit) and throws.
  [[noreturn]] void Fatal(const std::string& key, const std::string& msg) {
    Error(key, msg);
    Throw();
  }

  void Add(Issue issue) {
    if (static_cast<int>(issues_.size()) >= std::max(1, limits_.max_errors)) {
      truncated_ = true;
      Throw();
    }
    issues_.push_back(std::move(issue));
  }

  [[noreturn]] void Throw() const {
    const Issue& first = issues_.front();
    const std::string where = locate_ ? locate_(first.key) : "";
    std::string m = source_ + where + ": " + first.key + ": " + first.detail;
    if (issues_.size() > 1) {
      m += "; and " + std::to_string(issues_.size() - 1) + " more: ";
      for (size_t k = 1; k < issues_.size(); ++k) m += (k > 1 ? "; " : "") + issues_[k].key + ": " + issues_[k].rule;
    }
    if (truncated_) m += "; ...";
    throw InputError(m);
  }

  std::optional<double> Number(const std::string& key, const json& v) {
    if (!v.is_number()) {
      Error(key, v, "must be a number");
      return std::nullopt;
    }
    const double x = v.get<double>();
    if (!std::isfinite(x)) {
      Error(key, v, "must be a finite number");
      return std::nullopt;
    }
    return x;
  }

  // Coordinates are bounded so that squared distances and their products stay
  // finite doubles: |x| <= 1e150.
  std::optional<double> Coordinate(const std::string& key, const json& v) {
    const std::optional<double> x = Number(key, v);
    if (x && std::abs(*x) > kMaxCoordinate) {
      Error(key, v, "|coordinate| must be at most 1e150 so that squared distances stay finite");
      return std::nullopt;
    }
    return x;
  }

  std::optional<long long> Integer(const std::string& key, const json& v) {
    if (!v.is_number_integer()) {
      Error(key, v, "must be an integer");
      return std::nullopt;
    }
    if (v.is_number_unsigned()) {
      const auto u = v.get<unsigned long long>();
      if (u > static_cast<unsigned long long>(1LL << 62)) {
        Error(key, v, "is out of range");
        return std::nullopt;
      }
      return static_cast<long long>(u);
    }
    return v.get<long long>();
  }

  // d = 0 while the dimension is unknown (rows are then checked but not their
  // length); inferred_from >= 0: d is the length of that row of target.
  Rows ReadRows(const std::string& key, const json& v, int d, long long expect_rows, long long inferred_from) {
    Rows r;
    const std::string each = d > 0 ? std::to_string(d) : std::string("d");
    if (!v.is_array()) {
      Error(key, v, "must be an array of rows, each of " + each + " numbers");
      return r;
    }
    r.array = true;
    r.size = v.size();
    bool good = d > 0;
    if (expect_rows >= 0 && static_cast<long long>(v.size()) != expect_rows) {
      Error(key, "has " + std::to_string(v.size()) + " rows: must have one row per agent of target (" +
                     std::to_string(expect_rows) + ")");
      good = false;
    }
    if (v.size() > static_cast<size_t>(limits_.max_agents))
      Fatal(key, "has " + std::to_string(v.size()) + " rows: at most " + std::to_string(limits_.max_agents) +
                     " agents are supported");
    if (d > 0) r.p.resize(static_cast<Eigen::Index>(v.size()) * d);
    r.ok.assign(v.size(), 0);
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string ki = key + "[" + std::to_string(i) + "]";
      const json& row = v[i];
      if (!row.is_array()) {
        Error(ki, row, "must be an array of " + each + " numbers");
        good = false;
        continue;
      }
      if (d > 0 && static_cast<int>(row.size()) != d) {
        if (inferred_from >= 0)
          Error(ki, row,
                "has " + std::to_string(row.size()) + " numbers but target[" + std::to_string(inferred_from) +
                    "] has " + std::to_string(d) + ": give \"dimension\" or make the rows agree");
        else
          Error(ki, row, "has " + std::to_string(row.size()) + " numbers: must have dimension = " + std::to_string(d));
        good = false;
        continue;
      }
      bool row_ok = d > 0;
      for (size_t k = 0; k < row.size(); ++k) {
        const std::optional<double> x = Coordinate(ki + "[" + std::to_string(k) + "]", row[k]);
        if (!x)
          row_ok = false;
        else if (d > 0)
          r.p[static_cast<Eigen::Index>(i) * d + static_cast<Eigen::Index>(k)] = *x;
      }
      r.ok[i] = row_ok;
      good = good && row_ok;
    }
    r.all_ok = good;
    return r;
  }

  std::optional<double> Gain(const json& gains, const char* name) {
    if (!gains.contains(name)) return std::nullopt;
    const std::string key = std::string("gains.") + name;
    const std::optional<double> x = Number(key, gains[name]);
    if (x && !(*x > 0)) {
      Error(key, gains[name], "must be > 0");
      return std::nullopt;
    }
    return x;
  }

  std::string source_;
  FormationLimits limits_;
  Locate locate_;
  std::vector<Issue> issues_;
  bool truncated_ = false;
};

Formation Parser::Parse(const json& root) {
  if (!root.is_object()) {
    Error("(top level)", root, "must be a JSON object");
    Throw();
  }
  static const std::set<std::string> kKeys = {"name",    "dimension", "target", "edges",
                                              "leaders", "initial",   "gains",  "gamma"};
  for (auto it = root.begin(); it != root.end(); ++it)
    if (!kKeys.count(it.key()))
      Error(PrintableKey(it.key()),
            "unknown key: allowed keys are name, dimension, target, edges, leaders, "
            "initial, gains, gamma");
  Formation f;
  if (root.contains("name")) {
    if (!root["name"].is_string())
      Error("name", root["name"], "must be a string");
    else
      f.name = root["name"].get<std::string>();
  }

  // The dimension: given, or the length of target's first row.
  int d = 0;                     // 0 while unknown
  long long inferred_from = -1;  // the row of target d was read from
  if (root.contains("dimension")) {
    const json& v = root["dimension"];
    if (const std::optional<long long> dd = Integer("dimension", v)) {
      if (*dd < 2)
        Error("dimension", v, "must be >= 2");
      else if (*dd > limits_.max_dimension)
        Error("dimension", v, "must be <= " + std::to_string(limits_.max_dimension));
      else
        d = static_cast<int>(*dd);
    }
  } else if (root.contains("target") && root["target"].is_array()) {
    const json& t = root["target"];
    for (size_t i = 0; i < t.size(); ++i) {
      if (!t[i].is_array()) continue;  // reported with the rows
      const size_t len = t[i].size();
      const std::string why =
          "is missing and target[" + std::to_string(i) + "] has " + std::to_string(len) + " numbers: ";
      if (len < 2)
        Error("dimension", why + "must be an integer >= 2 (give \"dimension\" or fix the rows)");
      else if (len > static_cast<size_t>(limits_.max_dimension))
        Error("dimension", why + "must be <= " + std::to_string(limits_.max_dimension));
      else {
        d = static_cast<int>(len);
        inferred_from = static_cast<long long>(i);
      }
      break;
    }
  }
  f.d = d;

  Rows target;
  if (!root.contains("target")) {
    Error("target", "is missing: must be n rows of d numbers (p*)");
  } else {
    target = ReadRows("target", root["target"], d, -1, inferred_from);
    if (target.array && target.size < 2) Error("target", root["target"], "must have at least 2 agents");
    if (target.all_ok) f.target = target.p;
  }
  const bool n_known = target.array;  // the number of agents is the number of rows
  const long long n = static_cast<long long>(target.size);
  auto target_row = [&](long long i) { return target.p.segment(static_cast<Eigen::Index>(i) * d, d); };
  auto target_row_ok = [&](long long i) { return d > 0 && target.ok[static_cast<size_t>(i)] != 0; };

  std::vector<size_t> edge_at;  // the index in the file of each edge of f.edges
  if (!root.contains("edges")) {
    Error("edges", "is missing: must be a list of [i, j] pairs");
  } else if (const json& edges = root["edges"]; !edges.is_array()) {
    Error("edges", edges, "must be an array of [i, j] pairs of agent indices");
  } else {
    if (static_cast<long long>(edges.size()) > limits_.max_edges)
      Fatal("edges", "has " + std::to_string(edges.size()) + " entries: at most " + std::to_string(limits_.max_edges) +
                         " are supported");
    std::set<std::pair<long long, long long>> seen;
    for (size_t k = 0; k < edges.size(); ++k) {
      // One error per edge: the first of its rules it breaks.
      const std::string key = "edges[" + std::to_string(k) + "]";
      const json& e = edges[k];
      if (!e.is_array() || e.size() != 2) {
        Error(key, e, "must be a pair [i, j] of agent indices");
        continue;
      }
      long long ij[2] = {0, 0};
      bool good = n_known;  // without a number of agents no index can be checked
      for (int t = 0; t < 2 && good; ++t) {
        const std::optional<long long> x = Integer(key + "[" + std::to_string(t) + "]", e[t]);
        if (!x) {
          good = false;
        } else if (*x < 0 || *x >= n) {
          Error(key, e,
                "agent index " + std::to_string(*x) + " is out of range: indices are 0-based, 0 <= i < " +
                    std::to_string(n));
          good = false;
        } else {
          ij[t] = *x;
        }
      }
      if (!good) continue;
      if (ij[0] == ij[1]) {
        Error(key, e, "is a self edge: an edge must join two different agents");
        continue;
      }
      if (!seen.insert({std::min(ij[0], ij[1]), std::max(ij[0], ij[1])}).second) {
        Error(key, e, "duplicates an earlier edge: list each undirected edge once");
        continue;
      }
      const Edge edge{static_cast<int>(ij[0]), static_cast<int>(ij[1])};
      if (target_row_ok(edge.i) && target_row_ok(edge.j)) {
        if (target_row(edge.i) == target_row(edge.j)) {
          Error(key, e,
                "joins agents " + std::to_string(edge.i) + " and " + std::to_string(edge.j) +
                    " that coincide in target: the bearing is undefined");
          continue;
        }
        const double len = (target_row(edge.j) - target_row(edge.i)).norm();
        if (!(len >= kMinEdgeLength)) {
          Error(key, e,
                "joins agents " + std::to_string(edge.i) + " and " + std::to_string(edge.j) + " only " +
                    internal::Num(len) + " apart in target: edge lengths must be at least 1e-140");
          continue;
        }
      }
      f.edges.push_back(edge);
      edge_at.push_back(k);
    }
  }

  bool leaders_ok = false;
  if (root.contains("leaders")) {
    const json& l = root["leaders"];
    if (!l.is_array()) {
      Error("leaders", l, "must be an array of agent indices");
    } else {
      std::set<int> ls;
      bool good = n_known;
      for (size_t k = 0; k < l.size(); ++k) {
        const std::string key = "leaders[" + std::to_string(k) + "]";
        const std::optional<long long> i = Integer(key, l[k]);
        if (!i || !n_known) {
          good = false;
        } else if (*i < 0 || *i >= n) {
          Error(key, l[k], "is out of range: indices are 0-based, 0 <= i < " + std::to_string(n));
          good = false;
        } else if (!ls.insert(static_cast<int>(*i)).second) {
          Error(key, l[k], "is listed twice");
          good = false;
        }
      }
      if (good) {
        if (ls.size() < 2)
          Error("leaders", l, "must list at least 2 agents (leader-follower mode needs n_l >= 2)");
        else if (static_cast<long long>(ls.size()) >= n)
          Error("leaders", l, "must leave at least one follower");
        else
          leaders_ok = true;
      }
      if (leaders_ok) f.leaders.assign(ls.begin(), ls.end());
    }
  }

  if (root.contains("initial")) {
    const Rows init = ReadRows("initial", root["initial"], d, n_known ? n : -1, -1);
    if (init.all_ok && n_known) {
      f.initial = init.p;
      auto row = [&](long long i) { return init.p.segment(static_cast<Eigen::Index>(i) * d, d); };
      for (size_t k = 0; k < f.edges.size(); ++k) {
        const Edge& e = f.edges[k];
        const double len = (row(e.j) - row(e.i)).norm();
        if (!(len >= kMinEdgeLength))
          Error("initial", "agents " + std::to_string(e.i) + " and " + std::to_string(e.j) + " of edges[" +
                               std::to_string(edge_at[k]) + "] " +
                               (len == 0 ? std::string("coincide") : "are only " + internal::Num(len) + " apart") +
                               ": the bearing is undefined (edge lengths must be at least 1e-140)");
      }
      if (leaders_ok) {
        for (int l : f.leaders)
          if (target_row_ok(l) && row(l) != target_row(l))
            Error("initial[" + std::to_string(l) + "]",
                  "leader " + std::to_string(l) + " must start at its target position (leaders stay still)");
      }
    }
  }

  if (root.contains("gains")) {
    const json& g = root["gains"];
    if (!g.is_object()) {
      Error("gains", g, "must be an object with keys a, b, h, T and optionally T_bar");
    } else {
      static const std::set<std::string> kGainKeys = {"a", "b", "h", "T", "T_bar"};
      for (auto it = g.begin(); it != g.end(); ++it)
        if (!kGainKeys.count(it.key()))
          Error("gains." + PrintableKey(it.key()), "unknown key: allowed keys are a, b, h, T, T_bar");
      f.gains.a = Gain(g, "a");
      f.gains.b = Gain(g, "b");
      f.gains.h = Gain(g, "h");
      f.gains.T = Gain(g, "T");
      f.gains.T_bar = Gain(g, "T_bar");
      if (f.gains.T_bar && !g.contains("T"))
        Error("gains.T_bar", g["T_bar"], "needs gains.T as well");
      else if (f.gains.T_bar && f.gains.T && !(*f.gains.T_bar > *f.gains.T))
        Error("gains.T_bar", g["T_bar"], "must be greater than gains.T = " + internal::Num(*f.gains.T));
    }
  }
  if (root.contains("gamma")) {
    const std::optional<double> g = Number("gamma", root["gamma"]);
    if (g && !(*g > 0))
      Error("gamma", root["gamma"], "must be > 0");
    else
      f.gamma = g;
  }
  if (!issues_.empty()) Throw();
  return f;
}

}  // namespace

Formation ParseFormation(const std::string& text, const std::string& source, const FormationLimits& limits) {
  const json root = internal::ParseStrictJson(text, source, limits.max_json_depth, "a formation file");
  return Parser(source, limits).Parse(root);
}

Formation ParseFormationYaml(const std::string& text, const std::string& source, const FormationLimits& limits) {
  if (static_cast<long long>(text.size()) > limits.max_yaml_bytes)
    throw InputError(source + ": is " + std::to_string(text.size()) + " bytes: YAML formation files are limited to " +
                     std::to_string(limits.max_yaml_bytes) + " bytes: write larger formations as JSON");
  const json root = internal::ParseStrictYaml(text, source, limits.max_json_depth, "a formation file");
  return Parser(source, limits, [&text](const std::string& key) { return internal::YamlPosition(text, key); })
      .Parse(root);
}

bool IsYamlPath(const std::string& path) {
  auto ends_with = [&path](const std::string& ext) {
    if (path.size() < ext.size()) return false;
    for (size_t k = 0; k < ext.size(); ++k)
      if (std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + k])) != ext[k]) return false;
    return true;
  };
  return ends_with(".yaml") || ends_with(".yml");
}

namespace {

std::string ReadFormationBytes(const std::string& path, const FormationLimits& limits) {
  if (IsYamlPath(path))
    return internal::ReadInputBytes(path, std::min(limits.max_file_bytes, limits.max_yaml_bytes),
                                    "YAML formation file");
  return internal::ReadInputBytes(path, limits.max_file_bytes, "formation file");
}

}  // namespace

Source LoadSource(const std::string& path, const FormationLimits& limits) {
  Source s;
  s.path = path;
  const std::string bytes = ReadFormationBytes(path, limits);
  s.sha256 = Sha256Hex(bytes);
  s.formation = IsYamlPath(path) ? ParseFormationYaml(bytes, path, limits) : ParseFormation(bytes, path, limits);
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
