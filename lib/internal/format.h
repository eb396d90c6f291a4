// Number formatting for messages: the exact value, as lib/format.h spells it.
#pragma once

#include <string>

#include "lib/format.h"

namespace bearing_cert::internal {

/// Shortest round-trip decimal of a value an error message echoes (NaN as
/// "NaN": the value the user gave).
inline std::string Num(double x) { return FormatNumber(x, 0, NaNAs::kInputValue); }

}  // namespace bearing_cert::internal
