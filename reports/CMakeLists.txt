# Rendering: JSON/text of the stages, certification reports (Markdown, HTML,
# figures through gnuplot) and the reproduction of the paper's examples.
add_library(bc_reports
  render.cc
  animation.cc
  hardware_render.cc
  document.cc
  export.cc
  figures.cc
  gnuplot.cc
  internal/process.cc
  report.cc
  reproduce.cc
  trajectory_render.cc
  versions.cc)
add_library(bearing_cert::reports ALIAS bc_reports)
target_link_libraries(bc_reports PUBLIC bc_verify bc_analysis nlohmann_json::nlohmann_json
  PRIVATE ${GMP_LIBRARY} bearing_cert_warnings)
# The version printed in reports, and the bundled examples `reproduce` uses by default.
target_compile_definitions(bc_reports PRIVATE BC_VERSION="${PROJECT_VERSION}"
  BC_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
# The ROS 2 parameters file of `hardware --out` (Debian's libyaml-cpp-dev).
find_package(yaml-cpp REQUIRED)
target_link_libraries(bc_reports PRIVATE yaml-cpp)
# Matrices out (`check --export`, `simulate --export`): MATLAB MAT 5 files
# through Debian's libmatio-dev. Linked by path, so the exported static
# bearing_cert::reports carries the link and its config needs no find_dependency.
find_path(MATIO_INCLUDE_DIR matio.h REQUIRED)
find_library(MATIO_LIBRARY matio REQUIRED)
target_include_directories(bc_reports PRIVATE ${MATIO_INCLUDE_DIR})
target_link_libraries(bc_reports PRIVATE ${MATIO_LIBRARY})
