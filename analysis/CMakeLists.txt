# Simulation, empirical checks, baselines and campaigns (issue 4).
add_library(bc_analysis
  baselines.cc
  campaign.cc
  hardware_validation.cc
  hardware.cc
  integrate.cc
  judge.cc
  measure.cc
  pipeline.cc
  simulate.cc
  simulate_report.cc)
add_library(bearing_cert::analysis ALIAS bc_analysis)
target_compile_features(bc_analysis PUBLIC cxx_std_17)
target_link_libraries(bc_analysis
  PUBLIC bc_verify nlohmann_json::nlohmann_json NLopt::nlopt Threads::Threads
  PRIVATE bearing_cert_warnings)
