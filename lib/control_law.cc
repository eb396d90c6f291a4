#include "lib/control_law.h"

#include <string>

namespace bearing_cert {

FeedbackKernel::FeedbackKernel(int dim, const VecX& target, const std::vector<Edge>& edges,
                               const std::vector<bool>& leader, double edge_alpha)
    : d(dim), n(dim > 0 ? static_cast<int>(target.size()) / dim : 0), alpha(edge_alpha) {
  if (d < 1 || d > 64)
    throw std::invalid_argument("FeedbackKernel: dimension " + std::to_string(d) + " not in [1, 64]");
  const int m = static_cast<int>(edges.size());
  ei.resize(m);
  ej.resize(m);
  estar.resize(static_cast<size_t>(m) * d);
  inv_len = InverseEdgeLengths(d, target, edges);
  for (int k = 0; k < m; ++k) {
    ei[k] = edges[k].i;
    ej[k] = edges[k].j;
    for (int c = 0; c < d; ++c) estar[k * d + c] = target[ej[k] * d + c] - target[ei[k] * d + c];
  }
  moves.assign(n, 1);
  if (!leader.empty())
    for (int i = 0; i < n; ++i) moves[i] = leader[i] ? 0 : 1;
}

FeedbackKernel::FeedbackKernel(const Formation& f, double edge_alpha)
    : FeedbackKernel(f.d, f.target, f.edges, f.leader_mask(), edge_alpha) {}

void FeedbackKernel::EvalWithDerivative(const VecX& delta, const VecX& v, VecX* F, VecX* JFv) const {
  const int dn = n * d;
  thread_local std::vector<Dual> x, y;
  x.resize(dn);
  y.resize(dn);
  for (int q = 0; q < dn; ++q) x[q] = Dual(delta[q], v[q]);
  Eval(x.data(), y.data());
  F->resize(dn);
  JFv->resize(dn);
  for (int q = 0; q < dn; ++q) {
    (*F)[q] = y[q].v;
    (*JFv)[q] = y[q].e;
  }
}

VecX BearingFeedbackTextbook(int d, const VecX& target, const VecX& p, const std::vector<Edge>& edges,
                             const std::vector<bool>& leader) {
  VecX F = VecX::Zero(p.size());
  for (const Edge& k : edges) {
    const VecX g = (p.segment(k.j * d, d) - p.segment(k.i * d, d)).normalized();
    const VecX gs = (target.segment(k.j * d, d) - target.segment(k.i * d, d)).normalized();
    const VecX pg = gs - g * g.dot(gs);  // P_g g*
    if (leader.empty() || !leader[k.i]) F.segment(k.i * d, d) -= pg;
    if (leader.empty() || !leader[k.j]) F.segment(k.j * d, d) += pg;
  }
  return F;
}

std::vector<double> InverseEdgeLengths(int d, const VecX& target, const std::vector<Edge>& edges) {
  std::vector<double> out;
  out.reserve(edges.size());
  for (const Edge& k : edges) out.push_back(1.0 / (target.segment(k.j * d, d) - target.segment(k.i * d, d)).norm());
  return out;
}

}  // namespace bearing_cert
