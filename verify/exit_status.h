// The exit status of a certifying subcommand from its overall verdict: 0
// verified, 1 refuted, 3 inconclusive (2 is bad input, 4 an internal error).
#pragma once

#include "lib/verdict.h"

namespace bearing_cert {

inline int ExitStatusOf(Verdict v) {
  switch (v) {
    case Verdict::kVerified: return 0;
    case Verdict::kRefuted: return 1;
    case Verdict::kInconclusive: return 3;
  }
  return 3;
}

}  // namespace bearing_cert
