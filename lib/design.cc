#include "lib/design.h"

#include <cmath>
#include <limits>

#include "lib/geometry.h"

namespace bearing_cert {

ConditionScalars<double> ConditionScalarsOf(const Formation& f, const SpectrumResult& s) {
  ConditionScalars<double> c{};
  const int d = f.d;
  c.n = f.n();
  c.dmin = MinDistance(d, f.target).distance;
  c.s_star = Scale<double>(d, f.target);
  c.lambda = f.leader_follower() ? s.lambda_ff.value : s.lambda_d2.value;
  c.lambda_w = f.leader_follower() ? s.lambda_w_ff.value : s.lambda_w.value;
  c.H2 = s.H_norm2.value;
  c.B_norm = s.B_norm.value;
  if (f.initial) {
    const VecX delta = *f.initial - f.target;
    c.delta0 = delta.norm();
    c.sin2 = SinSquaredTheta<double>(delta, Centered<double>(d, f.target));
  } else {
    c.delta0 = 0;
    c.sin2 = 1;
  }
  return c;
}

bool DesignResult::HoldsUpToNormalization() const {
  for (const ConditionEstimate& c : conditions)
    if (c.name != ToString(Hypothesis::kCentroid) && c.name != ToString(Hypothesis::kScale) && !c.holds) return false;
  return true;
}

DesignResult ComputeDesign(const Formation& f, const SpectrumResult& s, const DesignOptions& o) {
  if (o.normalize && !f.leader_follower() && Scale<double>(f.d, RequireInitial(f)) > 0) {
    Formation g = f;
    g.initial = NormalizedStart<double>(f.d, RequireInitial(f), f.target);
    return ComputeDesign(g, s);
  }
  DesignResult r;
  r.leader_follower = f.leader_follower();
  r.gains = ResolveGains(f);
  r.gamma = RequireGamma(f);
  const VecX& p0 = RequireInitial(f);
  const int d = f.d;
  r.scalars = ConditionScalarsOf(f, s);
  const auto& c = r.scalars;
  const GainScalars<double> g = GainScalarsOf<double>(r.gains);

  r.gamma_max = GammaMax(c);
  r.b_sharp_bounded = BSharpBounded(c, g.h);
  r.b_sharp_c1 = BSharpC1(c, g.h);
  r.scale0 = Scale<double>(d, p0);
  r.centroid_error = (Centroid<double>(d, p0) - Centroid<double>(d, f.target)).norm();

  const VecX delta = p0 - f.target;
  for (const HypothesisSpec& spec : TheoremHypotheses(r.leader_follower)) {
    Sides<double> v{};
    switch (spec.id) {
      case Hypothesis::kCentroid: v = {r.centroid_error, 0.0}; break;
      case Hypothesis::kScale: v = {r.scale0, c.s_star}; break;
      case Hypothesis::kNotReflected: v = {(delta + 2.0 * Centered<double>(d, f.target)).norm(), 0.0}; break;
      default: v = FormulaSides(spec.id, c, g, r.gamma);
    }
    const std::string rel = spec.relation;
    bool holds = rel == "<" ? v.lhs < v.rhs : rel == ">" ? v.lhs > v.rhs : rel == "=" ? v.lhs == v.rhs : v.lhs != v.rhs;
    if (spec.id == Hypothesis::kCollision7) holds = holds && r.gamma < c.dmin;
    r.conditions.push_back({spec.name, spec.lhs, spec.rhs, spec.relation, v.lhs, v.rhs, holds});
  }
  r.b_min = r.leader_follower ? BMin20(c, g.h) : BMin9(c, g.h);
  r.K = r.leader_follower ? RateK2(c) : RateK1(c);
  r.alpha = g.a * r.K;
  r.beta = g.b * r.K;
  const std::optional<double> sup = PeakProfileSup(g, r.alpha, r.beta);
  if (sup && std::isfinite(*sup)) r.peak_input_bound = PeakFactor(c, r.gamma) * *sup;
  return r;
}

}  // namespace bearing_cert
