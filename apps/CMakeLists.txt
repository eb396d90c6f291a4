find_package(CLI11 REQUIRED)
# One library entry per subcommand (apps/entries/entries.h): options in, the
# --json object, text and exit status out. The CLI and the Python module both
# call it; it sits above reports/ (it renders) and below the two front ends.
add_library(bc_commands STATIC entries/entries.cc)
target_link_libraries(bc_commands PUBLIC bc_reports bc_analysis nlohmann_json::nlohmann_json
  PRIVATE bearing_cert_warnings)
target_include_directories(bc_commands PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(bearing-cert bearing_cert.cc analysis_commands.cc hardware_command.cc mpi_campaign.cc progress.cc
  prove_command.cc report_commands.cc)
target_link_libraries(bearing-cert PRIVATE bc_commands bc_reports CLI11::CLI11 bearing_cert_warnings)
target_compile_definitions(bearing-cert PRIVATE BEARING_CERT_VERSION="${PROJECT_VERSION}")
target_link_libraries(bearing-cert PRIVATE bc_analysis)

# Campaigns across processes, `mpirun -np K bearing-cert campaign ...`
# (apps/mpi_campaign.h): MPI (Debian's libopenmpi-dev) is optional, found
# automatically, and linked into the CLI only, never into the libraries (the
# Python module links bc_analysis). Off by default under the sanitizers
# (OpenMPI trips LeakSanitizer). Without it the same command uses all local cores.
if(BEARING_CERT_SANITIZE)
  set(BC_MPI_DEFAULT OFF)
else()
  set(BC_MPI_DEFAULT ON)
endif()
option(BEARING_CERT_MPI "Campaigns across processes with MPI, when it is found" ${BC_MPI_DEFAULT})
if(BEARING_CERT_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(BEARING_CERT_MPI AND MPI_CXX_FOUND)
  message(STATUS "bearing-cert campaign: MPI found (${MPIEXEC_EXECUTABLE})")
  target_link_libraries(bearing-cert PRIVATE MPI::MPI_CXX)
  # The C API only: no deprecated C++ bindings.
  target_compile_definitions(bearing-cert PRIVATE BEARING_CERT_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  set_target_properties(bearing-cert PROPERTIES BC_MPIEXEC "${MPIEXEC_EXECUTABLE}")
else()
  message(STATUS "bearing-cert campaign: without MPI (all local cores)")
endif()

# The installed CLI: the binary, its man page (from the --help texts, help2man)
# and a bash completion.
install(TARGETS bearing-cert RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES completion/bearing-cert.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  RENAME bearing-cert)
find_program(BC_HELP2MAN help2man)
if(BC_HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/bearing-cert.1
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/manpage.sh $<TARGET_FILE:bearing-cert> ${CMAKE_CURRENT_BINARY_DIR}/bearing-cert.1
    DEPENDS bearing-cert ${PROJECT_SOURCE_DIR}/scripts/manpage.sh
    COMMENT "man page bearing-cert(1) from the --help texts")
  add_custom_target(bearing-cert-man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/bearing-cert.1)
  # Not OPTIONAL: installing a build whose man page was not made fails loudly
  # (scripts/run.sh builds the target bearing-cert-man for that reason).
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bearing-cert.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man not found: no man page (apt-get install help2man, then configure again)")
  add_custom_target(bearing-cert-man COMMAND ${CMAKE_COMMAND} -E echo
    "bearing-cert-man: help2man was not found when this build was configured: apt-get install help2man, then configure again"
    COMMAND ${CMAKE_COMMAND} -E false)
endif()

# The optional Python module bearing_cert (apps/python; pybind11 from Debian),
# not under the sanitizers. apps/python finds the interpreter itself.
set(PYBIND11_NOPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND NOT BEARING_CERT_SANITIZE)
  add_subdirectory(python)
endif()
