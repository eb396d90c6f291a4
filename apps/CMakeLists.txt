find_package(CLI11 REQUIRED)
add_executable(bearing-cert bearing_cert.cc analysis_commands.cc report_commands.cc)
target_link_libraries(bearing-cert PRIVATE bc_reports CLI11::CLI11 bearing_cert_warnings)
target_compile_definitions(bearing-cert PRIVATE BEARING_CERT_VERSION="${PROJECT_VERSION}")
