// Refuting bearing rigidity at any size: a sparse search for an exact rational
// infinitesimal flex (docs/theory.md §6.1). Candidates come from the local
// structure (an agent whose edges are all parallel) and from floating-point
// null vectors of B* outside span{1⊗I_d, p*} (shift-invert block iteration on B* + τI,
// CHOLMOD); each is rationalised on its support and checked exactly.
#pragma once

#include <string>
#include <vector>

#include "lib/formation.h"

namespace bearing_cert {

/// Limits of the sparse flex search.
struct FlexSearchOptions {
  bool local_candidates = true;  ///< try agents whose incident edges are all parallel first
  bool float_search = true;      ///< floating-point null vectors of B* (shift-invert block iteration)
  int dense_max_dim = 600;       ///< up to this dn the float null space comes from a dense eigensolver
  int max_support_agents = 100;  ///< largest support rationalised exactly
  int max_primes = 64;           ///< most 31-bit primes combined (CRT) per support
  double time_limit_s = 60;      ///< wall-clock budget
};

/// The outcome: an exact flex, or why none was certified.
struct FlexSearchResult {
  bool found = false;
  std::vector<std::string> flex;  ///< exact rational v, one entry per coordinate (dn), when found
  std::vector<int> support;       ///< agents where v ≠ 0, ascending
  std::string source;             ///< where the candidate came from
  std::string support_summary;    ///< the support's first agents, e.g. "3, 17, ... (5 more)"
  int primes_used = 0;            ///< primes of the CRT reconstruction on the support
  int kernel_dim_mod_p = 0;       ///< dimension of the kernel of K restricted to the support's columns, mod p
  std::string reason;             ///< when not found: why (one sentence)
  double lambda_estimate = -1;  ///< smallest Rayleigh quotient of B* outside the trivial span seen (float; −1 if none)
  double factor_seconds = 0;    ///< of which: the sparse factorisation of B* + τI
  double solve_seconds = 0;     ///< of which: the block inverse iteration
  double seconds = 0;
};

/// Searches for an exact flex. Never claims one that has not passed the exact
/// check: K v = 0 in rationals (K: edge blocks (eᵀe)I − eeᵀ of the exact
/// input doubles, the same kernel as B*) and v ∉ span{1⊗I_d, p*}.
FlexSearchResult SearchSparseFlex(const Formation& f, const FlexSearchOptions& options = {});

/// The exact check of a claimed flex v (rational strings "p/q" or integers,
/// one per coordinate): K v = 0 and v outside the trivial span.
struct ExactFlexCheck {
  bool parsed = false;
  bool in_kernel = false;
  bool outside_trivial = false;
  bool ok() const { return parsed && in_kernel && outside_trivial; }
};
ExactFlexCheck CheckFlexExactly(const Formation& f, const std::vector<std::string>& v);

}  // namespace bearing_cert
