#include "verify/exact_rigidity.h"

#include <chrono>
#include <functional>
#include <cmath>
#include <numeric>
#include <optional>

#include <gmpxx.h>

#include "lib/bearing_laplacian.h"
#include "lib/internal/format.h"
#include "verify/flex_search.h"
#include "verify/internal/modular.h"

namespace bearing_cert {
namespace {

using modular::DoubleModP;
using modular::InvMod;
using modular::MulMod;
using modular::PrimeBelow;
using modular::u64;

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
        const u64 w = modular::ScaledBlockEntry(e, ee, r, c, p);  // (eᵀe)δ_rc − e_r e_c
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

bool IsExactFlex(const Formation& f, const std::vector<mpq_class>& v) {
  return modular::InKernel(f, v) && modular::OutsideTrivial(f, v);
}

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
  // The sparse flex search (verify/flex_search.h): local candidates, then a
  // floating-point null vector outside the trivial span, rationalised on its
  // support and checked exactly. Run where the modular rank has not verified
  // rigidity: beyond max_dim, or after a rank deficient modulo a prime.
  std::string sparse_why;
  auto sparse_flex = [&](bool float_search) {
    if (!o.sparse_flex) return false;
    FlexSearchOptions so;
    so.float_search = float_search;
    so.time_limit_s = std::max(0.0, o.time_limit_s - elapsed());
    const FlexSearchResult r = SearchSparseFlex(f, so);
    if (!r.found) {
      if (float_search) sparse_why = r.reason;
      return false;
    }
    c.verdict = Verdict::kRefuted;
    c.method = "exact rational flex";
    c.rank_upper = c.expected_rank - 1;
    c.reason = "an exact rational v with B* v = 0 outside span{1 (x) I_d, p*} exists, supported on " +
               std::to_string(r.support.size()) + " agent(s) (" + r.support_summary +
               "), so rank B* <= dn - d - 2 = " + std::to_string(c.rank_upper) +
               " < dn - d - 1 = " + std::to_string(c.expected_rank) + " (candidate: " + r.source +
               "; kernel of K on its columns modulo " + std::to_string(r.primes_used) +
               " primes, checked exactly on the whole matrix)";
    c.flex = r.flex;
    c.seconds = elapsed();
    return true;
  };
  if (sparse_flex(false)) return c;  // O(m): agents whose edges are all parallel
  if (dn > o.max_dim) {
    c.method = "none";
    c.reason = "dn = " + std::to_string(dn) + " exceeds the exact-rigidity limit of " + std::to_string(o.max_dim);
    if (sparse_flex(true)) return c;
    if (!sparse_why.empty()) c.reason += "; sparse flex search: " + sparse_why;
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
    if (k == 0 && sparse_flex(true)) {
      c.rank_lower = std::min(c.rank_lower, c.rank_upper);
      return c;
    }
    if (elapsed() > o.time_limit_s) break;
  }
  // Rank deficient modulo every prime tried: look for an exact rational flex by
  // reduced row echelon forms of the whole K modulo 31-bit primes, CRT and
  // rational reconstruction. Primes are added until a reconstructed kernel
  // vector checks exactly: dyadic coordinates with 53-bit mantissas give flexes
  // whose rationals need far more than the 62 bits of two primes (e.g. agents
  // on a line through (0.1, 0.3)).
  if (dn > o.max_flex_dim || elapsed() > o.time_limit_s) {
    c.method = "modular rank";
    c.reason = "rank modulo primes is " + std::to_string(c.rank_lower) + " < " + std::to_string(c.expected_rank) +
               ", but the exact flex search is limited to dn <= " + std::to_string(o.max_flex_dim);
    if (!sparse_why.empty()) c.reason += "; sparse flex search: " + sparse_why;
    c.seconds = elapsed();
    return c;
  }
  const modular::Judge judge = [&](const std::vector<mpq_class>& v) {
    return modular::InKernel(f, v) ? (modular::OutsideTrivial(f, v) ? 2 : 1) : 0;
  };
  const modular::CrtKernelOutcome k = modular::CrtKernel(
      dn, dn, [&](u64 p) { return ScaledLaplacianModP(f, p); }, judge, o.max_flex_primes,
      [&] { return elapsed() > o.time_limit_s; });
  c.rank_lower = std::max(c.rank_lower, k.rank_mod_p);
  if (!k.witness.empty()) {
    c.verdict = Verdict::kRefuted;
    c.method = "exact rational flex";
    c.rank_upper = dn - k.in_kernel;
    const bool exact = k.in_kernel == k.free_count && c.rank_upper == c.rank_lower;
    c.reason = "an exact rational v with B* v = 0 outside span{1 (x) I_d, p*} exists; " +
               std::string(exact ? "rank B* = " + std::to_string(c.rank_upper) + " exactly"
                                 : "rank B* <= " + std::to_string(c.rank_upper)) +
               " < dn - d - 1 = " + std::to_string(c.expected_rank) + " (reconstructed modulo " +
               std::to_string(k.primes_used) + " primes)";
    c.flex = ToStrings(k.witness);
    c.seconds = elapsed();
    return c;
  }
  c.method = "modular rank";
  c.reason = "rank modulo primes is " + std::to_string(c.rank_lower) + " < " + std::to_string(c.expected_rank) +
             " and no exact flex was reconstructed within " + std::to_string(o.max_flex_primes) + " primes and " +
             internal::Num(o.time_limit_s) + " s";
  if (!sparse_why.empty()) c.reason += "; sparse flex search: " + sparse_why;
  c.seconds = elapsed();
  return c;
}

}  // namespace bearing_cert
