#include "verify/equilibrium.h"

#include <vector>

#include <gmpxx.h>

namespace bearing_cert {

StartEquilibrium DecideStartEquilibrium(const Formation& f, const VecX& p0) {
  StartEquilibrium r;
  const int d = f.d;
  if (p0 == f.target) {  // e_k = e*_k on every edge: no need to look (n = 1e5 costs 0.5 s exactly)
    r.verdict = Verdict::kVerified;
    r.reason = "p0 = p*, so every edge equals its target edge and every P_{g_ij} g*_ij = 0";
    return r;
  }
  const std::vector<bool> leader = f.leader_mask();
  bool leaders_on_target = true;
  for (int l : f.leaders)
    for (int c = 0; c < d; ++c) leaders_on_target = leaders_on_target && p0[l * d + c] == f.target[l * d + c];
  std::vector<mpq_class> e(d), es(d);
  for (size_t k = 0; k < f.edges.size(); ++k) {
    const Edge& ed = f.edges[k];
    if (leader[ed.i] && leader[ed.j]) continue;  // reaches only leader rows, where F_i = 0
    bool zero = true;
    for (int c = 0; c < d; ++c) {
      e[c] = mpq_class(p0[ed.j * d + c]) - mpq_class(p0[ed.i * d + c]);
      es[c] = mpq_class(f.target[ed.j * d + c]) - mpq_class(f.target[ed.i * d + c]);
      zero = zero && e[c] == 0;
    }
    const std::string name = "edge (" + std::to_string(ed.i) + ", " + std::to_string(ed.j) + ")";
    if (zero) {
      r.verdict = Verdict::kInconclusive;
      r.reason = name + " has length 0 at the start, where its bearing and F are undefined";
      return r;
    }
    bool parallel = true;
    for (int a = 0; a < d && parallel; ++a)
      for (int b = a + 1; b < d && parallel; ++b) parallel = e[a] * es[b] == e[b] * es[a];
    if (!parallel) {
      r.edge = static_cast<int>(k);
      if (leaders_on_target) {
        r.verdict = Verdict::kRefuted;
        r.reason = name + " is not parallel to its target edge, decided exactly, so F(delta(t0)) != 0";
      } else {
        r.verdict = Verdict::kInconclusive;
        r.reason = "a leader is off its target, so the non-parallel " + name + " does not decide F(delta(t0))";
      }
      return r;
    }
    mpq_class dot = 0;
    for (int c = 0; c < d; ++c) dot += e[c] * es[c];
    if (dot < 0) ++r.reversed;
  }
  r.verdict = Verdict::kVerified;
  r.reason = "every edge is parallel to its target edge, decided exactly (" + std::to_string(r.reversed) +
             " of them reversed), so every P_{g_ij} g*_ij = 0";
  return r;
}

Verdict ExactMinDistanceAbove(int d, const VecX& p, double gamma, int max_agents) {
  const Eigen::Index n = p.size() / d;
  if (n > max_agents) return Verdict::kInconclusive;
  const mpq_class g2 = mpq_class(gamma) * mpq_class(gamma);
  std::vector<mpq_class> q(p.size());
  for (Eigen::Index i = 0; i < p.size(); ++i) q[i] = mpq_class(p[i]);
  mpq_class s, t;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) {
      s = 0;
      for (int c = 0; c < d; ++c) {
        t = q[j * d + c] - q[i * d + c];
        s += t * t;
      }
      if (s <= g2) return Verdict::kRefuted;
    }
  return Verdict::kVerified;
}

}  // namespace bearing_cert
