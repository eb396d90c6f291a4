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
#include "lib/internal/strict_json.h"
#include "lib/sha256.h"

namespace bearing_cert {
namespace {

using nlohmann::json;

using internal::PrintableKey;

class Parser {
 public:
  Parser(const std::string& source, const FormationLimits& limits) : source_(source), limits_(limits) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& msg) const {
    throw InputError(source_ + ": " + key + ": " + msg);
  }
  [[noreturn]] void Fail(const std::string& key, const json& value, const std::string& rule) const {
    Fail(key, Show(value) + ": " + rule);
  }

  static std::string Show(const json& v) { return internal::ShowJson(v); }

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

}  // namespace

Formation ParseFormation(const std::string& text, const std::string& source, const FormationLimits& limits) {
  const json root = internal::ParseStrictJson(text, source, limits.max_json_depth, "a formation file");
  return Parser(source, limits).Parse(root);
}

namespace {

std::string ReadFormationBytes(const std::string& path, const FormationLimits& limits) {
  return internal::ReadInputBytes(path, limits.max_file_bytes, "formation file");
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
