// Independent high-precision (50 decimal digits) recomputation of the
// spectral quantities and the condition scalars, for soundness tests.
//
// Nothing here calls the code under test: the matrices are rebuilt from the
// exact input doubles, the symmetric eigenvalues come from our own Householder
// tridiagonalisation and Sturm-sequence bisection (not Eigen), and the
// condition scalars follow docs/theory.md §1–§4 directly.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <boost/multiprecision/cpp_bin_float.hpp>

#include "lib/formation.h"
#include "lib/types.h"

namespace bc_test {

using Big = boost::multiprecision::number<boost::multiprecision::cpp_bin_float<50>, boost::multiprecision::et_off>;

inline double ToDouble(const Big& x) { return static_cast<double>(x); }

/// A dense symmetric matrix in Big, row-major.
struct BigMatrix {
  int n = 0;
  std::vector<Big> a;
  explicit BigMatrix(int size = 0) : n(size), a(static_cast<size_t>(size) * size, Big(0)) {}
  Big& operator()(int i, int j) { return a[static_cast<size_t>(i) * n + j]; }
  const Big& operator()(int i, int j) const { return a[static_cast<size_t>(i) * n + j]; }
};

enum class HpWeight { kUnit, kInverseLength, kSquaredLength };

/// B(G, p) (or B_w, or the edge-scaled matrix) from the exact doubles of p.
inline BigMatrix HpBearingLaplacian(int d, const bearing_cert::VecX& p, const std::vector<bearing_cert::Edge>& edges,
                                    HpWeight w = HpWeight::kUnit) {
  const int dn = static_cast<int>(p.size());
  BigMatrix B(dn);
  std::vector<Big> e(d);
  for (const auto& k : edges) {
    Big ee = 0;
    for (int c = 0; c < d; ++c) {
      e[c] = Big(p[k.j * d + c]) - Big(p[k.i * d + c]);
      ee += e[c] * e[c];
    }
    const Big len = sqrt(ee);
    for (int r = 0; r < d; ++r)
      for (int c = 0; c < d; ++c) {
        Big v;
        const Big id = r == c ? Big(1) : Big(0);
        switch (w) {
          case HpWeight::kUnit: v = id - e[r] * e[c] / ee; break;
          case HpWeight::kInverseLength: v = (id - e[r] * e[c] / ee) / len; break;
          case HpWeight::kSquaredLength: v = id * ee - e[r] * e[c]; break;
        }
        B(k.i * d + r, k.i * d + c) += v;
        B(k.j * d + r, k.j * d + c) += v;
        B(k.i * d + r, k.j * d + c) -= v;
        B(k.j * d + r, k.i * d + c) -= v;
      }
  }
  return B;
}

inline BigMatrix HpGraphLaplacian(int n, const std::vector<bearing_cert::Edge>& edges) {
  BigMatrix L(n);
  for (const auto& k : edges) {
    L(k.i, k.i) += 1;
    L(k.j, k.j) += 1;
    L(k.i, k.j) -= 1;
    L(k.j, k.i) -= 1;
  }
  return L;
}

inline BigMatrix HpPrincipal(const BigMatrix& A, const std::vector<int>& idx) {
  BigMatrix out(static_cast<int>(idx.size()));
  for (int r = 0; r < out.n; ++r)
    for (int c = 0; c < out.n; ++c) out(r, c) = A(idx[r], idx[c]);
  return out;
}

/// The eigenvalues of a symmetric matrix, computed in Big: Householder
/// reduction to tridiagonal form (orthogonal, backward stable), then Sturm
/// bisection for each requested eigenvalue.
class HpSymmetricEigen {
 public:
  explicit HpSymmetricEigen(BigMatrix A) {
    const int n = A.n;
    diag_.assign(n, Big(0));
    off2_.assign(n > 0 ? n - 1 : 0, Big(0));
    for (int k = 0; k + 2 < n; ++k) {
      // Householder vector annihilating A(k+2.., k).
      Big alpha2 = 0;
      for (int i = k + 1; i < n; ++i) alpha2 += A(i, k) * A(i, k);
      if (alpha2 == 0) continue;
      Big alpha = sqrt(alpha2);
      if (A(k + 1, k) > 0) alpha = -alpha;
      std::vector<Big> v(n, Big(0));
      v[k + 1] = A(k + 1, k) - alpha;
      for (int i = k + 2; i < n; ++i) v[i] = A(i, k);
      Big vv = 0;
      for (int i = k + 1; i < n; ++i) vv += v[i] * v[i];
      if (vv == 0) continue;
      // A ← H A H with H = I − 2vvᵀ/vᵀv, on the trailing block.
      std::vector<Big> pvec(n, Big(0));
      for (int i = k; i < n; ++i) {
        Big s = 0;
        for (int j = k + 1; j < n; ++j) s += A(i, j) * v[j];
        pvec[i] = s * 2 / vv;
      }
      Big vp = 0;
      for (int i = k + 1; i < n; ++i) vp += v[i] * pvec[i];
      const Big kcoef = vp / vv;
      std::vector<Big> q(n, Big(0));
      for (int i = k; i < n; ++i) q[i] = pvec[i] - kcoef * v[i];
      for (int i = k; i < n; ++i)
        for (int j = k; j < n; ++j) A(i, j) -= v[i] * q[j] + q[i] * v[j];
    }
    norm_ = 0;
    for (int i = 0; i < n; ++i) diag_[i] = A(i, i);
    for (int i = 0; i + 1 < n; ++i) off2_[i] = A(i + 1, i) * A(i + 1, i);
    // Gershgorin interval of the tridiagonal matrix.
    for (int i = 0; i < n; ++i) {
      Big r = 0;
      if (i > 0) r += abs(A(i, i - 1));
      if (i + 1 < n) r += abs(A(i + 1, i));
      lo_ = i == 0 ? diag_[i] - r : std::min(lo_, Big(diag_[i] - r));
      hi_ = i == 0 ? diag_[i] + r : std::max(hi_, Big(diag_[i] + r));
    }
    norm_ = std::max(abs(lo_), abs(hi_));
  }

  int size() const { return static_cast<int>(diag_.size()); }

  /// Number of eigenvalues strictly below x (Sturm sequence of the LDLᵀ pivots).
  int CountBelow(const Big& x) const {
    int count = 0;
    Big q = 1;
    const Big tiny = norm_ > 0 ? norm_ * Big("1e-90") : Big("1e-300");
    for (int i = 0; i < size(); ++i) {
      q = diag_[i] - x - (i > 0 ? off2_[i - 1] / q : Big(0));
      if (q == 0) q = -tiny;
      if (q < 0) ++count;
    }
    return count;
  }

  /// The k-th eigenvalue (0-based, ascending), to about 1e-45·‖A‖.
  Big Eigenvalue(int k) const {
    // ‖A‖ = 0 only for the zero matrix, whose eigenvalues are exactly 0 (the
    // bisection below, with tolerance 0, stopped near ±4e-121: a false
    // violation of "verified Cholesky never proves a false bound" for A = [0]).
    if (norm_ == 0) return Big(0);
    // Relative to ‖A‖, which may be 1e-140 or 1e140 (hostile scales).
    const Big pad = norm_ > 0 ? norm_ * Big("1e-3") : Big(1);
    Big lo = lo_ - pad, hi = hi_ + pad;
    const Big tol = norm_ * Big("1e-46");
    for (int it = 0; it < 400 && hi - lo > tol; ++it) {
      const Big mid = (lo + hi) / 2;
      if (CountBelow(mid) > k)
        hi = mid;
      else
        lo = mid;
    }
    return (lo + hi) / 2;
  }

 private:
  std::vector<Big> diag_, off2_;
  Big lo_ = 0, hi_ = 0, norm_ = 0;
};

/// The spectral quantities of a target, in Big.
struct HpSpectrum {
  Big lambda_d2, lambda_w, lambda_ff, lambda_w_ff, B_norm, H_norm2;
  Big Bw_norm;  ///< ‖B*_w‖, the scale of the weighted quantities' rounding
  bool has_ff = false;
};

/// B, B_w and their follower blocks are positive semidefinite, so a computed
/// eigenvalue below 0 (by the recomputation's ~1e-46·‖A‖ error) is replaced by
/// 0, which is then at least as accurate; a tiny negative value multiplied by a
/// huge gain would otherwise be mistaken for an enclosure failure.
inline Big NonNegative(const Big& x) { return x < 0 ? Big(0) : x; }

inline HpSpectrum ComputeHpSpectrum(const bearing_cert::Formation& f) {
  HpSpectrum s;
  const int d = f.d, dn = d * f.n();
  const BigMatrix B = HpBearingLaplacian(d, f.target, f.edges, HpWeight::kUnit);
  const BigMatrix Bw = HpBearingLaplacian(d, f.target, f.edges, HpWeight::kInverseLength);
  {
    HpSymmetricEigen eb(B);
    s.lambda_d2 = NonNegative(eb.Eigenvalue(d + 1));
    s.B_norm = eb.Eigenvalue(dn - 1);
  }
  {
    HpSymmetricEigen ew(Bw);
    s.lambda_w = NonNegative(ew.Eigenvalue(d + 1));
    s.Bw_norm = ew.Eigenvalue(dn - 1);
  }
  s.H_norm2 = HpSymmetricEigen(HpGraphLaplacian(f.n(), f.edges)).Eigenvalue(f.n() - 1);
  if (f.leader_follower()) {
    s.has_ff = true;
    const std::vector<int> ff = f.follower_coordinates();
    s.lambda_ff = NonNegative(HpSymmetricEigen(HpPrincipal(B, ff)).Eigenvalue(0));
    s.lambda_w_ff = NonNegative(HpSymmetricEigen(HpPrincipal(Bw, ff)).Eigenvalue(0));
  }
  return s;
}

// ---- Scalars of the conditions, straight from docs/theory.md §1–§3. ----

inline std::vector<Big> ToBig(const bearing_cert::VecX& x) {
  std::vector<Big> out(static_cast<size_t>(x.size()));
  for (Eigen::Index i = 0; i < x.size(); ++i) out[i] = Big(x[i]);
  return out;
}

inline std::vector<Big> HpCentroid(int d, const std::vector<Big>& p) {
  const int n = static_cast<int>(p.size()) / d;
  std::vector<Big> c(d, Big(0));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) c[k] += p[i * d + k];
  for (auto& x : c) x /= n;
  return c;
}

inline std::vector<Big> HpCentered(int d, const std::vector<Big>& p) {
  const std::vector<Big> c = HpCentroid(d, p);
  std::vector<Big> r = p;
  for (size_t i = 0; i < r.size(); ++i) r[i] -= c[i % d];
  return r;
}

inline Big HpDot(const std::vector<Big>& x, const std::vector<Big>& y) {
  Big s = 0;
  for (size_t i = 0; i < x.size(); ++i) s += x[i] * y[i];
  return s;
}

inline Big HpScale(int d, const std::vector<Big>& p) {
  const std::vector<Big> r = HpCentered(d, p);
  return sqrt(HpDot(r, r) / static_cast<int>(p.size() / d));
}

/// d*_min by brute force over all pairs.
inline Big HpMinDistance(int d, const std::vector<Big>& p) {
  const int n = static_cast<int>(p.size()) / d;
  Big best = -1;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      Big s = 0;
      for (int k = 0; k < d; ++k) s += (p[j * d + k] - p[i * d + k]) * (p[j * d + k] - p[i * d + k]);
      const Big dist = sqrt(s);
      if (best < 0 || dist < best) best = dist;
    }
  return best;
}

/// p0' = p̄* + (s*/s0)(p0 − p̄0) (docs/theory.md §6.4).
inline std::vector<Big> HpNormalisedStart(int d, const std::vector<Big>& p0, const std::vector<Big>& ps) {
  const std::vector<Big> c0 = HpCentroid(d, p0), cs = HpCentroid(d, ps);
  const Big ratio = HpScale(d, ps) / HpScale(d, p0);
  std::vector<Big> out(p0.size());
  for (size_t i = 0; i < p0.size(); ++i) out[i] = cs[i % d] + ratio * (p0[i] - c0[i % d]);
  return out;
}

/// Everything the paper's conditions are built from, plus the derived
/// scalars, for a given start p0 (already normalised if the test wants that).
struct HpConditions {
  Big n, dmin, s_star, lambda, lambda_w, sin2, delta0, H2, B_norm;
  Big a, b, h, T, horizon, y_min, gamma;
  // Derived (docs/theory.md §3–§4).
  Big bound7, gamma_max, lhs9, rhs9, b_min9, lhs20, rhs20, b_min20, K, alpha, beta;
  Big b_sharp_bounded, b_sharp_c1;
  Big centroid_error, scale0, reflect_norm;
};

inline HpConditions ComputeHpConditions(const bearing_cert::Formation& f, const HpSpectrum& sp,
                                        const std::vector<Big>& p0) {
  HpConditions c;
  const int d = f.d, n = f.n();
  const std::vector<Big> ps = ToBig(f.target);
  const std::vector<Big> rs = HpCentered(d, ps);
  std::vector<Big> delta(ps.size());
  for (size_t i = 0; i < ps.size(); ++i) delta[i] = p0[i] - ps[i];
  c.n = n;
  c.dmin = HpMinDistance(d, ps);
  c.s_star = HpScale(d, ps);
  const bool lf = f.leader_follower();
  c.lambda = lf ? sp.lambda_ff : sp.lambda_d2;
  c.lambda_w = lf ? sp.lambda_w_ff : sp.lambda_w;
  c.delta0 = sqrt(HpDot(delta, delta));
  if (c.delta0 == 0) {
    c.sin2 = 1;
  } else {
    // sin²θ = 1 − cos²θ, θ the angle between δ and −r*: cos²θ = (δ·r)²/(‖δ‖²‖r‖²).
    const Big dr = HpDot(delta, rs);
    c.sin2 = NonNegative(1 - dr * dr / (HpDot(delta, delta) * HpDot(rs, rs)));
  }
  c.H2 = sp.H_norm2;
  c.B_norm = sp.B_norm;
  const bearing_cert::Gains g = bearing_cert::ResolveGains(f);
  c.a = g.a;
  c.b = g.b;
  c.h = g.h;
  c.T = g.T;
  c.horizon = g.T_bar ? Big(*g.T_bar) : Big(g.T);
  c.y_min = g.T_bar ? 1 - Big(g.T) / Big(*g.T_bar) : Big(0);
  c.gamma = bearing_cert::RequireGamma(f);

  const Big sqn = sqrt(c.n);
  c.bound7 = (c.dmin - c.gamma) / sqn;
  c.gamma_max = c.dmin - sqn * c.delta0;
  c.lhs9 = c.b * c.h * c.lambda * c.sin2 * c.dmin;
  c.rhs9 = 8 * (c.n - 1) * c.s_star * c.s_star;
  c.b_min9 = c.rhs9 / (c.h * c.lambda * c.sin2 * c.dmin);
  const Big q = c.delta0 + sqn * c.s_star;
  c.lhs20 = c.b * c.h * c.lambda * c.dmin;
  c.rhs20 = 2 * c.H2 * q * q;
  c.b_min20 = c.rhs20 / (c.h * c.lambda * c.dmin);
  c.K = lf ? c.lambda * c.dmin / (c.H2 * q * q) : c.lambda * c.sin2 * c.dmin / (4 * (c.n - 1) * c.s_star * c.s_star);
  c.alpha = c.a * c.K;
  c.beta = c.b * c.K;
  c.b_sharp_bounded = 1 / (c.h * c.lambda_w);
  c.b_sharp_c1 = 2 / (c.h * c.lambda_w);

  const std::vector<Big> c0 = HpCentroid(d, p0), cs = HpCentroid(d, ps);
  Big ce = 0;
  for (int k = 0; k < d; ++k) ce += (c0[k] - cs[k]) * (c0[k] - cs[k]);
  c.centroid_error = sqrt(ce);
  c.scale0 = HpScale(d, p0);
  Big rn = 0;
  for (size_t i = 0; i < ps.size(); ++i) rn += (delta[i] + 2 * rs[i]) * (delta[i] + 2 * rs[i]);
  c.reflect_norm = sqrt(rn);
  return c;
}

/// f(y) = (a + bh/(H y)) y^{hβ̄} e^{−ᾱH(1−y)} of (12)–(14), in Big.
inline Big HpPeakProfile(const HpConditions& c, const Big& y) {
  return (c.a + c.b * c.h / (c.horizon * y)) * pow(y, c.h * c.beta) * exp(-c.alpha * c.horizon * (1 - y));
}

/// ‖H‖ ‖B*‖^{1/2} ‖δ0‖/γ · sup_y f(y), the peak input bound (+inf when unbounded).
inline Big HpPeakInputBound(const HpConditions& c) {
  const Big factor = sqrt(c.H2) * sqrt(c.B_norm) * c.delta0 / c.gamma;
  Big sup = HpPeakProfile(c, Big(1));
  if (c.y_min > 0)
    sup = std::max(sup, HpPeakProfile(c, c.y_min));
  else if (c.h * c.beta < 1)
    return std::numeric_limits<Big>::infinity();
  return factor * sup;
}

/// |x − y| ≤ rel·max(|x|, |y|).
inline bool RelClose(double x, const Big& y, double rel) {
  const Big diff = abs(Big(x) - y);
  return diff <= Big(rel) * std::max(abs(Big(x)), abs(y));
}

inline std::string Str(const Big& x) { return x.str(25); }

}  // namespace bc_test
