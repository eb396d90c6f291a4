// Small helpers to build formations in tests and to load the bundled examples.
#pragma once

#include <initializer_list>
#include <string>
#include <vector>

#include "lib/formation.h"
#include "lib/formation_io.h"

namespace bc_test {

using bearing_cert::Edge;
using bearing_cert::Formation;
using bearing_cert::VecX;

/// Stacks rows of d numbers into p = col(p_1..p_n).
inline VecX Stack(std::initializer_list<std::initializer_list<double>> rows) {
  std::vector<double> flat;
  for (const auto& r : rows)
    for (double x : r) flat.push_back(x);
  return Eigen::Map<VecX>(flat.data(), static_cast<Eigen::Index>(flat.size()));
}

inline std::vector<Edge> Edges(std::initializer_list<std::pair<int, int>> list) {
  std::vector<Edge> out;
  for (auto [i, j] : list) out.push_back({i, j});
  return out;
}

inline std::vector<Edge> CompleteGraph(int n) {
  std::vector<Edge> out;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) out.push_back({i, j});
  return out;
}

inline Formation MakeFormation(int d, const VecX& target, std::vector<Edge> edges, std::vector<int> leaders = {}) {
  Formation f;
  f.name = "test";
  f.d = d;
  f.target = target;
  f.edges = std::move(edges);
  f.leaders = std::move(leaders);
  return f;
}

/// Gains, gamma and initial condition, as design/certify need them.
inline void SetProblem(Formation* f, const VecX& initial, double a, double b, double h, double T, double gamma,
                       std::optional<double> T_bar = std::nullopt) {
  f->initial = initial;
  f->gains.a = a;
  f->gains.b = b;
  f->gains.h = h;
  f->gains.T = T;
  f->gains.T_bar = T_bar;
  f->gamma = gamma;
}

inline std::string ExamplePath(const std::string& name) { return std::string(BC_SOURCE_DIR) + "/examples/" + name; }

inline Formation Example(const std::string& name) { return bearing_cert::LoadFormation(ExamplePath(name)); }

/// The unit cube [-1,1]^3 of paper §V with the complete graph.
inline Formation CubeK8() {
  VecX p(24);
  int k = 0;
  for (int x : {-1, 1})
    for (int y : {-1, 1})
      for (int z : {-1, 1}) {
        p[k++] = x;
        p[k++] = y;
        p[k++] = z;
      }
  return MakeFormation(3, p, CompleteGraph(8));
}

}  // namespace bc_test
