add_library(bc_reports render.cc)
add_library(bearing_cert::reports ALIAS bc_reports)
target_link_libraries(bc_reports PUBLIC bc_verify nlohmann_json::nlohmann_json PRIVATE bearing_cert_warnings)
