// An animation of the simulated trajectories for the HTML report: one
// self-contained SVG with SMIL <animate> elements (no script), the agents
// moving from p(t0) to the target over the recorded samples.
#pragma once

#include <string>

#include "analysis/simulate.h"
#include "lib/formation.h"

namespace bearing_cert {

/// The stem of the animation file in a report directory.
inline constexpr const char* kAnimationStem = "trajectories_animated";

/// The animated SVG: target edges and positions, each agent's path, and the
/// agents moving along it (leaders in another colour) in `seconds` per loop,
/// sampled at `frames` instants uniform in t. 3D formations are drawn in an
/// oblique view of their first three coordinates. Deterministic: the
/// same result gives the same bytes.
std::string TrajectoryAnimationSvg(const Formation& f, const analysis::SimulationResult& sim, int frames = 80,
                                   double seconds = 8.0);

}  // namespace bearing_cert
