// soundness_sweep: the soundness harness of tests/properties/soundness_test.cc
// for as long as you like. Draws hostile formations from consecutive seeds,
// checks each against the exact and 50-digit references (and, every eighth
// seed, a trajectory certificate against float paths), prints every
// violation with the formation file that shows it, and a summary line.
// Usage: soundness_sweep [minutes=60] [first-seed=1]
// Exit 0: no violation; 1: some violation (each printed); 2: bad arguments.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tests/support/soundness.h"
#include "tests/support/soundness_yaml.h"
#include "tests/support/soundness_equilibrium.h"
#include "tests/support/soundness_hardware.h"
#include "tests/support/trajectory_check.h"

namespace {

// One draw of a family's generator at this seed, or none when the draw is
// not a valid case (RC_DISCARD, or a generation failure).
template <typename Case>
std::optional<Case> Draw(const rc::Gen<Case>& gen, unsigned long long seed) {
  try {
    return gen(rc::Random(seed), static_cast<int>(seed % 101)).value();
  } catch (const rc::GenerationFailure&) {
  } catch (const rc::detail::CaseResult&) {  // RC_DISCARD: the draw was not a valid file
  }
  return std::nullopt;
}

// Prints a case's violations with the case itself; whether there were any.
template <typename Case>
bool Report(const std::vector<std::string>& bad, const std::string& family, unsigned long long seed, const Case& c) {
  if (bad.empty()) return false;
  std::cout << "VIOLATION" << family << " at seed " << seed << ":\n";
  for (const auto& b : bad) std::cout << "  " << b << "\n";
  bc_test::showValue(c, std::cout);
  std::cout << "\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double minutes = 60;
  unsigned long long seed = 1;
  if (argc > 1) minutes = std::atof(argv[1]);
  if (argc > 2) seed = std::strtoull(argv[2], nullptr, 10);
  if (argc > 3 || !(minutes > 0)) {
    std::cerr << "usage: soundness_sweep [minutes=60] [first-seed=1]\n";
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  long cases = 0, discarded = 0, failures = 0;
  std::map<std::string, long> kinds;
  const rc::Gen<bc_test::HostileCase> gen = bc_test::GenHostileCase();
  const rc::Gen<bc_test::YamlCase> yaml_gen = bc_test::GenYamlCase();
  const rc::Gen<bc_test::EquilibriumCase> gen_equilibrium = bc_test::GenEquilibriumCase();
  double last_report = 0;
  const rc::Gen<bc_test::HardwareCase> hardware_gen = bc_test::GenHardwareCase();
  const rc::Gen<bc_test::TrajectoryCase> trajectory_gen = bc_test::GenTrajectoryCase();
  for (; elapsed() < minutes * 60; ++seed) {
    if (seed % 4 == 2) {  // every fourth seed: a robot profile and the hardware requirements
      const std::optional<bc_test::HardwareCase> hw = Draw(hardware_gen, seed);
      if (!hw) {
        ++discarded;
        continue;
      }
      ++cases;
      ++kinds["hardware: " + hw->kind];
      failures += Report(bc_test::HardwareViolations(*hw), "", seed, *hw);
      continue;
    }
    if (seed % 4 == 0) {  // issue 21: equilibrium starts, under (3) and (23)
      const std::optional<bc_test::EquilibriumCase> ec = Draw(gen_equilibrium, seed);
      if (!ec) {
        ++discarded;
        continue;
      }
      ++cases;
      ++kinds["equilibrium: " + ec->kind + (ec->f.leader_follower() ? ", leaders" : "")];
      failures += Report(bc_test::EquilibriumViolations(*ec), "", seed, *ec);
      continue;
    }
    const std::optional<bc_test::HostileCase> hc = Draw(gen, seed);
    if (!hc) {
      ++discarded;
      continue;
    }
    ++cases;
    ++kinds[hc->kind + (hc->f.leader_follower() ? ", leaders" : "") + (hc->normalize ? ", --normalize" : "") +
            (hc->sparse ? ", sparse path" : "")];
    failures += Report(bc_test::HostileViolations(*hc), "", seed, *hc);
    // The YAML family (tests/support/soundness_yaml.h): the same seed's formation as YAML
    // (a draw that is no valid case is skipped, not counted).
    if (const std::optional<bc_test::YamlCase> yc = Draw(yaml_gen, seed)) {
      ++cases;
      ++kinds["YAML: " + yc->kind];
      failures += Report(bc_test::YamlViolations(*yc), " (YAML)", seed, *yc);
    }
    // Issue 19: every eighth seed also the trajectory certificate's tube against
    // float paths from its box of starts (tests/support/trajectory_check.h).
    if (seed % 8 == 3) {
      if (const std::optional<bc_test::TrajectoryCase> tc = Draw(trajectory_gen, seed)) {
        ++cases;
        ++kinds[std::string("trajectory") + (tc->f.leader_follower() ? ", leaders" : "") +
                (tc->f.gains.T_bar ? ", (23)" : ", (3)")];
        failures += Report(bc_test::TrajectoryViolations(*tc), " (trajectory)", seed, *tc);
      }
    }
    if (elapsed() - last_report > 60) {
      last_report = elapsed();
      std::cerr << "soundness_sweep: " << cases << " cases, " << failures << " with violations, "
                << static_cast<long>(elapsed()) << " s\n";
    }
  }
  std::cout << "soundness_sweep: " << cases << " cases (" << discarded << " draws discarded as invalid files), "
            << failures << " with violations, in " << static_cast<long>(elapsed()) << " s, seeds up to " << seed - 1
            << "\n";
  for (const auto& [k, c] : kinds) std::cout << "  " << c << "  " << k << "\n";
  return failures ? 1 : 0;
}
