#include "verify/flex_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <random>
#include <unordered_map>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>

#include "lib/bearing_laplacian.h"
#include "lib/spectrum.h"
#include "verify/internal/modular.h"

namespace bearing_cert {
namespace modular {
namespace {

// Reduced row echelon form of a rows×cols matrix over F_p (p < 2^31), row-major
// in place; returns the pivot columns.
std::vector<int> RrefModP(std::vector<u64>& a, int rows, int cols, u64 p) {
  std::vector<int> pivots;
  int rank = 0;
  auto at = [&](int r, int c) -> u64& { return a[static_cast<size_t>(r) * cols + c]; };
  for (int col = 0; col < cols && rank < rows; ++col) {
    int piv = -1;
    for (int r = rank; r < rows; ++r)
      if (at(r, col) != 0) {
        piv = r;
        break;
      }
    if (piv < 0) continue;
    if (piv != rank)
      for (int c = 0; c < cols; ++c) std::swap(at(piv, c), at(rank, c));
    u64* prow = &at(rank, 0);
    const u64 inv = InvMod(prow[col], p);
    for (int c = col; c < cols; ++c) prow[c] = prow[c] * inv % p;
    for (int r = 0; r < rows; ++r) {
      if (r == rank) continue;
      u64* row = &at(r, 0);
      const u64 fct = row[col];
      if (fct == 0) continue;
      const u64 neg = p - fct;
      for (int c = col; c < cols; ++c) row[c] = (row[c] + neg * prow[c]) % p;
    }
    pivots.push_back(col);
    ++rank;
  }
  return pivots;
}

// Rational reconstruction of x mod M with |num|, den ≤ sqrt(M/2).
std::optional<mpq_class> Reconstruct(const mpz_class& x, const mpz_class& M) {
  mpz_class bound = sqrt(mpz_class(M / 2));
  mpz_class r0 = M, r1 = x, t0 = 0, t1 = 1;
  while (r1 > bound) {
    mpz_class q = r0 / r1;
    mpz_class r2 = r0 - q * r1, t2 = t0 - q * t1;
    r0 = r1;
    r1 = r2;
    t0 = t1;
    t1 = t2;
  }
  if (t1 == 0 || abs(t1) > bound) return std::nullopt;
  mpq_class out(r1, t1);
  out.canonicalize();
  return out;
}

std::vector<mpq_class> Coordinates(const Formation& f, int agent) {
  std::vector<mpq_class> x(static_cast<size_t>(f.d));
  for (int c = 0; c < f.d; ++c) x[c] = mpq_class(f.target[agent * f.d + c]);  // exact: mpq_set_d
  return x;
}

bool IsZeroAgent(const std::vector<mpq_class>& v, int d, int i) {
  for (int c = 0; c < d; ++c)
    if (sgn(v[static_cast<size_t>(i) * d + c]) != 0) return false;
  return true;
}

}  // namespace

CrtKernelOutcome CrtKernel(int rows, int cols, const std::function<std::vector<u64>(u64)>& matrix_mod_p,
                           const Judge& judge, int max_primes, const std::function<bool()>& out_of_time) {
  CrtKernelOutcome out;
  std::vector<int> piv;                     // pivot columns shared by the accumulated primes
  std::vector<int> free_cols;               // the other columns
  std::vector<std::vector<mpz_class>> acc;  // acc[r][k]: entry piv[r] of the kernel vector of free_cols[k], mod M
  mpz_class M = 1;
  u64 next = (u64{1} << 31) - 1;
  for (int k = 0; k < max_primes && !out_of_time(); ++k) {
    while (!IsPrime(next)) --next;
    const u64 p = next--;
    std::vector<u64> a = matrix_mod_p(p);
    const std::vector<int> pk = RrefModP(a, rows, cols, p);
    if (pk.size() > piv.size() || k == 0) {
      // A larger rank modulo p: the earlier primes were unlucky; start over.
      piv = pk;
      std::vector<bool> is_pivot(static_cast<size_t>(cols), false);
      for (int col : piv) is_pivot[col] = true;
      free_cols.clear();
      for (int col = 0; col < cols; ++col)
        if (!is_pivot[col]) free_cols.push_back(col);
      acc.assign(piv.size(), std::vector<mpz_class>(free_cols.size(), 0));
      M = 1;
      out.primes_used = 0;
    } else if (pk != piv) {
      continue;  // unlucky prime
    }
    out.rank_mod_p = static_cast<int>(piv.size());
    out.free_count = static_cast<int>(free_cols.size());
    if (free_cols.empty()) return out;  // full column rank: no kernel
    // CRT: x ≡ acc (mod M), x ≡ −a[r][free] (mod p).
    const u64 inv_m = InvMod(static_cast<u64>(mpz_fdiv_ui(M.get_mpz_t(), static_cast<unsigned long>(p))), p);
    for (size_t r = 0; r < piv.size(); ++r)
      for (size_t q = 0; q < free_cols.size(); ++q) {
        const u64 xp = (p - a[r * cols + free_cols[q]]) % p;
        const u64 am = static_cast<u64>(mpz_fdiv_ui(acc[r][q].get_mpz_t(), static_cast<unsigned long>(p)));
        const u64 t = MulMod((xp + p - am) % p, inv_m, p);
        acc[r][q] += M * mpz_class(static_cast<unsigned long>(t));
      }
    M *= mpz_class(static_cast<unsigned long>(p));
    ++out.primes_used;
    if (out.primes_used < 2) continue;  // a single prime cannot confirm a reconstruction
    // Every reconstructed basis vector that checks exactly counts; the first
    // one judged a witness is returned.
    out.in_kernel = 0;
    for (size_t q = 0; q < free_cols.size() && !out_of_time(); ++q) {
      std::vector<mpq_class> v(static_cast<size_t>(cols), 0);
      v[free_cols[q]] = 1;
      bool ok = true;
      for (size_t r = 0; r < piv.size() && ok; ++r) {
        auto rq = Reconstruct(acc[r][q], M);
        if (!rq)
          ok = false;
        else
          v[piv[r]] = *rq;
      }
      if (!ok) continue;
      const int verdict = judge(v);
      if (verdict == 0) continue;
      ++out.in_kernel;  // independent of the others: its free coordinate is the only nonzero one among free columns
      if (verdict == 2 && out.witness.empty()) out.witness = v;
    }
    if (!out.witness.empty()) return out;
  }
  return out;
}

bool InKernel(const Formation& f, const std::vector<mpq_class>& v) {
  const int d = f.d, n = f.n();
  std::vector<bool> zero(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) zero[i] = IsZeroAgent(v, d, i);
  std::unordered_map<int, mpq_class> Kv;  // the touched coordinates only
  std::vector<mpq_class> e(d), dv(d);
  for (const Edge& k : f.edges) {
    if (zero[k.i] && zero[k.j]) continue;  // dv = 0: the edge adds nothing
    mpq_class ee = 0, edv = 0;
    for (int c = 0; c < d; ++c) {
      e[c] = mpq_class(f.target[k.j * d + c]) - mpq_class(f.target[k.i * d + c]);
      dv[c] = v[k.j * d + c] - v[k.i * d + c];
      ee += e[c] * e[c];
      edv += e[c] * dv[c];
    }
    for (int c = 0; c < d; ++c) {
      const mpq_class w = ee * dv[c] - e[c] * edv;
      Kv[k.i * d + c] -= w;
      Kv[k.j * d + c] += w;
    }
  }
  for (const auto& kv : Kv)
    if (kv.second != 0) return false;
  return true;
}

bool OutsideTrivial(const Formation& f, const std::vector<mpq_class>& v) {
  // v ∈ span iff v_i = a + b p_i for all agents i, for some a ∈ Q^d, b ∈ Q.
  // Two agents at distinct points fix (a, b); prefer agents where v = 0, so
  // that for a sparse v the fit is a = 0, b = 0 and the check only reads v.
  const int d = f.d, n = f.n();
  if (n == 0) return false;
  std::vector<int> order;
  order.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    if (IsZeroAgent(v, d, i)) order.push_back(i);
  for (int i = 0; i < n; ++i)
    if (!IsZeroAgent(v, d, i)) order.push_back(i);
  const int i0 = order[0];
  auto same_point = [&](int i, int j) {
    for (int c = 0; c < d; ++c)
      if (f.target[i * d + c] != f.target[j * d + c]) return false;
    return true;
  };
  int i1 = -1;
  for (int i : order)
    if (!same_point(i, i0)) {
      i1 = i;
      break;
    }
  const std::vector<mpq_class> p0 = Coordinates(f, i0);
  std::vector<mpq_class> a(static_cast<size_t>(d));
  mpq_class b = 0;
  if (i1 < 0) {
    for (int c = 0; c < d; ++c) a[c] = v[static_cast<size_t>(i0) * d + c];  // all agents at one point: constants
  } else {
    const std::vector<mpq_class> p1 = Coordinates(f, i1);
    int c0 = 0;
    while (p1[c0] == p0[c0]) ++c0;
    b = (v[static_cast<size_t>(i1) * d + c0] - v[static_cast<size_t>(i0) * d + c0]) / (p1[c0] - p0[c0]);
    for (int c = 0; c < d; ++c) a[c] = v[static_cast<size_t>(i0) * d + c] - b * p0[c];
  }
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < d; ++c) {
      const mpq_class& x = v[static_cast<size_t>(i) * d + c];
      if (sgn(b) == 0 ? x != a[c] : x != a[c] + b * mpq_class(f.target[i * d + c])) return true;
    }
  return false;
}

}  // namespace modular

namespace {

using modular::u64;
using SpMat = Eigen::SparseMatrix<double>;

struct FloatNull {
  std::vector<VecX> candidates;      // orthonormal-ish null vectors of B* orthogonal to the trivial span
  double lambda = -1;                // smallest Rayleigh quotient above the tolerance, if seen
  std::string how;                   // the eigensolver
  double factor_s = 0, solve_s = 0;  // factorisation; eigensolver and refinement
  std::string why;
};

// Floating-point null vectors of B* outside span Q.
FloatNull FloatNullVectors(const Formation& f, const FlexSearchOptions& o) {
  FloatNull out;
  const int d = f.d, n = f.n(), dn = d * n;
  if (dn - d - 1 < 1) return out;
  const SpMat B = BearingLaplacianSparse<double>(d, f.target, f.edges);
  std::vector<double> deg(static_cast<size_t>(n), 0);
  double norm = 0;  // ‖B*‖ ≤ 2·max degree: each projector has norm 1
  for (const Edge& e : f.edges) norm = std::max({norm, 2 * ++deg[e.i], 2 * ++deg[e.j]});
  norm = std::max(norm, 1.0);
  const double tol = 1e-8 * norm;
  const MatX Q = TrivialNullSpace(d, f.target);
  auto rayleigh = [&](const VecX& u) { return u.dot(B * u) / u.squaredNorm(); };
  if (dn <= o.dense_max_dim) {
    out.how = "dense eigensolver";
    Eigen::SelfAdjointEigenSolver<MatX> es{MatX(B)};
    std::vector<int> null_cols;
    for (int k = 0; k < dn; ++k)
      if (es.eigenvalues()(k) <= tol)
        null_cols.push_back(k);
      else if (out.lambda < 0)
        out.lambda = es.eigenvalues()(k);
    if (null_cols.empty()) return out;
    MatX N(dn, static_cast<Eigen::Index>(null_cols.size()));
    for (size_t k = 0; k < null_cols.size(); ++k)
      N.col(static_cast<Eigen::Index>(k)) = es.eigenvectors().col(null_cols[k]);
    N -= Q * (Q.transpose() * N);
    Eigen::JacobiSVD<MatX> svd(N, Eigen::ComputeThinU);
    for (Eigen::Index k = 0; k < svd.singularValues().size(); ++k)
      if (svd.singularValues()(k) > 0.5) out.candidates.push_back(svd.matrixU().col(k));
    return out;
  }
  out.how = "block inverse iteration on B* + tau I, CHOLMOD";
  const double tau = 1e-6 * norm;
  SpMat shifted = B;
  for (int i = 0; i < dn; ++i) shifted.coeffRef(i, i) += tau;
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  Eigen::CholmodSupernodalLLT<SpMat> llt;
  llt.cholmod().print = 0;  // CHOLMOD's warnings go to stdout otherwise; failure is handled below
  llt.compute(shifted);
  out.factor_s = since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  if (llt.info() != Eigen::Success) {
    out.why = "the sparse factorisation of B* + tau I failed";
    return out;
  }
  // Subspace (block inverse) iteration on P (B* + τI)⁻¹ P, P = I − QQᵀ: each
  // step multiplies a component along an eigenvalue λ of B* by τ/(λ + τ)
  // relative to the null directions, so a null vector outside span Q takes
  // over the block in a few steps, and the others fade into rounding noise.
  const int k = std::min(3, dn - d - 1);
  MatX X(dn, k);
  for (int j = 0; j < k; ++j) X.col(j) = (VecX::LinSpaced(dn, 1.0 + j, 2.0 + 3.0 * j).array() * (1.7 + j)).sin();
  double prev = -1;
  int extra = -1;  // steps left once a null vector has appeared
  Eigen::SelfAdjointEigenSolver<MatX> ritz;
  for (int it = 0; it < 16; ++it) {
    X -= Q * (Q.transpose() * X);
    MatX Y = llt.solve(X);
    Y -= Q * (Q.transpose() * Y);
    X = Eigen::HouseholderQR<MatX>(Y).householderQ() * MatX::Identity(dn, k);
    ritz.compute(X.transpose() * (B * X));  // Rayleigh–Ritz on the block
    X = X * ritz.eigenvectors();
    const double r0 = ritz.eigenvalues()(0);
    if (extra > 0 && --extra == 0) break;
    if (r0 <= tol && extra < 0) extra = 3;                // a null vector: a few more steps to clean its support
    if (extra < 0 && it >= 2 && r0 >= 0.5 * prev) break;  // stagnant above the tolerance: no null vector
    prev = r0;
  }
  for (int j = 0; j < k; ++j) {
    const double rho = rayleigh(X.col(j));
    if (rho <= tol)
      out.candidates.push_back(X.col(j));
    else
      out.lambda = out.lambda < 0 ? rho : std::min(out.lambda, rho);
  }
  out.solve_s = since(t1);
  return out;
}

// u minus the element of span{1⊗I_d, p*} that fits most agents (a few random
// pairs of agents, then least squares on the inliers): the sparsest
// representative of u modulo the trivial null space, whose support is the flex's.
VecX SparsestRepresentative(const Formation& f, const VecX& u) {
  const int d = f.d, n = f.n();
  const double inlier_tol = 1e-7 * std::max(u.lpNorm<Eigen::Infinity>(), 1e-300);
  auto fit = [&](const std::vector<int>& agents) {  // least squares u_i ≈ a + b p_i
    MatX A = MatX::Zero(d + 1, d + 1);
    VecX r = VecX::Zero(d + 1);
    for (int i : agents)
      for (int c = 0; c < d; ++c) {
        VecX row = VecX::Zero(d + 1);
        row[c] = 1;
        row[d] = f.target[i * d + c];
        A += row * row.transpose();
        r += row * u[i * d + c];
      }
    const VecX ab = A.ldlt().solve(r);
    VecX res = u;
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < d; ++c) res[i * d + c] -= ab[c] + ab[d] * f.target[i * d + c];
    return res;
  };
  auto inliers = [&](const VecX& res) {
    std::vector<int> in;
    for (int i = 0; i < n; ++i)
      if (res.segment(i * d, d).lpNorm<Eigen::Infinity>() <= inlier_tol) in.push_back(i);
    return in;
  };
  std::mt19937 rng(12345);
  VecX best = u;
  std::vector<int> best_in = inliers(u);
  for (int trial = 0; trial < 24 && n >= 2; ++trial) {
    const int i = static_cast<int>(rng() % static_cast<unsigned>(n));
    const int j = static_cast<int>(rng() % static_cast<unsigned>(n));
    if (i == j || f.target.segment(i * d, d) == f.target.segment(j * d, d)) continue;
    const VecX res = fit({i, j});
    std::vector<int> in = inliers(res);
    if (in.size() > best_in.size()) {
      best = res;
      best_in = std::move(in);
    }
  }
  if (best_in.size() >= 2) {
    const VecX refined = fit(best_in);
    if (inliers(refined).size() >= best_in.size()) best = refined;
  }
  return best;
}

// The exact attempt on one support: the kernel of K restricted to the columns
// of the support's agents (and the rows touching them) by CRT, each basis
// vector checked exactly on the whole matrix.
struct SupportAttempt {
  std::vector<mpq_class> flex;  // full length dn when found
  int primes = 0;
  int kernel_dim = 0;
};

SupportAttempt TryExactOnSupport(const Formation& f, const std::vector<std::vector<int>>& incident,
                                 const std::vector<int>& support, int max_primes,
                                 const std::function<bool()>& out_of_time) {
  const int d = f.d, n = f.n(), dn = d * n;
  std::vector<int> col_of(static_cast<size_t>(n), -1), row_of(static_cast<size_t>(n), -1);
  std::vector<int> row_agents, edges;
  for (size_t s = 0; s < support.size(); ++s) col_of[support[s]] = static_cast<int>(s);
  auto add_row = [&](int a) {
    if (row_of[a] < 0) {
      row_of[a] = static_cast<int>(row_agents.size());
      row_agents.push_back(a);
    }
  };
  std::vector<bool> edge_seen(f.edges.size(), false);
  for (int a : support) {
    add_row(a);
    for (int k : incident[a]) {
      if (edge_seen[k]) continue;
      edge_seen[k] = true;
      edges.push_back(k);
      add_row(f.edges[k].i);
      add_row(f.edges[k].j);
    }
  }
  const int rows = d * static_cast<int>(row_agents.size()), cols = d * static_cast<int>(support.size());
  auto matrix_mod_p = [&](u64 p) {
    std::vector<u64> a(static_cast<size_t>(rows) * cols, 0);
    std::vector<u64> e(static_cast<size_t>(d));
    for (int k : edges) {
      const Edge& ed = f.edges[k];
      u64 ee = 0;
      for (int c = 0; c < d; ++c) {
        e[c] =
            (modular::DoubleModP(f.target[ed.j * d + c], p) + p - modular::DoubleModP(f.target[ed.i * d + c], p)) % p;
        ee = (ee + modular::MulMod(e[c], e[c], p)) % p;
      }
      // Blocks (i,i), (j,j) += W and (i,j), (j,i) −= W; only the support's columns.
      const int blocks[4][3] = {{ed.i, ed.i, 1}, {ed.j, ed.j, 1}, {ed.i, ed.j, -1}, {ed.j, ed.i, -1}};
      for (const auto& blk : blocks) {
        if (col_of[blk[1]] < 0) continue;
        for (int r = 0; r < d; ++r)
          for (int c = 0; c < d; ++c) {
            const u64 w = modular::ScaledBlockEntry(e, ee, r, c, p);
            u64& x = a[static_cast<size_t>(row_of[blk[0]] * d + r) * cols + col_of[blk[1]] * d + c];
            x = (x + (blk[2] > 0 ? w : (p - w) % p)) % p;
          }
      }
    }
    return a;
  };
  std::vector<mpq_class> full(static_cast<size_t>(dn), 0);
  auto judge = [&](const std::vector<mpq_class>& local) {
    for (size_t s = 0; s < support.size(); ++s)
      for (int c = 0; c < d; ++c) full[static_cast<size_t>(support[s]) * d + c] = local[s * d + c];
    const int verdict = modular::InKernel(f, full) ? (modular::OutsideTrivial(f, full) ? 2 : 1) : 0;
    if (verdict != 2)
      for (int a : support)
        for (int c = 0; c < d; ++c) full[static_cast<size_t>(a) * d + c] = 0;
    return verdict;
  };
  const modular::CrtKernelOutcome k = modular::CrtKernel(rows, cols, matrix_mod_p, judge, max_primes, out_of_time);
  SupportAttempt out;
  out.primes = k.primes_used;
  out.kernel_dim = k.free_count;
  if (!k.witness.empty()) {
    judge(k.witness);  // leaves the witness in `full`
    out.flex = std::move(full);
  }
  return out;
}

std::string AgentList(const std::vector<int>& agents) {
  std::string s;
  const size_t shown = std::min<size_t>(agents.size(), 8);
  for (size_t k = 0; k < shown; ++k) s += (k ? ", " : "") + std::to_string(agents[k]);
  if (shown < agents.size()) s += ", ... (" + std::to_string(agents.size() - shown) + " more)";
  return s;
}

}  // namespace

FlexSearchResult SearchSparseFlex(const Formation& f, const FlexSearchOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  auto out_of_time = [&] { return elapsed() > o.time_limit_s; };
  FlexSearchResult res;
  const int d = f.d, n = f.n();
  std::vector<std::vector<int>> incident(static_cast<size_t>(n));
  for (size_t k = 0; k < f.edges.size(); ++k) {
    incident[f.edges[k].i].push_back(static_cast<int>(k));
    incident[f.edges[k].j].push_back(static_cast<int>(k));
  }
  std::vector<std::vector<int>> tried;
  std::function<bool()> attempt_out_of_time = out_of_time;
  auto attempt = [&](std::vector<int> support, const std::string& source) {
    std::sort(support.begin(), support.end());
    if (support.empty() || std::find(tried.begin(), tried.end(), support) != tried.end()) return false;
    tried.push_back(support);
    const SupportAttempt a = TryExactOnSupport(f, incident, support, o.max_primes, attempt_out_of_time);
    if (a.flex.empty()) return false;
    res.found = true;
    res.flex.reserve(a.flex.size());
    for (const auto& x : a.flex) res.flex.push_back(x.get_str());
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < d; ++c)
        if (sgn(a.flex[static_cast<size_t>(i) * d + c]) != 0) {
          res.support.push_back(i);
          break;
        }
    res.source = source;
    res.support_summary = AgentList(res.support);
    res.primes_used = a.primes;
    res.kernel_dim_mod_p = a.kernel_dim;
    return true;
  };
  auto done = [&] {
    res.seconds = elapsed();
    return res;
  };

  // 1. Local structure, O(m): an agent whose incident edges are all parallel
  //    moves along them (a dangling agent, an agent on a line of its neighbours).
  if (o.local_candidates) {
    int tried_local = 0;
    for (int i = 0; i < n && tried_local < 32 && !out_of_time(); ++i) {
      if (incident[i].empty()) continue;
      const Edge& e0 = f.edges[incident[i][0]];
      const VecX g0 = (f.target.segment(e0.j * d, d) - f.target.segment(e0.i * d, d)).normalized();
      bool parallel = true;
      for (int k : incident[i]) {
        const Edge& e = f.edges[k];
        const VecX g = f.target.segment(e.j * d, d) - f.target.segment(e.i * d, d);
        if ((g - g.dot(g0) * g0).norm() > 1e-9 * g.norm()) parallel = false;
      }
      if (!parallel) continue;
      ++tried_local;
      if (attempt({i}, "agent " + std::to_string(i) + ", whose " + std::to_string(incident[i].size()) +
                           " incident edge(s) are parallel"))
        return done();
    }
  }
  if (!o.float_search) {
    res.reason = "no local flex candidate passed the exact check (floating-point search disabled)";
    return done();
  }
  // 2. Floating-point null vectors of B* outside the trivial span.
  const FloatNull fl = FloatNullVectors(f, o);
  res.lambda_estimate = fl.lambda;
  res.factor_seconds = fl.factor_s;
  res.solve_seconds = fl.solve_s;
  if (!fl.why.empty()) {
    res.reason = fl.why;
    return done();
  }
  if (fl.candidates.empty()) {
    res.reason =
        "no floating-point null vector of B* outside span{1 (x) I_d, p*}" +
        (fl.lambda >= 0 ? " (smallest Rayleigh quotient found " + std::to_string(fl.lambda) + ")" : std::string());
    return done();
  }
  // The exact stage gets at least a few seconds of its own: a small support
  // costs little, and the float search may have used the budget.
  const double exact_until = std::max(o.time_limit_s, elapsed() + 5.0);
  auto exact_out_of_time = [&] { return elapsed() > exact_until; };
  attempt_out_of_time = exact_out_of_time;
  int too_large = 0;
  for (const VecX& u : fl.candidates) {
    const VecX r = SparsestRepresentative(f, u);
    VecX rho(n);
    for (int i = 0; i < n; ++i) rho[i] = r.segment(i * d, d).lpNorm<Eigen::Infinity>();
    const double top = rho.maxCoeff();
    if (!(top > 0)) continue;
    for (double thr : {1e-6, 1e-9, 1e-4}) {
      if (exact_out_of_time()) break;
      std::vector<int> support;
      for (int i = 0; i < n; ++i)
        if (rho[i] > thr * top) support.push_back(i);
      if (static_cast<int>(support.size()) > o.max_support_agents) {
        ++too_large;
        continue;
      }
      if (attempt(support, "a floating-point null vector of B* (" + fl.how + "), rationalised on its support"))
        return done();
    }
  }
  res.reason = std::to_string(fl.candidates.size()) + " floating-point null vector(s) of B* outside the trivial span" +
               " found, but none rationalised to an exact flex" +
               (too_large ? " (supports above the limit of " + std::to_string(o.max_support_agents) + " agents)"
                          : std::string()) +
               (exact_out_of_time() ? " within " + std::to_string(exact_until) + " s" : std::string());
  return done();
}

ExactFlexCheck CheckFlexExactly(const Formation& f, const std::vector<std::string>& v) {
  ExactFlexCheck out;
  if (v.size() != static_cast<size_t>(f.d) * f.n()) return out;
  std::vector<mpq_class> q(v.size());
  for (size_t k = 0; k < v.size(); ++k) {
    if (q[k].set_str(v[k], 10) != 0 || q[k].get_den() == 0) return out;
    q[k].canonicalize();
  }
  out.parsed = true;
  out.in_kernel = modular::InKernel(f, q);
  out.outside_trivial = modular::OutsideTrivial(f, q);
  return out;
}

}  // namespace bearing_cert
