#include "verify/certify.h"

#include <cmath>
#include <limits>

#include <boost/multiprecision/cpp_bin_float.hpp>
#include <gmpxx.h>

#include "lib/geometry.h"
#include "lib/internal/format.h"

namespace bearing_cert {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using internal::Num;

// d*_min over all pairs, enclosed: the float sweep finds every pair within a
// relative margin of the float minimum, far above the float rounding error,
// so the exact minimum is attained among the candidates, which are then
// evaluated in intervals.
Interval EncloseMinDistance(int d, const VecX& p) {
  const ClosestPair best = MinDistance(d, p);
  const double radius = best.distance * (1 + 1e-9) + 1e-300;
  Interval out(kInf);
  bool first = true;
  for (auto [i, j] : PairsWithin(d, p, radius)) {
    Interval s(0.0);
    for (int c = 0; c < d; ++c) s += boost::numeric::square(Interval(p[j * d + c]) - Interval(p[i * d + c]));
    const Interval dist = sqrt(s);
    if (first) {
      out = dist;
      first = false;
    } else {
      out = Interval(std::min(out.lower(), dist.lower()), std::min(out.upper(), dist.upper()));
    }
  }
  return out;
}

// Upward/downward enclosures of exp and log via 50-digit arithmetic, widened
// by two ulps (the 50-digit result is far more accurate than one ulp).
using Big = boost::multiprecision::cpp_bin_float_50;
double Down(const Big& x) {
  double v = static_cast<double>(x);
  return std::nextafter(std::nextafter(v, -kInf), -kInf);
}
double Up(const Big& x) {
  double v = static_cast<double>(x);
  return std::nextafter(std::nextafter(v, kInf), kInf);
}
// exp is increasing: [exp(lo), exp(hi)].
Interval Exp(const Interval& x) {
  return Interval(std::max(0.0, Down(boost::multiprecision::exp(Big(x.lower())))),
                  Up(boost::multiprecision::exp(Big(x.upper()))));
}
Interval Log(const Interval& x) {  // x > 0
  return Interval(Down(boost::multiprecision::log(Big(x.lower()))), Up(boost::multiprecision::log(Big(x.upper()))));
}

Verdict Less(const Interval& lhs, const Interval& rhs) {
  if (CertLess(lhs, rhs)) return Verdict::kVerified;
  if (CertLessEq(rhs, lhs)) return Verdict::kRefuted;
  return Verdict::kInconclusive;
}

// Exact sums of doubles, as rationals.
std::vector<mpq_class> ExactCentroidTimesN(int d, const VecX& p) {
  std::vector<mpq_class> c(d, 0);
  for (Eigen::Index i = 0; i < p.size(); ++i) c[i % d] += mpq_class(p[i]);
  return c;
}

mpq_class ExactScaleSquaredTimesN(int d, const VecX& p) {
  const Eigen::Index n = p.size() / d;
  std::vector<mpq_class> c = ExactCentroidTimesN(d, p);
  for (auto& x : c) x /= static_cast<long>(n);
  mpq_class s = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    mpq_class t = mpq_class(p[i]) - c[i % d];
    s += t * t;
  }
  return s;
}

// "b = 0.3 but (20) needs b > b_min ∈ [l, u]: short by a factor ≥ l/b".
std::string ShortfallNote(double b, const Interval& b_min, const char* eq) {
  const Interval factor = b_min / Interval(b);
  auto g6 = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return std::string(buf);
  };
  return "b = " + g6(b) + " but " + eq + " needs b > b_min, certified in [" + g6(b_min.lower()) + ", " +
         g6(b_min.upper()) + "]: b is too small by a factor of at least " + g6(factor.lower());
}

double Ulp(double x) {
  x = std::abs(x);
  return std::nextafter(x, kInf) - x;
}

}  // namespace

int CertifyResult::ExitCode() const {
  switch (conclusion) {
    case Verdict::kVerified: return 0;
    case Verdict::kRefuted: return 1;
    case Verdict::kInconclusive: return 3;
  }
  return 3;
}

CheckCertificate CertifyCheck(const Formation& f, const SpectrumResult& estimate, const CertifyOptions& o) {
  CheckCertificate c;
  c.selftest = IntervalSelfTestOnce();
  c.rigidity = CertifyRigidity(f, o.rigidity);
  c.spectrum = EncloseSpectrum(f, estimate, o.enclosures);
  c.dmin = EncloseMinDistance(f.d, f.target);
  c.s_star = Scale<Interval>(f.d, ToInterval(f.target));
  return c;
}

CertifyResult Certify(const Formation& f, const SpectrumResult& estimate, const CertifyOptions& o) {
  return CertifyWith(f, CertifyCheck(f, estimate, o), o);
}

CertifyResult CertifyWith(const Formation& f, CheckCertificate check, const CertifyOptions& o) {
  CertifyResult r;
  r.check = std::move(check);
  const Gains gains = ResolveGains(f);
  const double gamma = RequireGamma(f);
  const VecX& p0 = RequireInitial(f);
  const int d = f.d, n = f.n();
  const bool lf = f.leader_follower();
  r.theorem = lf ? "4" : "2";
  auto& sc = r.scalars;
  const auto& sp = r.check.spectrum;
  sc.dmin = r.check.dmin;
  sc.s_star = r.check.s_star;
  const IVec Pstar = ToInterval(f.target);
  const IVec rstar = Centered<Interval>(d, Pstar);
  IVec P0 = ToInterval(p0);

  // Preconditions of Theorem 2, decided exactly, and the normalised start.
  std::vector<CertifiedCondition> pre;
  if (!lf) {
    const bool centroid_exact = ExactCentroidTimesN(d, p0) == ExactCentroidTimesN(d, f.target);
    const bool scale_exact = ExactScaleSquaredTimesN(d, p0) == ExactScaleSquaredTimesN(d, f.target);
    Verdict vc = centroid_exact ? Verdict::kVerified : Verdict::kRefuted;
    Verdict vs = scale_exact ? Verdict::kVerified : Verdict::kRefuted;
    std::string note_c = centroid_exact ? "holds exactly" : "", note_s = scale_exact ? "holds exactly" : "";
    if (!centroid_exact || !scale_exact) {
      // p0' = p̄* + (s*/s0)(p0 − p̄0), enclosed.
      const IVec c0 = Centroid<Interval>(d, P0), cs = Centroid<Interval>(d, Pstar);
      const Interval s0 = Scale<Interval>(d, P0);
      const Interval ratio = sc.s_star / s0;
      IVec P0n(P0.size());
      double maxabs = 0, dist = 0;
      for (Eigen::Index i = 0; i < P0.size(); ++i) {
        P0n[i] = cs[i % d] + ratio * (P0[i] - c0[i % d]);
        maxabs = std::max(maxabs, std::abs(p0[i]));
        dist = std::max(dist, boost::numeric::norm(P0n[i] - Interval(p0[i])));
      }
      r.normalization_distance = dist;
      const double tol = o.normalize_ulps * Ulp(maxabs);
      if (dist <= tol || o.normalize) {
        r.normalized = true;
        P0 = P0n;
        r.normalization_note =
            std::string(dist <= tol ? "p(t0) meets the centroid and scale preconditions up to rounding"
                                    : "--normalize: p(t0) is replaced") +
            ": the certificate is for the normalised start p0' = centroid(p*) + (s*/s0)(p0 - centroid(p0)), "
            "with max_i |p0_i - p0'_i| <= " + Num(dist) + (dist <= tol ? " (within " + Num(o.normalize_ulps) +
            " ulps of the largest coordinate)" : "");
        vc = vs = Verdict::kVerified;
        note_c = note_s = "holds for the normalised start p0' (exactly, by construction)";
      } else {
        r.normalization_note = "p(t0) misses the centroid/scale preconditions by " + Num(dist) +
                               " (max coordinate distance to the normalised start p0'); run with --normalize to "
                               "certify p0' = centroid(p*) + (s*/s0)(p0 - centroid(p0)) instead";
        if (!centroid_exact) note_c = "centroid(p(t0)) != centroid(p*) exactly; " + r.normalization_note;
        if (!scale_exact) note_s = "s(t0) != s* exactly; " + r.normalization_note;
      }
    }
    const Interval cerr = sqrt((Centroid<Interval>(d, P0) - Centroid<Interval>(d, Pstar)).squaredNorm());
    pre.push_back({"centroid", "||centroid(p(t0)) - centroid(p*)||", "0", "=", cerr, Interval(0.0), vc, note_c});
    pre.push_back({"scale", "s(t0)", "s*", "=", Scale<Interval>(d, P0), sc.s_star, vs, note_s});
  }

  const IVec delta = P0 - Pstar;
  sc.delta0 = sqrt(delta.squaredNorm());
  const bool at_target = p0 == f.target && !r.normalized;
  if (at_target) {
    sc.sin2 = Interval(1.0);
  } else if (!(delta.squaredNorm().lower() > 0)) {
    sc.sin2 = Interval(0.0, 1.0);
  } else {
    const IVec rej = delta - rstar * (delta.dot(rstar) / rstar.squaredNorm());
    sc.sin2 = rej.squaredNorm() / delta.squaredNorm();
    sc.sin2 = Interval(std::max(0.0, sc.sin2.lower()), std::min(1.0, sc.sin2.upper()));
  }
  ConditionScalars<Interval> c{};
  c.n = Interval(static_cast<double>(n));
  c.dmin = sc.dmin;
  c.s_star = sc.s_star;
  c.lambda = lf ? sp.lambda_ff.range : sp.lambda_d2.range;
  c.lambda_w = lf ? sp.lambda_w_ff.range : sp.lambda_w.range;
  c.sin2 = sc.sin2;
  c.delta0 = sc.delta0;
  c.H2 = sp.H_norm2.range;
  c.B_norm = sp.B_norm.range;
  GainScalars<Interval> g{};
  g.a = Interval(gains.a);
  g.b = Interval(gains.b);
  g.h = Interval(gains.h);
  g.T = Interval(gains.T);
  g.horizon = Interval(gains.T_bar ? *gains.T_bar : gains.T);
  g.y_min = gains.T_bar ? Interval(1.0) - g.T / g.horizon : Interval(0.0);
  const Interval G(gamma);

  // (7), with 0 < γ < d*_min.
  {
    CertifiedCondition k{"collision_7", "||delta(t0)||", "(d*_min - gamma)/sqrt(n)", "<", sc.delta0,
                         CollisionBound7(c, G), Verdict::kInconclusive, ""};
    k.verdict = Less(k.lhs, k.rhs);
    if (k.verdict == Verdict::kRefuted && CertLessEq(c.dmin, G)) k.note = "gamma must be below d*_min";
    r.conditions.push_back(k);
  }
  sc.gamma_max = GammaMax(c);
  const bool lambda_pos = c.lambda.lower() > 0;
  const bool sin_pos = c.sin2.lower() > 0;
  if (lf) {
    CertifiedCondition k{"gain_20", "b h lambda_min(B*_ff) d*_min", "2 ||H||^2 (||delta(t0)|| + sqrt(n) s*)^2", ">",
                         Gain20Lhs(c, g), Gain20Rhs(c), Verdict::kInconclusive, ""};
    k.verdict = Less(k.rhs, k.lhs);
    if (lambda_pos) {
      sc.b_min = BMin20(c, g.h);
      const Interval K = RateK2(c);
      sc.alpha = g.a * K;
      sc.beta = g.b * K;
    } else {
      sc.b_min = Interval(0.0, kInf);
      sc.alpha = sc.beta = Interval(0.0, kInf);
      k.note = "no positive lower bound on lambda_min(B*_ff) was proven";
    }
    if (k.verdict == Verdict::kRefuted && lambda_pos) k.note = ShortfallNote(gains.b, sc.b_min, "(20)");
    r.conditions.push_back(k);
  } else {
    CertifiedCondition k{"gain_9", "b h lambda_d2(B*) sin^2(theta0) d*_min", "8 (n-1) s*^2", ">", Gain9Lhs(c, g),
                         Gain9Rhs(c), Verdict::kInconclusive, ""};
    k.verdict = Less(k.rhs, k.lhs);
    if (lambda_pos && sin_pos) {
      sc.b_min = BMin9(c, g.h);
      const Interval K = RateK1(c);
      sc.alpha = g.a * K;
      sc.beta = g.b * K;
    } else {
      sc.b_min = Interval(0.0, kInf);
      sc.alpha = sc.beta = Interval(0.0, kInf);
      k.note = lambda_pos ? "sin^2(theta0) is not certainly positive" : "no positive lower bound on lambda_d2(B*) was proven";
    }
    if (k.verdict == Verdict::kRefuted && lambda_pos && sin_pos) k.note = ShortfallNote(gains.b, sc.b_min, "(9)");
    r.conditions.push_back(k);
    for (auto& p : pre) r.conditions.push_back(p);
    // δ(t0) ≠ −2r*: decided exactly on the doubles unless p0 was normalised.
    CertifiedCondition k2{"not_reflected", "||delta(t0) + 2 r*||", "0", "!=",
                          sqrt((delta + Interval(2.0) * rstar).squaredNorm()), Interval(0.0), Verdict::kInconclusive, ""};
    if (k2.lhs.lower() > 0) k2.verdict = Verdict::kVerified;
    else if (!r.normalized) {
      // Exact: p0 == 2 p̄* − p*  ⇔  n p0_i == 2 Σp* − n p*_i.
      const std::vector<mpq_class> sum = ExactCentroidTimesN(d, f.target);
      bool equal = true;
      for (Eigen::Index i = 0; i < p0.size() && equal; ++i)
        equal = mpq_class(p0[i]) * static_cast<long>(n) == 2 * sum[i % d] - mpq_class(f.target[i]) * static_cast<long>(n);
      k2.verdict = equal ? Verdict::kRefuted : Verdict::kVerified;
      k2.note = equal ? "p(t0) is the point reflection of p* through its centroid" : "decided exactly";
    }
    r.conditions.push_back(k2);
  }
  if (c.lambda_w.lower() > 0) {
    sc.b_sharp_bounded = BSharpBounded(c, g.h);
    sc.b_sharp_c1 = BSharpC1(c, g.h);
  } else {
    sc.b_sharp_bounded = sc.b_sharp_c1 = Interval(0.0, kInf);
  }
  // Peak input (12)–(14): factor × max(f(1), f(y_min)); f(1) = a + bh/H.
  if (std::isfinite(sc.beta.upper()) && sc.alpha.lower() >= 0) {
    const Interval factor = PeakFactor(c, G);
    const Interval f1 = g.a + g.b * g.h / g.horizon;
    const Interval q = g.h * sc.beta;
    if (gains.T_bar) {
      // f(y_min) = (a + bh/(H y_min)) · exp(q ln y_min − αH(1 − y_min)).
      const Interval expo = q * Log(g.y_min) - sc.alpha * g.horizon * (Interval(1.0) - g.y_min);
      const Interval fy = (g.a + g.b * g.h / (g.horizon * g.y_min)) * Exp(expo);
      sc.peak_input_bound = factor * Interval(std::max(f1.lower(), fy.lower()), std::max(f1.upper(), fy.upper()));
    } else if (q.lower() >= 1) {
      sc.peak_input_bound = factor * f1;
    }
  }
  // Assumption 1 and the conclusion.
  Verdict all = r.check.rigidity.verdict;
  for (const auto& k : r.conditions) all = And(all, k.verdict);
  if (!r.check.selftest.ok) all = And(all, Verdict::kInconclusive);
  r.conclusion = all;
  return r;
}

}  // namespace bearing_cert
