# Benchmarks: Google Benchmark programs (medians over repetitions). Timing
# targets live here, never in tests. Each bench_*.cc is its own program.
find_package(benchmark REQUIRED)
file(GLOB BC_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(src ${BC_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE bc_reports benchmark::benchmark ${GMPXX_LIBRARY} ${GMP_LIBRARY}
    bearing_cert_warnings)
  if(TARGET bc_analysis)
    target_link_libraries(${name} PRIVATE bc_analysis)
  endif()
  target_compile_definitions(${name} PRIVATE BC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# bench_scale runs the real CLI: its path, and the CHOLMOD it factorises with.
if(TARGET bench_scale AND TARGET bearing-cert)
  target_compile_definitions(bench_scale PRIVATE BC_CLI="$<TARGET_FILE:bearing-cert>")
  add_dependencies(bench_scale bearing-cert)
endif()
if(TARGET bench_scale)
  target_link_libraries(bench_scale PRIVATE ${CHOLMOD_LIBRARY} ${BC_OPENBLAS_LIBRARY})
endif()
