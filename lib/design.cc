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

GainScalars<double> GainScalarsOf(const Gains& g) {
  GainScalars<double> s{};
  s.a = g.a;
  s.b = g.b;
  s.h = g.h;
  s.T = g.T;
  s.horizon = g.T_bar ? *g.T_bar : g.T;
  s.y_min = g.T_bar ? 1.0 - g.T / *g.T_bar : 0.0;
  return s;
}

double PeakProfileSup(const GainScalars<double>& g, double alpha, double beta) {
  const double at_one = PeakProfile(g, alpha, beta, 1.0);
  if (g.y_min > 0) return std::max(at_one, PeakProfile(g, alpha, beta, g.y_min));
  if (g.h * beta < 1) return std::numeric_limits<double>::infinity();
  return at_one;  // increasing on (0, 1], limit at 0 is finite and smaller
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
  const GainScalars<double> g = GainScalarsOf(r.gains);

  r.gamma_max = GammaMax(c);
  r.b_sharp_bounded = BSharpBounded(c, g.h);
  r.b_sharp_c1 = BSharpC1(c, g.h);
  r.scale0 = Scale<double>(d, p0);
  r.centroid_error = (Centroid<double>(d, p0) - Centroid<double>(d, f.target)).norm();

  r.conditions.push_back({"collision_7", "||delta(t0)||", "(d*_min - gamma)/sqrt(n)", "<", c.delta0,
                          CollisionBound7(c, r.gamma), c.delta0 < CollisionBound7(c, r.gamma) && r.gamma < c.dmin});
  if (r.leader_follower) {
    r.b_min = BMin20(c, g.h);
    r.K = RateK2(c);
    const double lhs = Gain20Lhs(c, g), rhs = Gain20Rhs(c);
    r.conditions.push_back({"gain_20", "b h lambda_min(B*_ff) d*_min", "2 ||H||^2 (||delta(t0)|| + sqrt(n) s*)^2",
                            ">", lhs, rhs, lhs > rhs});
  } else {
    r.b_min = BMin9(c, g.h);
    r.K = RateK1(c);
    const double lhs = Gain9Lhs(c, g), rhs = Gain9Rhs(c);
    r.conditions.push_back({"gain_9", "b h lambda_d2(B*) sin^2(theta0) d*_min", "8 (n-1) s*^2", ">", lhs, rhs,
                            lhs > rhs});
    r.conditions.push_back({"centroid", "||centroid(p(t0)) - centroid(p*)||", "0", "=", r.centroid_error, 0.0,
                            r.centroid_error == 0.0});
    r.conditions.push_back({"scale", "s(t0)", "s*", "=", r.scale0, c.s_star, r.scale0 == c.s_star});
    const VecX refl = (p0 - f.target) + 2.0 * Centered<double>(d, f.target);
    r.conditions.push_back({"not_reflected", "||delta(t0) + 2 r*||", "0", "!=", refl.norm(), 0.0, refl.norm() > 0});
  }
  r.alpha = g.a * r.K;
  r.beta = g.b * r.K;
  const double sup = PeakProfileSup(g, r.alpha, r.beta);
  if (std::isfinite(sup)) r.peak_input_bound = PeakFactor(c, r.gamma) * sup;
  return r;
}

}  // namespace bearing_cert
