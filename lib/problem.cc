#include "lib/problem.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lib/errors.h"

namespace bearing_cert {

namespace {

// "a, b and c".
std::string JoinAnd(const std::vector<std::string>& items) {
  std::string s;
  for (size_t k = 0; k < items.size(); ++k) s += (k == 0 ? "" : k + 1 == items.size() ? " and " : ", ") + items[k];
  return s;
}

// Everything a control stage needs that neither the file nor the command line
// gives, in one message when it is more than one thing (issue 13: not one
// missing gain per run). One thing alone keeps its own message (ResolveGains,
// RequireGamma, RequireInitial).
void RequireAllAtOnce(const Formation& f, bool initial) {
  std::vector<std::string> missing, flags;
  auto gain = [&](const std::optional<double>& v, const char* name) {
    if (v) return;
    missing.push_back(std::string("gains.") + name);
    flags.push_back(std::string("--") + name);
  };
  gain(f.gains.a, "a");
  gain(f.gains.b, "b");
  gain(f.gains.h, "h");
  gain(f.gains.T, "T");
  if (!f.gamma) {
    missing.push_back("gamma");
    flags.push_back("--gamma");
  }
  if (initial && !f.initial) missing.push_back("initial");
  if (missing.size() < 2) return;
  std::string msg = JoinAnd(missing) + " are missing: give them in the file";
  if (!flags.empty()) {
    msg += " or with";
    for (const std::string& flag : flags) msg += " " + flag;
  }
  if (initial && !f.initial) msg += " (initial, the start p(t0) as n rows of d numbers, only in the file)";
  throw InputError(msg);
}

}  // namespace

Problem ResolveProblem(Source source, const Overrides& overrides, Needs needs) {
  Problem p;
  ApplyOverrides(overrides, &source.formation);
  p.source = std::move(source);
  p.needs = needs;
  if (needs == Needs::kControl || needs == Needs::kGains) {
    const Formation& f = p.formation();
    RequireAllAtOnce(f, needs == Needs::kControl);
    p.gains = ResolveGains(f);
    p.gamma = RequireGamma(f);
    if (needs == Needs::kControl) p.initial = RequireInitial(f);
  }
  return p;
}

}  // namespace bearing_cert
