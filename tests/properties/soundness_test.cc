// The soundness harness in CI (issue 9): hostile but valid formations through
// check, design, certify and the JSON renderer; every verdict and enclosure
// against exact-rational and 50-digit references (tests/support/soundness.h).
// The same checker runs for an hour in tests/soundness_sweep.cc.
#include <rapidcheck/catch.h>

#include "tests/support/soundness.h"
#include "tests/support/soundness_yaml.h"
#include "tests/support/soundness_equilibrium.h"
#include "tests/support/soundness_hardware.h"

TEST_CASE("no wrong verdict and no missed enclosure on hostile formations", "[properties][soundness]") {
  // Three properties of 100 cases each (RapidCheck's default count).
  for (const char* name : {"hostile formations (1)", "hostile formations (2)", "hostile formations (3)"}) {
    rc::prop(name, [] {
      const bc_test::HostileCase hc = *bc_test::GenHostileCase();
      RC_TAG(hc.kind);
      RC_TAG(hc.f.leader_follower() ? "leaders" : "leaderless");
      const std::vector<std::string> bad = bc_test::HostileViolations(hc);
      for (const auto& b : bad) RC_LOG() << b << "\n";
      RC_ASSERT(bad.empty());
    });
  }
}

TEST_CASE("a hostile formation written as YAML in any style is the same Formation, bit for bit",
          "[properties][soundness][yaml]") {
  rc::prop("YAML styles of hostile formations", [] {
    const bc_test::YamlCase c = *bc_test::GenYamlCase();
    RC_TAG(c.kind);
    const std::vector<std::string> bad = bc_test::YamlViolations(c);
    for (const auto& b : bad) RC_LOG() << b << "\n";
    RC_ASSERT(bad.empty());
  });
}

TEST_CASE("equilibrium starts: every claim agrees with the exact truth, under (3) and (23)",
          "[properties][soundness][equilibrium]") {
  rc::prop("equilibrium starts, leaderless and leader-follower", [] {
    const bc_test::EquilibriumCase ec = *bc_test::GenEquilibriumCase();
    RC_TAG(ec.kind);
    RC_TAG(ec.f.leader_follower() ? "leaders" : "leaderless");
    RC_TAG(ec.f.gains.T_bar ? "(23)" : "(3)");
    const std::vector<std::string> bad = bc_test::EquilibriumViolations(ec);
    for (const auto& b : bad) RC_LOG() << b << "\n";
    RC_ASSERT(bad.empty());
  });
}

TEST_CASE("robot profiles at the extremes: every hardware bound holds, D is exact, no wrong verified",
          "[properties][soundness][hardware]") {
  rc::prop("hardware requirements against exact and 50-digit references", [] {
    const bc_test::HardwareCase hc = *bc_test::GenHardwareCase();
    RC_TAG(hc.kind);
    const std::vector<std::string> bad = bc_test::HardwareViolations(hc);
    for (const auto& b : bad) RC_LOG() << b << "\n";
    RC_ASSERT(bad.empty());
  });
}
