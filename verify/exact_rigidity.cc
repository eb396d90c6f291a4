#include "verify/exact_rigidity.h"

#include <chrono>
#include <functional>
#include <cmath>
#include <numeric>
#include <optional>

#include <gmpxx.h>

#include "lib/bearing_laplacian.h"
#include "lib/internal/format.h"

namespace bearing_cert {
namespace {

using u64 = std::uint64_t;
__extension__ typedef unsigned __int128 u128;  // GCC extension; silences -Wpedantic

u64 MulMod(u64 a, u64 b, u64 p) { return static_cast<u64>(static_cast<u128>(a) * b % p); }

u64 PowMod(u64 a, u64 e, u64 p) {
  u64 r = 1 % p;
  a %= p;
  while (e) {
    if (e & 1) r = MulMod(r, a, p);
    a = MulMod(a, a, p);
    e >>= 1;
  }
  return r;
}

u64 InvMod(u64 a, u64 p) { return PowMod(a, p - 2, p); }  // p prime

bool IsPrime(u64 x) {
  if (x < 2) return false;
  for (u64 q = 2; q * q <= x; ++q)
    if (x % q == 0) return false;
  return true;
}

// The k-th prime below 2^bits.
u64 PrimeBelow(int bits, int k) {
  u64 x = (u64{1} << bits) - 1;
  for (int found = -1;; --x)
    if (IsPrime(x) && ++found == k) return x;
}

// A double x = m·2^e as an element of F_p (p odd).
u64 DoubleModP(double x, u64 p) {
  if (x == 0) return 0;
  int e;
  const double fr = std::frexp(x, &e);                             // x = fr·2^e, 0.5 ≤ |fr| < 1
  const long long m = static_cast<long long>(std::ldexp(fr, 53));  // exact
  e -= 53;
  u64 mm = static_cast<u64>(m < 0 ? -m : m) % p;
  if (m < 0) mm = (p - mm) % p;
  const u64 two = 2 % p;
  const u64 scale = e >= 0 ? PowMod(two, static_cast<u64>(e), p) : InvMod(PowMod(two, static_cast<u64>(-e), p), p);
  return MulMod(mm, scale, p);
}

// Dense K mod p, row-major, entries in [0, p).
std::vector<u64> ScaledLaplacianModP(const Formation& f, u64 p) {
  const int d = f.d, dn = d * f.n();
  std::vector<u64> coord(static_cast<size_t>(dn));
  for (int i = 0; i < dn; ++i) coord[i] = DoubleModP(f.target[i], p);
  std::vector<u64> K(static_cast<size_t>(dn) * dn, 0);
  std::vector<u64> e(d);
  for (const Edge& k : f.edges) {
    u64 ee = 0;
    for (int c = 0; c < d; ++c) {
      e[c] = (coord[k.j * d + c] + p - coord[k.i * d + c]) % p;
      ee = (ee + MulMod(e[c], e[c], p)) % p;
    }
    for (int r = 0; r < d; ++r)
      for (int c = 0; c < d; ++c) {
        const u64 w = ((r == c ? ee : 0) + p - MulMod(e[r], e[c], p)) % p;  // (eᵀe)δ_rc − e_r e_c
        const int ir = k.i * d + r, jr = k.j * d + r, ic = k.i * d + c, jc = k.j * d + c;
        auto add = [&](int row, int col, u64 v) {
          u64& x = K[static_cast<size_t>(row) * dn + col];
          x = (x + v) % p;
        };
        add(ir, ic, w);
        add(jr, jc, w);
        add(ir, jc, (p - w) % p);
        add(jr, ic, (p - w) % p);
      }
  }
  return K;
}

// Rank of an N×N matrix over F_p, p < 2^20, by Gaussian elimination in
// doubles with delayed reduction: |f·b| < p² < 2^40, so 2^12 unreduced updates
// stay below 2^53 and every operation is exact.
int RankModPDouble(std::vector<u64> entries, int N, u64 p) {
  const double dp = static_cast<double>(p);
  std::vector<double> a(entries.begin(), entries.end());
  entries.clear();
  entries.shrink_to_fit();
  auto red = [dp](double x) {
    double r = std::fmod(x, dp);
    return r < 0 ? r + dp : r;
  };
  int rank = 0;
  int since_reduce = 0;
  for (int col = 0; col < N && rank < N; ++col) {
    int piv = -1;
    for (int r = rank; r < N; ++r) {
      double& x = a[static_cast<size_t>(r) * N + col];
      x = red(x);
      if (piv < 0 && x != 0) piv = r;
    }
    if (piv < 0) continue;
    double* prow = &a[static_cast<size_t>(piv) * N];
    if (piv != rank) {
      double* rrow = &a[static_cast<size_t>(rank) * N];
      for (int c = col; c < N; ++c) std::swap(prow[c], rrow[c]);
      prow = rrow;
    }
    for (int c = col; c < N; ++c) prow[c] = red(prow[c]);
    const u64 inv = InvMod(static_cast<u64>(prow[col]), p);
    for (int r = rank + 1; r < N; ++r) {
      double* row = &a[static_cast<size_t>(r) * N];
      if (row[col] == 0) continue;
      const double fct = static_cast<double>(MulMod(static_cast<u64>(row[col]), inv, p));
      for (int c = col; c < N; ++c) row[c] -= fct * prow[c];
    }
    ++rank;
    if (++since_reduce == 2048) {
      since_reduce = 0;
      for (int r = rank; r < N; ++r)
        for (int c = col + 1; c < N; ++c) a[static_cast<size_t>(r) * N + c] = red(a[static_cast<size_t>(r) * N + c]);
    }
  }
  return rank;
}

// Reduced row echelon form over F_p (p < 2^31); returns the pivot columns.
std::vector<int> RrefModP(std::vector<u64>& a, int N, u64 p) {
  std::vector<int> pivots;
  int rank = 0;
  for (int col = 0; col < N && rank < N; ++col) {
    int piv = -1;
    for (int r = rank; r < N; ++r)
      if (a[static_cast<size_t>(r) * N + col] != 0) {
        piv = r;
        break;
      }
    if (piv < 0) continue;
    if (piv != rank)
      for (int c = 0; c < N; ++c) std::swap(a[static_cast<size_t>(piv) * N + c], a[static_cast<size_t>(rank) * N + c]);
    u64* prow = &a[static_cast<size_t>(rank) * N];
    const u64 inv = InvMod(prow[col], p);
    for (int c = col; c < N; ++c) prow[c] = prow[c] * inv % p;
    for (int r = 0; r < N; ++r) {
      if (r == rank) continue;
      u64* row = &a[static_cast<size_t>(r) * N];
      const u64 fct = row[col];
      if (fct == 0) continue;
      const u64 neg = p - fct;
      for (int c = col; c < N; ++c) row[c] = (row[c] + neg * prow[c]) % p;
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

// Exact rank of a small dense rational matrix (rows × cols).
int RationalRank(std::vector<std::vector<mpq_class>> a) {
  const int rows = static_cast<int>(a.size());
  if (rows == 0) return 0;
  const int cols = static_cast<int>(a[0].size());
  int rank = 0;
  for (int c = 0; c < cols && rank < rows; ++c) {
    int piv = -1;
    for (int r = rank; r < rows; ++r)
      if (a[r][c] != 0) {
        piv = r;
        break;
      }
    if (piv < 0) continue;
    std::swap(a[piv], a[rank]);
    for (int r = rank + 1; r < rows; ++r) {
      if (a[r][c] == 0) continue;
      const mpq_class fct = a[r][c] / a[rank][c];
      for (int k = c; k < cols; ++k) a[r][k] -= fct * a[rank][k];
    }
    ++rank;
  }
  return rank;
}

// Exact check K v = 0 (K: edge blocks (eᵀe)I − eeᵀ, the same kernel as B*).
bool InKernel(const Formation& f, const std::vector<mpq_class>& v) {
  const int d = f.d, n = f.n();
  std::vector<mpq_class> Kv(static_cast<size_t>(d) * n, 0);
  std::vector<mpq_class> e(d), dv(d);
  for (const Edge& k : f.edges) {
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
  for (const auto& x : Kv)
    if (x != 0) return false;
  return true;
}

// Exact check v ∉ span{1⊗e_1, ..., 1⊗e_d, p*}.
bool OutsideTrivial(const Formation& f, const std::vector<mpq_class>& v) {
  const int d = f.d, n = f.n();
  std::vector<std::vector<mpq_class>> rows(d + 2, std::vector<mpq_class>(static_cast<size_t>(d) * n, 0));
  for (int c = 0; c < d; ++c)
    for (int i = 0; i < n; ++i) rows[c][i * d + c] = 1;
  for (int i = 0; i < d * n; ++i) rows[d][i] = mpq_class(f.target[i]);
  std::vector<std::vector<mpq_class>> base(rows.begin(), rows.begin() + d + 1);
  const int base_rank = RationalRank(base);
  rows[d + 1] = v;
  return RationalRank(rows) == base_rank + 1;
}

bool IsExactFlex(const Formation& f, const std::vector<mpq_class>& v) { return InKernel(f, v) && OutsideTrivial(f, v); }

int Components(const Formation& f, std::vector<int>* label) {
  const int n = f.n();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  for (const Edge& e : f.edges) parent[find(e.i)] = find(e.j);
  label->assign(n, 0);
  int count = 0;
  std::vector<int> id(n, -1);
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    if (id[r] < 0) id[r] = count++;
    (*label)[i] = id[r];
  }
  return count;
}

std::vector<std::string> ToStrings(const std::vector<mpq_class>& v) {
  std::vector<std::string> out;
  out.reserve(v.size());
  for (const auto& x : v) out.push_back(x.get_str());
  return out;
}

}  // namespace

int RankModPrime(const Formation& f, std::uint32_t p) {
  const int dn = f.d * f.n();
  return RankModPDouble(ScaledLaplacianModP(f, p), dn, p);
}

RigidityCertificate CertifyRigidity(const Formation& f, const RigidityOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  RigidityCertificate c;
  const int d = f.d, n = f.n(), dn = d * n;
  c.expected_rank = dn - d - 1;
  c.rank_upper = c.expected_rank;  // d+1 independent null vectors (p* is not one point: no edge is degenerate)

  std::vector<int> label;
  const int comps = Components(f, &label);
  if (comps > 1) {
    // Translate the component of agent 0 along the first axis: an exact flex.
    std::vector<mpq_class> v(static_cast<size_t>(dn), 0);
    for (int i = 0; i < n; ++i)
      if (label[i] == label[0]) v[i * d] = 1;
    if (IsExactFlex(f, v)) {
      c.verdict = Verdict::kRefuted;
      c.method = "exact rational flex";
      c.reason = "the graph is disconnected (" + std::to_string(comps) +
                 " components): translating one component is an infinitesimal flex";
      c.flex = ToStrings(v);
      c.rank_upper = c.expected_rank - 1;
      c.seconds = elapsed();
      return c;
    }
  }
  if (dn > o.max_dim) {
    c.method = "none";
    c.reason = "dn = " + std::to_string(dn) + " exceeds the exact-rigidity limit of " + std::to_string(o.max_dim);
    c.seconds = elapsed();
    return c;
  }
  for (int k = 0; k < o.primes; ++k) {
    const u64 p = PrimeBelow(20, k);
    const int r = RankModPrime(f, static_cast<std::uint32_t>(p));
    if (r > c.rank_lower) {
      c.rank_lower = r;
      c.prime = p;
      c.rank_mod_p = r;
    }
    if (r == c.expected_rank) {
      c.verdict = Verdict::kVerified;
      c.method = "modular rank";
      c.reason = "rank of the integer-scaled bearing Laplacian modulo " + std::to_string(p) + " is " +
                 std::to_string(r) + " = dn - d - 1, a lower bound on the rank over Q";
      c.seconds = elapsed();
      return c;
    }
    if (elapsed() > o.time_limit_s) break;
  }
  // Rank deficient modulo every prime tried: look for an exact rational flex by
  // reduced row echelon forms modulo 31-bit primes, CRT and rational
  // reconstruction. Primes are added until a reconstructed kernel vector checks
  // exactly: dyadic coordinates with 53-bit mantissas give flexes whose
  // rationals need far more than the 62 bits of two primes (e.g. agents on a
  // line through (0.1, 0.3)).
  if (dn > o.max_flex_dim || elapsed() > o.time_limit_s) {
    c.method = "modular rank";
    c.reason = "rank modulo primes is " + std::to_string(c.rank_lower) + " < " + std::to_string(c.expected_rank) +
               ", but the exact flex search is limited to dn <= " + std::to_string(o.max_flex_dim);
    c.seconds = elapsed();
    return c;
  }
  std::vector<int> piv;                     // pivot columns shared by the accumulated primes
  std::vector<int> free_cols;               // the other columns
  std::vector<std::vector<mpz_class>> acc;  // acc[r][k]: entry piv[r] of the kernel vector of free_cols[k], mod M
  mpz_class M = 1;
  int primes_used = 0;
  u64 next = (u64{1} << 31) - 1;
  for (int k = 0; k < o.max_flex_primes && elapsed() < o.time_limit_s; ++k) {
    while (!IsPrime(next)) --next;
    const u64 p = next--;
    std::vector<u64> a = ScaledLaplacianModP(f, p);
    const std::vector<int> pk = RrefModP(a, dn, p);
    if (pk.size() > piv.size() || k == 0) {
      // A larger rank modulo p: the earlier primes were unlucky; start over.
      piv = pk;
      std::vector<bool> is_pivot(dn, false);
      for (int col : piv) is_pivot[col] = true;
      free_cols.clear();
      for (int col = 0; col < dn; ++col)
        if (!is_pivot[col]) free_cols.push_back(col);
      acc.assign(piv.size(), std::vector<mpz_class>(free_cols.size(), 0));
      M = 1;
      primes_used = 0;
    } else if (pk != piv) {
      continue;  // unlucky prime
    }
    c.rank_lower = std::max(c.rank_lower, static_cast<int>(piv.size()));
    // CRT: x ≡ acc (mod M), x ≡ −a[r][free] (mod p).
    const u64 inv_m = InvMod(static_cast<u64>(mpz_fdiv_ui(M.get_mpz_t(), static_cast<unsigned long>(p))), p);
    for (size_t r = 0; r < piv.size(); ++r)
      for (size_t q = 0; q < free_cols.size(); ++q) {
        const u64 xp = (p - a[r * dn + free_cols[q]]) % p;
        const u64 am = static_cast<u64>(mpz_fdiv_ui(acc[r][q].get_mpz_t(), static_cast<unsigned long>(p)));
        const u64 t = MulMod((xp + p - am) % p, inv_m, p);
        acc[r][q] += M * mpz_class(static_cast<unsigned long>(t));
      }
    M *= mpz_class(static_cast<unsigned long>(p));
    ++primes_used;
    if (primes_used < 2) continue;  // a single prime cannot confirm a reconstruction
    // Every reconstructed basis vector of the kernel that checks exactly lowers
    // the rank bound; the first one outside the trivial span is the witness.
    int in_kernel = 0;
    std::vector<mpq_class> witness;
    for (size_t q = 0; q < free_cols.size() && elapsed() < o.time_limit_s; ++q) {
      std::vector<mpq_class> v(static_cast<size_t>(dn), 0);
      v[free_cols[q]] = 1;
      bool ok = true;
      for (size_t r = 0; r < piv.size() && ok; ++r) {
        auto rq = Reconstruct(acc[r][q], M);
        if (!rq)
          ok = false;
        else
          v[piv[r]] = *rq;
      }
      if (!ok || !InKernel(f, v)) continue;
      ++in_kernel;  // independent of the others: its free coordinate is the only nonzero one among free columns
      if (witness.empty() && OutsideTrivial(f, v)) witness = v;
    }
    if (!witness.empty()) {
      const int free_count = static_cast<int>(free_cols.size());
      c.verdict = Verdict::kRefuted;
      c.method = "exact rational flex";
      c.rank_upper = dn - in_kernel;
      const bool exact = in_kernel == free_count && c.rank_upper == c.rank_lower;
      c.reason = "an exact rational v with B* v = 0 outside span{1 (x) I_d, p*} exists; " +
                 std::string(exact ? "rank B* = " + std::to_string(c.rank_upper) + " exactly"
                                   : "rank B* <= " + std::to_string(c.rank_upper)) +
                 " < dn - d - 1 = " + std::to_string(c.expected_rank) + " (reconstructed modulo " +
                 std::to_string(primes_used) + " primes)";
      c.flex = ToStrings(witness);
      c.seconds = elapsed();
      return c;
    }
  }
  c.method = "modular rank";
  c.reason = "rank modulo primes is " + std::to_string(c.rank_lower) + " < " + std::to_string(c.expected_rank) +
             " and no exact flex was reconstructed within " + std::to_string(o.max_flex_primes) + " primes and " +
             internal::Num(o.time_limit_s) + " s";
  c.seconds = elapsed();
  return c;
}

}  // namespace bearing_cert
