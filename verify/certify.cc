#include "verify/certify.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include <gmpxx.h>

#include "lib/errors.h"
#include "lib/format.h"
#include "lib/geometry.h"
#include "verify/equilibrium.h"
#include "verify/exit_status.h"
#include "verify/min_distance.h"

namespace bearing_cert {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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
  auto g6 = [](double x) { return FormatNumber(x, 6); };
  return "b = " + g6(b) + " but " + eq + " needs b > b_min, certified in [" + g6(b_min.lower()) + ", " +
         g6(b_min.upper()) + "]: b is too small by a factor of at least " + g6(factor.lower());
}

// The reason a claim is not verified: the hypotheses that are not.
std::string Missing(const std::vector<std::pair<std::string, Verdict>>& hyp) {
  std::string s;
  for (const auto& [name, v] : hyp)
    if (v != Verdict::kVerified) s += (s.empty() ? "" : ", ") + name + " " + ToString(v);
  return s;
}

// --retarget: replaces the target enclosure *Pstar by p*' = centroid(p0) +
// (s0/s*)(p* - centroid(p*)) and the target scalars of *sc (d*_min, s*) by
// p*''s, and records the ratio and the note in *r. Returns whether the target
// moved: p*' = p* exactly when p0 meets both preconditions (rational arithmetic).
bool Retarget(int d, const VecX& p0, const VecX& p_star, const IVec& P0, IVec* Pstar, CertifiedScalars* sc,
              CertifyResult* r) {
  r->retargeted = true;
  if (ExactCentroidTimesN(d, p0) == ExactCentroidTimesN(d, p_star) &&
      ExactScaleSquaredTimesN(d, p0) == ExactScaleSquaredTimesN(d, p_star)) {
    r->retarget_scale = Interval(1.0);
    r->retarget_note =
        "--retarget: p0 meets both preconditions exactly, so p*' = centroid(p0) + (s0/s*)(p* - centroid(p*)) is p* "
        "itself";
    return false;
  }
  // s0 > 0 exactly (ValidateCertifyInput) and s* > 0 (edges have positive
  // length); an enclosure reaching 0 leaves every target quantity unbounded.
  const Interval s0 = Scale<Interval>(d, P0);
  const Interval rho = sc->s_star.lower() > 0 ? s0 / sc->s_star : Interval(0.0, kInf);
  *Pstar = RetargetedTarget<Interval>(d, *Pstar, P0);
  r->retarget_scale = rho;
  sc->dmin = rho * sc->dmin;  // every distance of p*' is s0/s* times p*'s
  sc->s_star = s0;            // s(p*') = s0 exactly
  r->retarget_note =
      "--retarget: this certificate is for p*' = centroid(p0) + (s0/s*)(p* - centroid(p*)), the target "
      "moved to the start's centroid and scale (same bearings), not for the file's p*; s0/s* in " +
      FormatInterval(rho);
  return true;
}

// CertifyWith after ValidateCertifyInput (Certify validates before the costly
// CertifyCheck; this does not repeat it).
CertifyResult CertifyValidated(const Formation& f, CheckCertificate check, const CertifyOptions& o);

}  // namespace

int CertifyResult::ExitCode() const { return ExitStatusOf(conclusion); }

CheckCertificate CertifyCheck(const Formation& f, const SpectrumResult& estimate, const CertifyOptions& o) {
  CheckCertificate c;
  c.selftest = IntervalSelfTestOnce();
  const auto start = std::chrono::steady_clock::now();
  c.spectrum = EncloseSpectrum(f, estimate, o.enclosures);
  const double enclosure_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int dn = f.d * f.n();
  const double lambda_lower = c.spectrum.lambda_d2.lower();
  if (dn > o.spectral_rigidity_min_dim && lambda_lower > 0) {
    // B* ⪰ 0 has the d+1 independent trivial null vectors 1⊗e_c and p* − p̄*
    // (p* is not a single point, or no lower bound is proven), so exactly d+1
    // eigenvalues are 0 when λ_{d+2} > 0: rank B* = dn − d − 1 exactly.
    RigidityCertificate& r = c.rigidity;
    r.verdict = Verdict::kVerified;
    r.method = "certified lambda_d2(B*) > 0";
    r.seconds = enclosure_seconds;  // the enclosures' time: the proof is their lower bound
    r.expected_rank = r.rank_lower = r.rank_upper = dn - f.d - 1;
    r.reason = "lambda_d2(B*) >= " + FormatDirected(lambda_lower, false) + " > 0 is certified (" +
               c.spectrum.lambda_d2.method +
               "), so B* has exactly d+1 zero eigenvalues (its trivial null space) and rank B* = dn - d - 1 = " +
               std::to_string(r.expected_rank);
  } else {
    c.rigidity = CertifyRigidity(f, o.rigidity);
  }
  c.dmin = EncloseMinDistance(f.d, f.target);
  c.s_star = Scale<Interval>(f.d, ToInterval(f.target));
  return c;
}

void ValidateCertifyInput(const Formation& f, const CertifyOptions& o) {
  ResolveGains(f);
  RequireGamma(f);
  const VecX& p0 = RequireInitial(f);
  if (o.normalize && o.retarget)
    throw InputError(
        "--normalize and --retarget exclude each other: move the start (--normalize) or the target "
        "(--retarget), not both");
  if ((o.normalize || o.retarget) && !f.leader_follower()) {
    bool one_point = true;
    for (Eigen::Index i = f.d; i < p0.size() && one_point; ++i) one_point = p0[i] == p0[i % f.d];
    if (one_point)
      throw InputError(o.normalize
                           ? "--normalize: every agent of 'initial' is at one point (s(t0) = 0), so there is no "
                             "normalised start p0' = centroid(p*) + (s*/s0)(p0 - centroid(p0))"
                           : "--retarget: every agent of 'initial' is at one point (s(t0) = 0), so there is no "
                             "retargeted target p*' = centroid(p0) + (s0/s*)(p* - centroid(p*))");
  }
}

CertifyResult Certify(const Formation& f, const SpectrumResult& estimate, const CertifyOptions& o) {
  ValidateCertifyInput(f, o);
  return CertifyValidated(f, CertifyCheck(f, estimate, o), o);
}

CertifyResult CertifyWith(const Formation& f, CheckCertificate check, const CertifyOptions& o) {
  ValidateCertifyInput(f, o);
  return CertifyValidated(f, std::move(check), o);
}

namespace {

CertifyResult CertifyValidated(const Formation& f, CheckCertificate check, const CertifyOptions& o) {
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
  IVec Pstar = ToInterval(f.target);
  IVec P0 = ToInterval(p0);
  // --retarget: p*' = centroid(p0) + (s0/s*)(p* - centroid(p*)), known as an
  // enclosure; exactly p* when p0 meets both preconditions (docs/soundness.md §3).
  bool target_moved = false;
  if (o.retarget && !lf) target_moved = Retarget(d, p0, f.target, P0, &Pstar, &sc, &r);
  const IVec rstar = Centered<Interval>(d, Pstar);

  // Preconditions of Theorem 2 for the start as written, decided exactly.
  // Only --normalize replaces p0 by p0' (docs/soundness.md §3), and then says so.
  std::vector<CertifiedCondition> pre;
  bool centroid_exact = true, scale_exact = true;
  std::optional<Interval> homothety;  // s*/s0, the factor from p0 to p0' (when normalised and enclosed)
  if (!lf) {
    centroid_exact = ExactCentroidTimesN(d, p0) == ExactCentroidTimesN(d, f.target);
    scale_exact = ExactScaleSquaredTimesN(d, p0) == ExactScaleSquaredTimesN(d, f.target);
    r.centroid_offset = sqrt((Centroid<Interval>(d, P0) - Centroid<Interval>(d, Pstar)).squaredNorm());
    const Interval s0_written = Scale<Interval>(d, P0);
    r.scale_offset = s0_written - sc.s_star;
    Verdict vc = centroid_exact ? Verdict::kVerified : Verdict::kRefuted;
    Verdict vs = scale_exact ? Verdict::kVerified : Verdict::kRefuted;
    std::string note_c = centroid_exact ? "holds exactly" : "", note_s = scale_exact ? "holds exactly" : "";
    if (r.retargeted) {
      vc = vs = Verdict::kVerified;
      note_c = note_s = target_moved ? "holds for p*' by construction" : "holds exactly";
    } else if (o.normalize) {
      // ValidateCertifyInput excluded s0 = 0; s0 > 0 exactly, but its
      // enclosure may still reach 0 (an underflowing spread): then p0' is
      // enclosed by [-inf, inf] and nothing about it is verified.
      const IVec P0n = NormalizedStart<Interval>(d, P0, Pstar);
      Interval dist(0.0);
      for (int i = 0; i < n; ++i) {
        Interval s(0.0);
        for (int c = 0; c < d; ++c) s += boost::numeric::square(P0n[i * d + c] - P0[i * d + c]);
        const Interval di = sqrt(s);
        dist = Interval(std::max(dist.lower(), di.lower()), std::max(dist.upper(), di.upper()));
      }
      r.normalized = true;
      r.normalization_distance = dist;
      if (s0_written.lower() > 0) homothety = sc.s_star / s0_written;
      P0 = P0n;
      r.normalization_note = std::string(
                                 "--normalize: this certificate is for the normalised start p0' = "
                                 "centroid(p*) + (s*/s0)(p0 - centroid(p0)), not for the file's p0; "
                                 "max_i ||p0_i - p0'_i|| in ") +
                             FormatInterval(dist) +
                             (centroid_exact && scale_exact ? " (p0 already meets both preconditions)" : "");
      vc = vs = Verdict::kVerified;
      note_c = note_s = "holds for p0' by construction";
    } else if (!centroid_exact || !scale_exact) {
      std::string off;
      if (!centroid_exact) off += "||centroid(p0) - centroid(p*)|| in " + FormatInterval(r.centroid_offset);
      if (!scale_exact) off += std::string(off.empty() ? "" : ", ") + "s(p0) - s* in " + FormatInterval(r.scale_offset);
      r.normalization_note = "p0 as written misses the preconditions of Theorem 2 exactly (" + off +
                             "); --normalize certifies the normalised start p0' = centroid(p*) + (s*/s0)(p0 - "
                             "centroid(p0)) instead";
      if (!centroid_exact)
        note_c = "centroid(p0) != centroid(p*) exactly (rational arithmetic); " + r.normalization_note;
      if (!scale_exact) note_s = "s(p0) != s* exactly (rational arithmetic); " + r.normalization_note;
    }
    // The sides for the certified start: p0's own offsets, or recomputed for p0'.
    const bool moved = r.normalized || target_moved;
    const Interval cerr =
        moved ? sqrt((Centroid<Interval>(d, P0) - Centroid<Interval>(d, Pstar)).squaredNorm()) : r.centroid_offset;
    const Interval s0 = r.normalized ? Scale<Interval>(d, P0) : s0_written;
    pre.push_back({"", "", "", "", cerr, Interval(0.0), vc, note_c});  // labels from TheoremHypotheses
    pre.push_back({"", "", "", "", s0, sc.s_star, vs, note_s});
  }

  const IVec delta = P0 - Pstar;
  sc.delta0 = sqrt(delta.squaredNorm());
  const bool at_target = p0 == f.target && !r.normalized && !target_moved;
  r.start_equilibrium = DecideStartEquilibrium(f, p0);
  const Interval rr = rstar.squaredNorm();
  if (at_target) {
    sc.sin2 = Interval(1.0);  // δ(t0) = 0: no angle, and nothing left to do
  } else if (!(delta.squaredNorm().lower() > 0) || !(rr.lower() > 0)) {
    sc.sin2 = Interval(0.0, 1.0);
  } else {
    const IVec rej = delta - rstar * (delta.dot(rstar) / rr);
    sc.sin2 = rej.squaredNorm() / delta.squaredNorm();
    sc.sin2 = Interval(std::max(0.0, std::min(1.0, sc.sin2.lower())), std::min(1.0, std::max(0.0, sc.sin2.upper())));
  }
  ConditionScalars<Interval> c{};
  c.n = Interval(static_cast<double>(n));
  c.dmin = sc.dmin;
  c.s_star = sc.s_star;
  c.lambda = lf ? sp.lambda_ff.range : sp.lambda_d2.range;
  c.lambda_w = lf ? sp.lambda_w_ff.range : sp.lambda_w.range;
  // B*_w has weights 1/||e*_ij||: scaling the target by s0/s* divides it by s0/s*.
  if (target_moved) c.lambda_w = r.retarget_scale.lower() > 0 ? c.lambda_w / r.retarget_scale : Interval(0.0, kInf);
  c.sin2 = sc.sin2;
  c.delta0 = sc.delta0;
  c.H2 = sp.H_norm2.range;
  c.B_norm = sp.B_norm.range;
  const GainScalars<Interval> g = GainScalarsOf<Interval>(gains);
  const Interval G(gamma);

  sc.gamma_max = GammaMax(c);
  // Every divisor below is certainly positive, or the quantity is left as
  // [0, +inf] ("no bound proven").
  const bool lambda_pos = c.lambda.lower() > 0;
  const bool sin_pos = lf || c.sin2.lower() > 0;
  const bool dmin_pos = c.dmin.lower() > 0;
  const std::string lambda_name = lf ? "lambda_min(B*_ff)" : "lambda_d2(B*)";
  std::string b_min_note;
  if (lambda_pos && sin_pos && dmin_pos) {
    sc.b_min = lf ? BMin20(c, g.h) : BMin9(c, g.h);
  } else {
    sc.b_min = Interval(0.0, kInf);
    b_min_note = !lambda_pos ? "no positive lower bound on " + lambda_name + " was proven"
                 : !sin_pos  ? "sin^2(theta0) is not certainly positive"
                             : "d*_min is not certainly positive";
  }
  const Interval q = c.delta0 + sqrt(c.n) * c.s_star;
  const bool rate_pos = lf ? c.H2.lower() > 0 && q.lower() > 0 : c.s_star.lower() > 0 && c.n.lower() > 1;
  if (rate_pos) {
    const Interval K = lf ? RateK2(c) : RateK1(c);
    sc.alpha = g.a * K;
    sc.beta = g.b * K;
  } else {
    sc.alpha = sc.beta = Interval(0.0, kInf);
  }
  // The hypotheses, in the order of lib/conditions.h's one list.
  for (const HypothesisSpec& spec : TheoremHypotheses(lf)) {
    CertifiedCondition k{
        spec.name, spec.lhs, spec.rhs, spec.relation, Interval(0.0), Interval(0.0), Verdict::kInconclusive, ""};
    switch (spec.id) {
      case Hypothesis::kCollision7: {  // with 0 < γ < d*_min
        const Sides<Interval> v = FormulaSides(spec.id, c, g, G);
        k.lhs = v.lhs;
        k.rhs = v.rhs;
        k.verdict = Less(k.lhs, k.rhs);
        if (k.verdict == Verdict::kRefuted && CertLessEq(c.dmin, G)) k.note = "gamma must be below d*_min";
        break;
      }
      case Hypothesis::kGain9:
      case Hypothesis::kGain20: {
        const Sides<Interval> v = FormulaSides(spec.id, c, g, G);
        k.lhs = v.lhs;
        k.rhs = v.rhs;
        k.verdict = Less(k.rhs, k.lhs);
        k.note = b_min_note;
        if (k.verdict == Verdict::kRefuted && b_min_note.empty())
          k.note = ShortfallNote(gains.b, sc.b_min, lf ? "(20)" : "(9)");
        break;
      }
      case Hypothesis::kCentroid:
      case Hypothesis::kScale: {
        const CertifiedCondition& p = pre[spec.id == Hypothesis::kCentroid ? 0 : 1];
        k.lhs = p.lhs;
        k.rhs = p.rhs;
        k.verdict = p.verdict;
        k.note = p.note;
        break;
      }
      case Hypothesis::kNotReflected: {
        // δ(t0) ≠ −2r*: decided exactly on the doubles unless p0 was normalised.
        k.lhs = sqrt((delta + Interval(2.0) * rstar).squaredNorm());
        if (k.lhs.lower() > 0) {
          k.verdict = Verdict::kVerified;
        } else if (!r.normalized && !target_moved) {
          // Exact: p0 == 2 p̄* − p*  ⇔  n p0_i == 2 Σp* − n p*_i.
          const std::vector<mpq_class> sum = ExactCentroidTimesN(d, f.target);
          bool equal = true;
          for (Eigen::Index i = 0; i < p0.size() && equal; ++i)
            equal = mpq_class(p0[i]) * static_cast<long>(n) ==
                    2 * sum[i % d] - mpq_class(f.target[i]) * static_cast<long>(n);
          k.verdict = equal ? Verdict::kRefuted : Verdict::kVerified;
          k.note = equal ? "p(t0) is the point reflection of p* through its centroid" : "decided exactly";
        }
        break;
      }
    }
    r.conditions.push_back(k);
  }
  if (c.lambda_w.lower() > 0) {
    sc.b_sharp_bounded = BSharpBounded(c, g.h);
    sc.b_sharp_c1 = BSharpC1(c, g.h);
  } else {
    sc.b_sharp_bounded = sc.b_sharp_c1 = Interval(0.0, kInf);
  }
  // Peak input (12)–(14): factor × sup of the profile (lib/conditions.h).
  if (std::isfinite(sc.beta.upper()) && std::isfinite(sc.alpha.upper()) && sc.alpha.lower() >= 0 && c.H2.lower() >= 0 &&
      c.B_norm.lower() >= 0 && std::isfinite(c.H2.upper()) && std::isfinite(c.B_norm.upper())) {
    const std::optional<Interval> sup = PeakProfileSup(g, sc.alpha, sc.beta);
    if (sup) sc.peak_input_bound = PeakFactor(c, G) * *sup;
    if (sc.peak_input_bound && !std::isfinite(sc.peak_input_bound->upper())) sc.peak_input_bound.reset();
  }
  // Assumption 1 and the conclusion.
  Verdict all = r.check.rigidity.verdict;
  for (const auto& k : r.conditions) all = And(all, k.verdict);
  if (!r.check.selftest.ok) all = And(all, Verdict::kInconclusive);
  r.conclusion = all;

  // Each claim on its own evidence (docs/soundness.md §2).
  auto verdict_of = [&](const std::string& name) {
    for (const auto& k : r.conditions)
      if (k.name == name) return k.verdict;
    return Verdict::kInconclusive;
  };
  const std::string th = "Theorem " + r.theorem;
  const std::string for_start = r.normalized ? " (for p0')" : r.retargeted ? " (for p*')" : "";
  const std::string start = r.start();
  // The target every claim is about: p*' (the start's centroid and scale)
  // with --retarget when it differs from p*, else the file's p*.
  const std::string goal = target_moved ? "p*'" : "p*";
  std::vector<std::pair<std::string, Verdict>> hyp{{"rigidity", r.check.rigidity.verdict}};
  for (const auto& k : r.conditions) hyp.push_back({k.name, k.verdict});
  if (!r.check.selftest.ok) hyp.push_back({"interval self-test", Verdict::kInconclusive});
  using Decision = std::pair<Verdict, std::string>;
  const Decision unproven{Verdict::kInconclusive, "not proven: " + th + " needs " + Missing(hyp)};
  // Is the start an equilibrium, F(δ(t0)) = 0? Decided exactly on the file's
  // p0 (verify/equilibrium.h); p0' = p̄* + (s*/s0)(p0 − p̄0) is a positive
  // homothety of p0, so it has p0's bearings and the same answer. Every edge
  // of the start has positive length (else the answer is inconclusive), so F
  // is locally Lipschitz there and, by uniqueness of solutions (the gain is
  // continuous on [t0, t0 + T) for (3) and (23), constant after), an
  // equilibrium start stays put: p(t) = p(t0) and u ≡ 0 for all t. A start
  // that is no equilibrium reaches none in finite time while the gain is
  // finite: the constant solution through the reached point would, by the
  // same uniqueness run backwards, be the solution from p(t0).
  const bool equilibrium = r.start_equilibrium.verdict == Verdict::kVerified;
  const bool moving = r.start_equilibrium.verdict == Verdict::kRefuted;  // F(δ(t0)) ≠ 0 exactly
  // δ(t0) ≠ 0 is exact for the file's p0 (p0 ≠ p* as doubles); for p0' only
  // when its enclosure excludes 0. The enclosure of ‖δ(t0)‖ alone is not
  // enough for p0: it reaches 0 when δ underflows (a start 1e-161 off p*).
  const bool delta_nonzero = (r.normalized || target_moved) ? sc.delta0.lower() > 0 : !at_target;
  const bool schedule23 = gains.T_bar.has_value();
  const std::string at_rest = start + " is an equilibrium: " + r.start_equilibrium.reason +
                              ", so F(delta(t0)) = 0; by uniqueness of solutions (F is locally Lipschitz where every "
                              "edge has positive length) p(t) = " +
                              start + " and u = 0 for all t";
  const Decision convergence = [&]() -> Decision {
    if (at_target) return {Verdict::kVerified, "p0 = p* exactly: every g_ij = g*_ij, so u = 0 and p(t) = p* for all t"};
    if (equilibrium && delta_nonzero) {
      const bool reflected = verdict_of(ToString(Hypothesis::kNotReflected)) == Verdict::kRefuted;
      return {Verdict::kRefuted,
              (reflected ? "p0 = 2 centroid(p*) - p*: " : "") + at_rest + ", and " + start + " != " + goal};
    }
    // Schedule (23), whatever the hypotheses and whatever the start: the gain
    // stays finite, F is Lipschitz near δ = 0 (every target edge has positive
    // length) and δ = 0 is an equilibrium, so δ(t) = 0 at some t would force
    // δ ≡ 0, contradicting δ(t0) ≠ 0.
    if (schedule23 && delta_nonzero)
      return {Verdict::kRefuted,
              "schedule (23) keeps the gain finite (at most a + b h/(T_bar - T)), so by uniqueness of solutions a "
              "start with delta(t0) != 0 never reaches the equilibrium delta = 0 in finite time: ||delta(t0+T)|| > "
              "0" +
                  for_start};
    if (schedule23)  // never verified under (23) unless the start is the target
      return {Verdict::kInconclusive,
              std::string("schedule (23): not proven, since ") + (r.normalized ? "p0' = p*" : "p0 = p*'") +
                  " is not decided (its enclosure reaches delta = 0); with delta(t0) != 0 this claim is false"};
    if (all == Verdict::kVerified) return {Verdict::kVerified, th + ": every hypothesis verified" + for_start};
    if (!lf && !r.normalized && !r.retargeted && !centroid_exact)
      return {Verdict::kRefuted,
              "the centroid is invariant under (2) and centroid(p0) != centroid(p*) exactly, so "
              "p(t) != p* for all t"};
    if (!lf && !r.normalized && !r.retargeted && !scale_exact)
      return {Verdict::kRefuted, "the scale is invariant under (2) and s(p0) != s* exactly, so p(t) != p* for all t"};
    return unproven;
  }();
  const Verdict v7 = verdict_of(ToString(Hypothesis::kCollision7));
  const Decision distance = [&]() -> Decision {
    // min_{i≠j} ‖p_i(t0) − p_j(t0)‖: p0' is p0 scaled by s*/s0 about a point.
    Interval d0(0.0, kInf);
    if (!r.normalized)
      d0 = EncloseMinDistance(d, p0);
    else if (homothety)
      d0 = EncloseMinDistance(d, p0) * *homothety;
    const std::string th13 = lf ? "Theorem 3" : "Theorem 1";
    const std::string min0 = "min_{i!=j} ||p_i(t0) - p_j(t0)|| in " + FormatInterval(d0);
    if (r.check.rigidity.verdict == Verdict::kVerified && v7 == Verdict::kVerified && r.check.selftest.ok)
      return {Verdict::kVerified, th13 + ": rigidity and (7) verified" + for_start};
    if (equilibrium) {  // every distance keeps its value at t0
      Verdict v = d0.lower() > gamma    ? Verdict::kVerified
                  : d0.upper() <= gamma ? Verdict::kRefuted
                                        : Verdict::kInconclusive;
      std::string how = min0;
      if (v == Verdict::kInconclusive && !r.normalized) {
        v = ExactMinDistanceAbove(d, p0, gamma);
        how = "min_{i!=j} ||p_i(t0) - p_j(t0)||^2 compared with gamma^2 exactly (rational arithmetic)";
      }
      if (v == Verdict::kVerified) return {Verdict::kVerified, at_rest + ", and " + how + " > gamma"};
      if (v == Verdict::kRefuted) return {Verdict::kRefuted, at_rest + ", and " + how + " <= gamma"};
      return {Verdict::kInconclusive, at_rest + ", but " + min0 + " is not separated from gamma"};
    }
    if (d0.upper() < gamma)
      return {Verdict::kRefuted,
              "two agents start closer than gamma: " + min0 + " < gamma, and distances are continuous in t"};
    return {Verdict::kInconclusive,
            "not proven: " + th13 + " needs " +
                Missing({{"rigidity", r.check.rigidity.verdict}, {ToString(Hypothesis::kCollision7), v7}})};
  }();
  const Decision input = [&]() -> Decision {
    if (at_target) return {Verdict::kVerified, "p0 = p* exactly: u = 0 for all t"};
    if (equilibrium) return {Verdict::kVerified, at_rest};
    // Schedule (23): the gain is at most a + b h/(T_bar − T), so u is
    // bounded; μ̇/μ drops from h/(T̄ − T) to 0 at t0 + T, so u jumps there by
    // b h/(T̄ − T)·‖F(δ(t0+T))‖, and F(δ(t0+T)) ≠ 0 needs a start that is no
    // equilibrium (then none is reached in finite time).
    if (schedule23 && moving)
      return {Verdict::kRefuted,
              "schedule (23): mu-dot/mu drops from h/(T_bar - T) to 0 at t0 + T, so u jumps there by b h/(T_bar - "
              "T) ||F(delta(t0+T))||, which is > 0: " +
                  start + " is no equilibrium (" + r.start_equilibrium.reason +
                  "), so by uniqueness of solutions none is reached in finite time with a finite gain; u is "
                  "bounded (the gain is at most a + b h/(T_bar - T)) but not C1"};
    if (schedule23)
      return {Verdict::kInconclusive,
              "schedule (23): not proven, and the jump of u at t0 + T is not decided: " + r.start_equilibrium.reason};
    if (all == Verdict::kVerified)
      return {Verdict::kVerified, th + " (Remark 7): every hypothesis verified" + for_start};
    return {Verdict::kInconclusive,
            unproven.second + "; (9)/(20) are sufficient, not necessary, so their failure refutes nothing"};
  }();
  r.claims.push_back({"convergence_at_t0_plus_T", "p(t) reaches p* at t0 + T", convergence.first, convergence.second});
  r.claims.push_back({"distance_above_gamma", "every inter-agent distance stays above gamma for t > t0", distance.first,
                      distance.second});
  r.claims.push_back({"input_bounded_and_C1", "u is bounded and C1 on [t0, t0 + T]", input.first, input.second});
  return r;
}

}  // namespace

}  // namespace bearing_cert
