// Modular arithmetic, CRT kernel reconstruction and the exact flex checks
// shared by verify/exact_rigidity.cc and verify/flex_search.cc (internal:
// GMP types in the interface).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <gmpxx.h>

#include "lib/formation.h"

namespace bearing_cert::modular {

using u64 = std::uint64_t;
__extension__ typedef unsigned __int128 u128;  // GCC extension; silences -Wpedantic

inline u64 MulMod(u64 a, u64 b, u64 p) { return static_cast<u64>(static_cast<u128>(a) * b % p); }

inline u64 PowMod(u64 a, u64 e, u64 p) {
  u64 r = 1 % p;
  a %= p;
  while (e) {
    if (e & 1) r = MulMod(r, a, p);
    a = MulMod(a, a, p);
    e >>= 1;
  }
  return r;
}

inline u64 InvMod(u64 a, u64 p) { return PowMod(a, p - 2, p); }  // p prime

inline bool IsPrime(u64 x) {
  if (x < 2) return false;
  for (u64 q = 2; q * q <= x; ++q)
    if (x % q == 0) return false;
  return true;
}

/// The k-th prime below 2^bits.
inline u64 PrimeBelow(int bits, int k) {
  u64 x = (u64{1} << bits) - 1;
  for (int found = -1;; --x)
    if (IsPrime(x) && ++found == k) return x;
}

/// A double x = m·2^e as an element of F_p (p odd).
inline u64 DoubleModP(double x, u64 p) {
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

/// The block (eᵀe)δ_rc − e_r e_c of the integer-scaled Laplacian K mod p, for
/// the edge vector e mod p.
inline u64 ScaledBlockEntry(const std::vector<u64>& e, u64 ee, int r, int c, u64 p) {
  return ((r == c ? ee : 0) + p - MulMod(e[r], e[c], p)) % p;
}

/// The candidate-judging callback of CrtKernel: 0 not in the kernel, 1 in the
/// kernel (trivial or not yet a witness), 2 an exact witness.
using Judge = std::function<int(const std::vector<mpq_class>&)>;

/// What CrtKernel found.
struct CrtKernelOutcome {
  std::vector<mpq_class> witness;  ///< the first candidate judged 2 (empty: none)
  int rank_mod_p = -1;             ///< rank of the matrix modulo the accumulated primes
  int free_count = 0;              ///< columns without a pivot (the kernel's dimension mod p)
  int in_kernel = 0;               ///< reconstructed basis vectors judged ≥ 1 at the last attempt
  int primes_used = 0;
};

/// Kernel of a rows×cols integer matrix (given modulo each prime by
/// `matrix_mod_p`, row-major) by reduced row echelon forms modulo 31-bit primes,
/// the Chinese remainder theorem and rational reconstruction of each RREF kernel
/// basis vector; every reconstruction is handed to `judge`, which checks it
/// exactly. Stops at the first witness, after `max_primes` primes, or when
/// `out_of_time()` is true.
CrtKernelOutcome CrtKernel(int rows, int cols, const std::function<std::vector<u64>(u64)>& matrix_mod_p,
                           const Judge& judge, int max_primes, const std::function<bool()>& out_of_time);

/// Exact check K v = 0 (K: edge blocks (eᵀe)I − eeᵀ, the same kernel as B*), in
/// O(m): edges with v = 0 at both ends contribute nothing and are skipped.
bool InKernel(const Formation& f, const std::vector<mpq_class>& v);

/// Exact check v ∉ span{1⊗e_1, ..., 1⊗e_d, p*}, in O(dn).
bool OutsideTrivial(const Formation& f, const std::vector<mpq_class>& v);

}  // namespace bearing_cert::modular
