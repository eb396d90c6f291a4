// The judgements of a simulation (Theorems 2/4, (7), (11), (12)-(14), Remark 7)
// from its measured figures, each with its rule and evidence in words.
#pragma once

#include "analysis/simulate.h"
#include "lib/gain_schedule.h"

namespace bearing_cert::analysis::internal {

/// What the judgements need beside the figures.
struct JudgeInput {
  const SimulateOptions& options;
  double alpha = 0, beta = 0;  ///< the rates of (11) from design
  const Schedule& schedule;
  double s_star = 1;       ///< the target's scale (leaderless)
  bool projected = false;  ///< the leaderless projection ran
};

/// Appends the judgements to r->judgements, in the order of Claim.
void Judge(const JudgeInput& in, SimulationResult* r);

}  // namespace bearing_cert::analysis::internal
