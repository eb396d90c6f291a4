// The trajectory certificate's tube against float simulations (issue 19 §4):
// random small formations (2D/3D, 3–6 agents, with and without leaders),
// random gains under (3) and (23), a box of starts p0 ± R; the float paths
// (Fehlberg 7(8), rtol 1e-13) from the box's corners and random points stay
// within every sample's ball and bands, and no verified claim contradicts them
// (tests/support/trajectory_check.h; the sweep runs the same family for longer).
#include <algorithm>
#include <string>
#include <vector>

#include <rapidcheck/catch.h>

#include "tests/support/trajectory_check.h"

TEST_CASE("float paths from a box of starts stay inside the trajectory certificate's tube",
          "[properties][trajectory]") {
  rc::prop("random small formations, random gains, a box of starts", [] {
    const bc_test::TrajectoryCase tc = *bc_test::GenTrajectoryCase();
    RC_TAG(tc.f.leader_follower() ? "leaders" : "leaderless");
    RC_TAG(tc.f.gains.T_bar ? "(23)" : "(3)");
    std::string summary;
    const std::vector<std::string> bad = bc_test::TrajectoryViolations(tc, &summary);
    // completed / not completed, and why it stopped (the words before the first number).
    RC_TAG(summary.substr(0, summary.find_first_of("0123456789=(")));
    RC_LOG() << "radius " << tc.radius << ": " << summary << "\n";
    for (const auto& b : bad) RC_LOG() << b << "\n";
    RC_ASSERT(bad.empty());
  });
}
