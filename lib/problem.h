// A problem as every stage sees it: the input's identity, the formation with
// the command line's overrides applied, and — for the stages that run the
// control law — gains, γ and p0 resolved once, so nothing past this point
// handles a missing value.
#pragma once

#include <string>

#include "lib/formation.h"
#include "lib/formation_io.h"

namespace bearing_cert {

/// What a subcommand needs from its input.
enum class Needs {
  kTarget,   ///< p* and the edges (check)
  kControl,  ///< also gains, γ and p0 (design, certify, simulate, report, ...)
  kGains,    ///< gains and γ, not p0 (campaign, which draws its own starts)
};

struct Problem {
  Source source;  ///< path and SHA-256 of the bytes read; formation with overrides applied
  Needs needs = Needs::kTarget;
  /// Resolved when needs == kControl (ResolveProblem threw otherwise).
  Gains gains;
  double gamma = 0;
  VecX initial;

  const Formation& formation() const { return source.formation; }
};

/// Applies the overrides and resolves what `needs` asks for, in one place.
/// @throws InputError naming the missing or invalid key and the flag that
///   gives it (e.g. "gains.b is missing: give it in the file's "gains" object
///   or with --b").
Problem ResolveProblem(Source source, const Overrides& overrides, Needs needs);

}  // namespace bearing_cert
