#include "lib/problem.h"

#include <utility>

namespace bearing_cert {

Problem ResolveProblem(Source source, const Overrides& overrides, Needs needs) {
  Problem p;
  ApplyOverrides(overrides, &source.formation);
  p.source = std::move(source);
  p.needs = needs;
  if (needs == Needs::kControl) {
    const Formation& f = p.formation();
    p.gains = ResolveGains(f);
    p.gamma = RequireGamma(f);
    p.initial = RequireInitial(f);
  }
  return p;
}

}  // namespace bearing_cert
