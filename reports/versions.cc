#include "reports/versions.h"

#include <gmp.h>

#include <boost/version.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>
#include <Spectra/Util/Version.h>

#include "cholmod.h"

#ifndef BC_VERSION
#define BC_VERSION "unknown"
#endif

namespace bearing_cert {
namespace {

std::string Dotted(int a, int b, int c) {
  return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
}

}  // namespace

std::string ToolVersion() { return BC_VERSION; }

std::vector<std::pair<std::string, std::string>> LibraryVersions() {
  int nl_major = 0, nl_minor = 0, nl_bugfix = 0;
  nlopt::version(nl_major, nl_minor, nl_bugfix);
  return {
      {"Eigen", Dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
      {"Spectra", Dotted(SPECTRA_MAJOR_VERSION, SPECTRA_MINOR_VERSION, SPECTRA_PATCH_VERSION)},
      {"Boost (Interval, Odeint, Multiprecision)",
       Dotted(BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000, BOOST_VERSION % 100)},
      {"GMP", Dotted(__GNU_MP_VERSION, __GNU_MP_VERSION_MINOR, __GNU_MP_VERSION_PATCHLEVEL) + " (headers; run time " +
                  gmp_version + ")"},
      {"CHOLMOD (SuiteSparse)", Dotted(CHOLMOD_MAIN_VERSION, CHOLMOD_SUB_VERSION, CHOLMOD_SUBSUB_VERSION)},
      {"NLopt", Dotted(nl_major, nl_minor, nl_bugfix) + " (run time)"},
      {"nlohmann/json", Dotted(NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
      {"compiler", std::string(
#if defined(__clang__)
                       "clang "
#elif defined(__GNUC__)
                       "GCC "
#endif
                       ) +
                       __VERSION__},
  };
}

}  // namespace bearing_cert
