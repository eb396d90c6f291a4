// Versions of bearing-cert and of the libraries it was built with, for the
// "how to reproduce" section of a report.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace bearing_cert {

/// The bearing-cert version (the CMake project version).
std::string ToolVersion();

/// (library, version) pairs: compile-time versions of the headers used, the
/// run-time version where the library reports one, and the compiler.
std::vector<std::pair<std::string, std::string>> LibraryVersions();

}  // namespace bearing_cert
