// Whether the start of a formation is an equilibrium of the law (2)/(18),
// decided in exact rational arithmetic on the input doubles, and the exact
// comparison of its smallest inter-agent distance with gamma.
#pragma once

#include <string>

#include "lib/formation.h"
#include "lib/verdict.h"

namespace bearing_cert {

/// F(δ(t0)) = 0 for δ(t0) = p0 − p*, decided exactly.
///
/// Each edge k contributes ±P_{g_k} g*_k to the rows of its endpoints, and
/// P_{g_k} g*_k = 0 iff the start vector e_k and the target vector e*_k are
/// parallel: every 2×2 minor of [e_k, e*_k] vanishes, a rational equality on
/// differences of doubles (no square root). So "every edge parallel" proves
/// F = 0. Conversely, with every leader on its target (or none),
/// δᵀF(δ) = −Σ_k ‖e*_k‖ ‖P_{g_k} g*_k‖² (docs/theory.md §2), so F = 0 forces
/// every edge to be parallel, and one non-parallel edge proves F ≠ 0.
struct StartEquilibrium {
  /// verified: F(δ(t0)) = 0; refuted: F(δ(t0)) ≠ 0; inconclusive: F is not
  /// defined at p0 (an edge of length 0) or, with a leader off its target
  /// (not a valid file), a non-parallel edge decides nothing.
  Verdict verdict = Verdict::kInconclusive;
  int reversed = 0;    ///< verified: edges with g_k = −g*_k (the rest have g_k = g*_k)
  int edge = -1;       ///< refuted: the first edge (index into f.edges) with e_k not parallel to e*_k
  std::string reason;  ///< one clause in words
};

/// Decides F(p0 − p*) = 0 for the law of f (leaders get F_i = 0, so an edge
/// between two leaders is not looked at). Stops at the first non-parallel edge.
StartEquilibrium DecideStartEquilibrium(const Formation& f, const VecX& p0);

/// min_{i≠j} ‖p_i − p_j‖ > gamma, decided exactly (‖p_i − p_j‖² against
/// gamma² in rationals) over all pairs when n ≤ max_agents; inconclusive above.
Verdict ExactMinDistanceAbove(int d, const VecX& p, double gamma, int max_agents = 1000);

}  // namespace bearing_cert
