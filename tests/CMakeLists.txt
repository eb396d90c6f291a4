find_package(Catch2 2 REQUIRED)
find_package(rapidcheck REQUIRED)

# Catch's main lives in its own translation unit (compiled once).
add_library(bc_catch_main STATIC main.cc)
target_link_libraries(bc_catch_main PUBLIC Catch2::Catch2)

# Unit tests: tests/<folder>/*_test.cc mirror the sources.
file(GLOB BC_UNIT_TESTS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/lib/*_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/verify/*_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/analysis/*_test.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/reports/*_test.cc)
if(BC_UNIT_TESTS)
add_executable(bc_unit_tests ${BC_UNIT_TESTS})
target_link_libraries(bc_unit_tests PRIVATE bc_catch_main bc_reports ${GMPXX_LIBRARY} ${GMP_LIBRARY} bearing_cert_warnings)
if(TARGET bc_analysis)
  target_link_libraries(bc_unit_tests PRIVATE bc_analysis)
endif()
target_compile_definitions(bc_unit_tests PRIVATE BC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The ROS 2 parameters file is read back with yaml-cpp (tests/reports/hardware_render_test.cc).
find_package(yaml-cpp REQUIRED)
target_link_libraries(bc_unit_tests PRIVATE yaml-cpp)
add_test(NAME unit_tests COMMAND bc_unit_tests)
endif()

# Property tests (RapidCheck): heavy templates, few translation units.
file(GLOB BC_PROPERTY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/properties/*_test.cc)
if(BC_PROPERTY_TESTS)
  add_executable(bc_property_tests ${BC_PROPERTY_TESTS})
  target_link_libraries(bc_property_tests PRIVATE bc_catch_main rapidcheck rapidcheck_catch bc_reports
    ${GMPXX_LIBRARY} ${GMP_LIBRARY} bearing_cert_warnings)
  if(TARGET bc_analysis)
    target_link_libraries(bc_property_tests PRIVATE bc_analysis)
  endif()
  target_compile_definitions(bc_property_tests PRIVATE BC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME property_tests COMMAND bc_property_tests)
endif()

# The long soundness sweep (issue 9): the property test's checker for as many
# minutes as asked (`soundness_sweep 60`); a short smoke run in CI.
add_executable(soundness_sweep soundness_sweep.cc)
target_link_libraries(soundness_sweep PRIVATE rapidcheck bc_reports ${GMPXX_LIBRARY} ${GMP_LIBRARY} bearing_cert_warnings)
add_test(NAME soundness_sweep_smoke COMMAND soundness_sweep 0.1)

# CLI tests: the bundled examples and the bad-input catalogue.
add_executable(bc_cli_tests cli/cli_test.cc)
target_link_libraries(bc_cli_tests PRIVATE bc_catch_main nlohmann_json::nlohmann_json bearing_cert_warnings)
target_compile_definitions(bc_cli_tests PRIVATE BC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BEARING_CERT_BIN="$<TARGET_FILE:bearing-cert>")
add_dependencies(bc_cli_tests bearing-cert)
add_test(NAME cli_tests COMMAND bc_cli_tests)
add_executable(bc_cli_soundness_tests cli/soundness_cli_test.cc)
target_link_libraries(bc_cli_soundness_tests PRIVATE bc_catch_main nlohmann_json::nlohmann_json bearing_cert_warnings)
target_compile_definitions(bc_cli_soundness_tests PRIVATE BC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BEARING_CERT_BIN="$<TARGET_FILE:bearing-cert>")
add_dependencies(bc_cli_soundness_tests bearing-cert)
add_test(NAME cli_soundness_tests COMMAND bc_cli_soundness_tests)
add_test(NAME bad_input_catalogue COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/run_catalogue.sh
  $<TARGET_FILE:bearing-cert> ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs)

# The output contract (docs/schema/): every subcommand's --json object, on the
# bundled examples and the hostile formations, validates against its schema;
# two `report` runs write byte-identical certificate.json (python3-jsonschema).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE python3)
endif()
add_test(NAME schema_contract COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/schema/validate.py
  $<TARGET_FILE:bearing-cert> ${PROJECT_SOURCE_DIR}/docs/schema ${PROJECT_SOURCE_DIR}/examples
  ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/hostile)
set_tests_properties(schema_contract PROPERTIES TIMEOUT 900)

# The trajectory certificate (`prove --json`) against a 60-digit Gragg–Bulirsch–Stoer
# integration with the textbook feedback (python3-mpmath): every tube row's bands
# contain the reference on six_robots, the cube and three random formations.
add_test(NAME trajectory_reference COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/trajectory_reference.py
  $<TARGET_FILE:bearing-cert> ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(trajectory_reference PROPERTIES TIMEOUT 120)

# The exported package works for a downstream project.
set(BC_CONSUMER_FLAGS "")
if(BEARING_CERT_SANITIZE)
  set(BC_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
# The installed CLI: bin/bearing-cert, its man page, its bash completion.
add_test(NAME install_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/install_cli.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR}/examples)
add_test(NAME package_find_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh ${PROJECT_BINARY_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/package "${BC_CONSUMER_FLAGS}")
# README command 1 (scripts/run.sh) on this build after its man page is removed,
# as on a fresh machine where run.sh builds the CLI alone; not under the
# sanitizers (no Python module there). It, install_cli and package_find_package install apps/bearing-cert.1.
if(NOT BEARING_CERT_SANITIZE)
  add_test(NAME run_sh_installs_man COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run_sh.sh ${PROJECT_SOURCE_DIR}
    ${PROJECT_BINARY_DIR})
  set_tests_properties(run_sh_installs_man install_cli package_find_package PROPERTIES RESOURCE_LOCK bc_man_page)
endif()

# Every bundled formation's report renders in headless Chromium without missing images.
add_test(NAME report_render_chromium COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reports/render_in_chromium.sh
  $<TARGET_FILE:bearing-cert> ${PROJECT_SOURCE_DIR}/examples)
set_tests_properties(report_render_chromium PROPERTIES TIMEOUT 180)

# The Python module (apps/python): pytest on the bundled examples; each
# result's to_dict() against the CLI's --json, each InputError against its message;
# and a few seconds of seeded hostile arguments (test_hostile_inputs.py;
# BC_PY_SWEEP_SECONDS=N in the environment sweeps for N seconds).
if(TARGET bc_python)
  get_target_property(BC_PYTHONPATH bc_python BC_PYTHONPATH)
  add_test(NAME python_module COMMAND ${BC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${BC_PYTHONPATH};PYTHONDONTWRITEBYTECODE=1;BEARING_CERT_BIN=$<TARGET_FILE:bearing-cert>")
endif()

# Campaigns across MPI processes (apps/mpi_campaign.h): the same bytes, text
# and --json, for mpirun -np 1, 2, 4 and threads only; bad input exits 2 once.
# Only when the CLI was built with MPI, never under the sanitizers (OpenMPI
# trips LeakSanitizer; BEARING_CERT_MPI is off there by default).
get_target_property(BC_MPIEXEC bearing-cert BC_MPIEXEC)
if(BC_MPIEXEC AND NOT BEARING_CERT_SANITIZE)
  add_test(NAME mpi_campaign_ranks COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/campaign_ranks.sh
    $<TARGET_FILE:bearing-cert> ${BC_MPIEXEC} ${PROJECT_SOURCE_DIR}/examples/cube.json)
  set_tests_properties(mpi_campaign_ranks PROPERTIES TIMEOUT 300)
endif()
