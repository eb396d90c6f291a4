// Exceptions for bad input: every message names the field, the value and the rule.
#pragma once

#include <stdexcept>
#include <string>

namespace bearing_cert {

/// Thrown for a bad input file, a bad override or a bad argument. The CLI maps
/// it to exit status 2. Numerical outcomes are never thrown: they are returned
/// in a Result.
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace bearing_cert
