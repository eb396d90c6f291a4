// A certified enclosure of d_min = min over ALL pairs i ≠ j of ‖p_i − p_j‖.
#pragma once

#include "lib/types.h"
#include "verify/interval.h"

namespace bearing_cert {

/// An enclosure of ‖b − a‖ for points given by exact doubles: the differences
/// are enclosed, scaled by a power of two so that the largest lies in [1, 2)
/// (no underflow or overflow of the squares), and the scaling is undone with
/// every inexact step rounded outward. Sound for every pair of finite doubles,
/// including pairs 1e-300 apart (their squared distance underflows in plain
/// floating point) and exactly coincident points ([0, 0]).
Interval EnclosePairDistance(int d, const double* a, const double* b);

/// Enclosure of d_min over all pairs (n ≥ 2).
///
/// First an upper bound u: the least upper end of the enclosed distances of
/// the pairs adjacent in the order along the axis of largest spread (some
/// pair is at most u apart, so d_min ≤ u). Then, for d ≤ 3, a uniform grid of
/// cells of side h = 2^e > u: the cell of an agent is floor(x / h) per
/// coordinate, exact because dividing by a power of two is exact (an agent
/// whose scaled coordinate would underflow, or whose index would leave ±2^62,
/// sends the whole call to the sweep below). Two agents whose cells differ by
/// 2 or more along some axis have that coordinate more than h > u ≥ d_min
/// apart, so every minimising pair lies in the same or adjacent cells, and
/// exactly those pairs are evaluated: [least lower end, least upper end]
/// encloses d_min. Cost O(n) expected (O(n log n) for the sort), a few dozen
/// pairs per agent on a lattice.
///
/// The sweep (d > 3, or the exceptional coordinates above): every pair (i, j)
/// it skips has an enclosed axis gap whose LOWER end already exceeds u, the
/// upper end of some pair's enclosed distance seen so far, and
/// |x_j − x_i| ≤ ‖p_j − p_i‖, so that pair is certainly farther apart than the
/// minimum. O(n²) when nearly all points lie in one slab across the axis.
Interval EncloseMinDistance(int d, const VecX& p);

}  // namespace bearing_cert
