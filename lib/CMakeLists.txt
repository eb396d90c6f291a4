# SHA-256 of the inputs through nettle (lib/sha256.h).
find_path(NETTLE_INCLUDE_DIR nettle/sha2.h REQUIRED)
find_library(NETTLE_LIBRARY nettle REQUIRED)
# YAML formation files (lib/internal/yaml_to_json.cc, Debian's libyaml-cpp-dev);
# the exported package finds it again (cmake/bearing_certConfig.cmake.in).
find_package(yaml-cpp REQUIRED)
add_library(bc_lib
  bearing_laplacian.cc
  control_law.cc
  design.cc
  formation.cc
  format.cc
  formation_io.cc
  internal/strict_json.cc
  internal/yaml_to_json.cc
  robot_profile.cc
  geometry.cc
  problem.cc
  safe_output.cc
  sha256.cc
  spectrum.cc)
add_library(bearing_cert::lib ALIAS bc_lib)
target_include_directories(bc_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/bearing_cert> ${CHOLMOD_INCLUDE_DIR})
set_target_properties(bc_lib PROPERTIES EXPORT_NAME lib)
target_compile_features(bc_lib PUBLIC cxx_std_17)
# lib/ templates (bearing_laplacian.h, conditions.h) are instantiated on
# Interval, and bc_lib's include directory exposes verify/interval.h too.
target_compile_options(bc_lib PUBLIC ${BC_FP_SOUNDNESS_FLAGS})
target_link_libraries(bc_lib
  PUBLIC Eigen3::Eigen Spectra::Spectra
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp ${NETTLE_LIBRARY} ${GMPXX_LIBRARY} ${GMP_LIBRARY} ${CHOLMOD_LIBRARY} ${BC_OPENBLAS_LIBRARY} bearing_cert_warnings)
