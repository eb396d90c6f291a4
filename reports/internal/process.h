// Running an external program (gnuplot) without a shell.
#pragma once

#include <string>
#include <vector>

namespace bearing_cert::internal {

/// The outcome of a child process.
struct ProcessResult {
  bool started = false;   ///< false: the program could not be executed (see output)
  int exit_code = -1;     ///< exit status, or 128 + signal number
  std::string output;     ///< stdout and stderr, interleaved
};

/// Full path of `program` (a path containing '/' is taken as is) when it is an
/// executable regular file, searching $PATH otherwise; empty when not found.
std::string FindExecutable(const std::string& program);

/// Runs argv[0] (a path) with `argv` in directory `cwd` (empty: the current
/// one), stdin from /dev/null, capturing stdout and stderr. Waits for it.
ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& cwd = "");

}  // namespace bearing_cert::internal
