#include "lib/control_law.h"

namespace bearing_cert {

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
  for (const Edge& k : edges)
    out.push_back(1.0 / (target.segment(k.j * d, d) - target.segment(k.i * d, d)).norm());
  return out;
}

}  // namespace bearing_cert
