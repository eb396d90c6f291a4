// Exact decision of infinitesimal bearing rigidity for the exact input doubles.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lib/formation.h"
#include "lib/verdict.h"

namespace bearing_cert {

/// Limits of the exact rigidity decision; beyond them the verdict is inconclusive.
struct RigidityOptions {
  int max_dim = 6000;         ///< largest dn handled by dense modular elimination
  int primes = 3;             ///< primes tried before looking for a flex
  int max_flex_dim = 3000;    ///< largest dn for the exact flex search
  int max_flex_primes = 64;   ///< most 31-bit primes combined (CRT) to reconstruct a flex
  double time_limit_s = 120;  ///< wall-clock budget
  bool sparse_flex = true;    ///< the sparse flex search of verify/flex_search.h (any dn)
};

/// The rigidity certificate: verdict, method and witness.
struct RigidityCertificate {
  Verdict verdict = Verdict::kInconclusive;
  std::string method;       ///< "modular rank", "exact rational flex", ...
  std::string reason;       ///< one sentence: why this verdict
  int expected_rank = 0;    ///< dn − d − 1
  int rank_lower = -1;      ///< proven: rank B* ≥ rank_lower (from rank mod p), −1 if unknown
  int rank_upper = -1;      ///< proven: rank B* ≤ rank_upper
  std::uint64_t prime = 0;  ///< the prime of the modular rank
  int rank_mod_p = -1;
  std::vector<std::string> flex;  ///< exact rational flex (refuted), one entry per coordinate
  double seconds = 0;
};

/// Rank of the integer-scaled bearing Laplacian modulo p: the matrix with edge
/// blocks (e_kᵀe_k)I − e_k e_kᵀ (same rank as B*, docs/theory.md §6.1), its dyadic
/// entries mapped to F_p. A lower bound on the rank over Q.
int RankModPrime(const Formation& f, std::uint32_t p);

/// Decides rank B* = dn − d − 1 exactly: verified by a modular rank (dn ≤
/// max_dim), refuted by an exact rational flex v with B*v = 0, v ∉ span{1⊗I_d, p*}:
/// first the sparse search (any dn; an agent whose edges are all parallel, then
/// a floating-point null vector rationalised on its support), then for dn ≤
/// max_flex_dim a CRT reconstruction on the whole matrix.
RigidityCertificate CertifyRigidity(const Formation& f, const RigidityOptions& options = {});

}  // namespace bearing_cert
