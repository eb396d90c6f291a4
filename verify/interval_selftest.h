// A run-time proof that the interval arithmetic rounds outward under the
// flags this binary was compiled with.
#pragma once

#include <string>

namespace bearing_cert {

/// Result of IntervalSelfTest.
struct IntervalSelfTestResult {
  bool ok = false;
  long long checks = 0;  ///< operations compared against exact rationals
  long long failures = 0;
  std::string message;  ///< the first failure, if any
};

/// Evaluates +, −, ×, ÷ and sqrt on `samples` pseudo-random operand pairs
/// (wide exponent range, seeded) and checks with GMP rationals that every
/// exact result lies in its enclosure. Certificates are only issued when it
/// passes. Cheap (a few ms for the default size).
IntervalSelfTestResult IntervalSelfTest(int samples = 2000, unsigned seed = 12345);

/// Cached result of the default self-test (run once per process).
const IntervalSelfTestResult& IntervalSelfTestOnce();

}  // namespace bearing_cert
