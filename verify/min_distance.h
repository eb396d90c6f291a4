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
/// Why no pair can be missed: the agents are sorted by their exact coordinate
/// along one axis; every pair (i, j) that the sweep skips has an enclosed
/// axis gap whose LOWER end already exceeds u, the upper end of some pair's
/// enclosed distance seen so far, and |x_j − x_i| ≤ ‖p_j − p_i‖, so that pair
/// is certainly farther apart than the minimum. Every minimising pair is
/// therefore evaluated, and [min of lower ends, final u] encloses d_min.
/// Cost: O(n log n) sort plus the pairs inside an axis slab of width u, i.e.
/// O(n) for spread-out points; O(n²) only when nearly all points lie in one
/// slab across the axis of largest spread.
Interval EncloseMinDistance(int d, const VecX& p);

}  // namespace bearing_cert
