// Running an external program (gnuplot) without a shell, through posix_spawnp.
#pragma once

#include <string>
#include <vector>

namespace bearing_cert::internal {

/// The outcome of a child process.
struct ProcessResult {
  bool started = false;  ///< false: the program could not be executed (see output)
  int exit_code = -1;    ///< exit status, or 128 + signal number
  std::string output;    ///< stdout and stderr, interleaved
};

/// Full path of `program` (a path containing '/' is taken as is) when it is an
/// executable regular file, searching $PATH otherwise (as posix_spawnp would);
/// empty when not found. For naming the tool, and failing, before any work.
std::string FindExecutable(const std::string& program);

/// Runs argv[0] (a path, or a name posix_spawnp looks up on $PATH) with `argv`
/// in directory `cwd` (empty: the current one), stdin from /dev/null,
/// capturing stdout and stderr (the first MiB). Waits for it. `started` is
/// false, and `output` says why, when the program could not be spawned (not
/// found, not executable, `cwd` not enterable); otherwise exit_code is the
/// child's, whatever it is.
ProcessResult RunProcess(const std::vector<std::string>& argv, const std::string& cwd = "");

}  // namespace bearing_cert::internal
