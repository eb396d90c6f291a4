// The toolkit's one number formatter for text (messages, reports, figures,
// CSV), through std::to_chars: C-locale, printf-%g style, no allocation of a
// stream. Every other formatter is a thin wrapper choosing the digits.
#pragma once

#include <string>

namespace bearing_cert {

/// Non-finite values are spelled one way everywhere:
///   +inf -> "inf", -inf -> "-inf";
///   NaN  -> "n/a" when it is an undefined quantity in an output (the toolkit
///           never prints "nan": reports, evidence, tables), and "NaN" only
///           when an error message echoes a value the user gave (NaNAs::kInputValue),
///           as the user would have written it.
/// A CSV field prints an undefined value as an empty field instead
/// (analysis/simulate_report.cc).
enum class NaNAs { kUndefined, kInputValue };
inline constexpr const char* kUndefinedNumber = "n/a";

/// x in printf's %g style ("0.25", "1e-07", "1.5e+20"):
///   significant_digits > 0: that many significant digits (at most 40), trailing
///     zeros dropped, as printf("%.*g");
///   significant_digits == 0: the shortest such decimal that reads back as
///     exactly x, with at least six digits of precision (so 100000 prints as
///     "100000", not "1e+05").
std::string FormatNumber(double x, int significant_digits = 6, NaNAs nan = NaNAs::kUndefined);

}  // namespace bearing_cert
