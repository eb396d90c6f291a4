// RapidCheck generators of random formations: connected graphs (a random
// spanning tree plus random extra edges, deduplicated) on distinct points
// with small integer or dyadic coordinates, so exact cross-checks apply.
#pragma once

#include <algorithm>
#include <ostream>
#include <set>
#include <utility>
#include <vector>

#include <rapidcheck.h>

#include "lib/formation.h"
#include "lib/formation_io.h"
#include "lib/geometry.h"

namespace bearing_cert {
/// Counterexamples print as formation files (RapidCheck finds this by ADL).
inline void showValue(const Formation& f, std::ostream& os) { os << FormationToJson(f); }
}  // namespace bearing_cert

namespace bc_test {

/// Uniform integer in [min, max) whatever the current size. RapidCheck's
/// inRange scales the range with the size (small sizes give values near min,
/// i.e. collinear points and sparse graphs); shrinking still goes towards min.
template <typename T>
rc::Gen<T> Uni(T min, T max) {
  return rc::gen::resize(100, rc::gen::inRange<T>(min, max));
}

using bearing_cert::Edge;
using bearing_cert::Formation;
using bearing_cert::VecX;

struct FormationShape {
  int d = 2;
  int n_min = 3, n_max = 8;
  int range = 8;      ///< integer grid [-range, range]^d before the dyadic shift
  int max_shift = 2;  ///< coordinates k / 2^s with s ∈ [0, max_shift]
  bool allow_leaders = false;
  bool tree_only = false;  ///< no extra edges (never rigid for n ≥ 3)
  bool dense = false;      ///< many extra edges (usually rigid)
};

/// n distinct grid points: each drawn point that collides is moved to the
/// next free grid cell (deterministic, so shrinking stays meaningful).
inline std::vector<std::vector<int>> DistinctGridPoints(int d, int n, int range) {
  std::set<std::vector<int>> used;
  std::vector<std::vector<int>> out;
  for (int i = 0; i < n; ++i) {
    std::vector<int> c = *rc::gen::container<std::vector<int>>(d, Uni(-range, range + 1));
    while (used.count(c)) {
      for (int k = 0; k < d; ++k) {  // odometer step through the grid
        if (++c[k] <= range) break;
        c[k] = -range;
      }
    }
    used.insert(c);
    out.push_back(c);
  }
  return out;
}

/// Random spanning tree on n agents plus extra edges, each undirected edge once.
inline std::vector<Edge> ConnectedGraph(int n, bool tree_only, bool dense) {
  std::set<std::pair<int, int>> seen;
  std::vector<Edge> edges;
  auto add = [&](int i, int j, bool flip) {
    if (i == j || !seen.insert({std::min(i, j), std::max(i, j)}).second) return;
    edges.push_back(flip ? Edge{j, i} : Edge{i, j});
  };
  for (int i = 1; i < n; ++i) add(*Uni(0, i), i, *rc::gen::arbitrary<bool>());
  if (!tree_only) {
    const int pairs = n * (n - 1) / 2;
    const int extra = dense ? *Uni(pairs / 2, pairs + 1) : *Uni(0, pairs + 1);
    for (int k = 0; k < extra; ++k) add(*Uni(0, n), *Uni(0, n), *rc::gen::arbitrary<bool>());
  }
  return edges;
}

inline rc::Gen<Formation> GenFormation(FormationShape s) {
  return rc::gen::exec([s] {
    Formation f;
    f.name = "random";
    f.d = s.d;
    const int n = *Uni(s.n_min, s.n_max + 1);
    const int shift = *Uni(0, s.max_shift + 1);
    const auto pts = DistinctGridPoints(s.d, n, s.range);
    f.target.resize(s.d * n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < s.d; ++k) f.target[i * s.d + k] = std::ldexp(static_cast<double>(pts[i][k]), -shift);
    f.edges = ConnectedGraph(n, s.tree_only, s.dense);
    if (s.allow_leaders && n >= 3 && *rc::gen::arbitrary<bool>()) {
      const int nl = *Uni(2, n);
      for (int l = 0; l < nl; ++l) f.leaders.push_back(l);
    }
    return f;
  });
}

/// Agents exactly on a line c + t·u with integer c, u, t: never rigid for n ≥ 3.
inline rc::Gen<Formation> GenCollinearFormation(int d) {
  return rc::gen::exec([d] {
    Formation f;
    f.name = "collinear";
    f.d = d;
    const int n = *Uni(3, 7);
    std::vector<int> u = *rc::gen::container<std::vector<int>>(d, Uni(-3, 4));
    if (std::all_of(u.begin(), u.end(), [](int x) { return x == 0; })) u[0] = 1;
    const std::vector<int> c = *rc::gen::container<std::vector<int>>(d, Uni(-5, 6));
    std::set<int> ts;
    while (static_cast<int>(ts.size()) < n) {
      int t = *Uni(-10, 11);
      while (ts.count(t)) t = t == 10 ? -10 : t + 1;  // next free value: terminates
      ts.insert(t);
    }
    f.target.resize(d * n);
    int i = 0;
    for (int t : ts) {
      for (int k = 0; k < d; ++k) f.target[i * d + k] = c[k] + t * u[k];
      ++i;
    }
    f.edges = ConnectedGraph(n, false, *rc::gen::arbitrary<bool>());
    return f;
  });
}

/// Adds an initial condition (a small dyadic perturbation of the target,
/// leaders fixed), gains and γ, so that design and certify can run.
inline void AddProblem(Formation* f) {
  const int d = f->d, n = f->n();
  const double dmin = bearing_cert::MinDistance(d, f->target).distance;
  // ‖δ‖ up to about 0.3·d_min/√n: (7) may or may not hold for the chosen γ.
  const double unit = dmin / (8.0 * n);
  VecX p0 = f->target;
  const std::vector<bool> leader = f->leader_mask();
  for (int i = 0; i < n; ++i) {
    if (leader[i]) continue;
    for (int k = 0; k < d; ++k) p0[i * d + k] += unit * *Uni(-4, 5) / 4.0;
  }
  f->initial = p0;
  f->gains.a = *Uni(1, 11) / 10.0;
  f->gains.b = *rc::gen::element(0.3, 1.0, 5.0, 50.0, 500.0);
  f->gains.h = *Uni(1, 7);
  f->gains.T = *Uni(1, 11);
  f->gains.T_bar.reset();
  if (*rc::gen::arbitrary<bool>()) f->gains.T_bar = *f->gains.T * (1 + *Uni(1, 20) / 100.0);
  f->gamma = dmin * *Uni(1, 10) / 10.0;
}

}  // namespace bc_test
