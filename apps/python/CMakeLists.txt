# The Python module bearing_cert (issue 13): a compiled core (_core, pybind11,
# core.cc) and a pure-Python layer (bearing_cert/*.py), assembled in
# ${CMAKE_CURRENT_BINARY_DIR}/bearing_cert so that PYTHONPATH=<build>/apps/python
# imports it from the build tree; `cmake --install` puts the same package in
# BC_PYTHON_INSTALL_DIR (the interpreter's site-packages under the prefix).

# The interpreter: BC_PYTHON_EXECUTABLE when given, else the first python3 on
# PATH, then /usr/bin/python3, that imports numpy (the Python layer's one
# dependency; an interpreter earlier on PATH may lack Debian's python3-numpy).
if(NOT BC_PYTHON_EXECUTABLE)
  string(REPLACE ":" ";" _bc_path "$ENV{PATH}")
  set(_bc_candidates "")
  foreach(_dir IN LISTS _bc_path)
    if(_dir AND EXISTS "${_dir}/python3")
      list(APPEND _bc_candidates "${_dir}/python3")
    endif()
  endforeach()
  list(APPEND _bc_candidates /usr/bin/python3)
  foreach(_py IN LISTS _bc_candidates)
    execute_process(COMMAND "${_py}" -c "import numpy" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(BC_PYTHON_EXECUTABLE "${_py}" CACHE FILEPATH "The Python interpreter the bearing_cert module is built for")
      break()
    endif()
  endforeach()
endif()
if(NOT BC_PYTHON_EXECUTABLE)
  message(STATUS "bearing_cert Python module: skipped (no python3 imports numpy: install python3-numpy)")
  return()
endif()
set(Python3_EXECUTABLE "${BC_PYTHON_EXECUTABLE}")
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_Development.Module_FOUND)
  message(STATUS "bearing_cert Python module: skipped (no Python headers for ${BC_PYTHON_EXECUTABLE}: install python3-dev)")
  return()
endif()
message(STATUS "bearing_cert Python module: for ${BC_PYTHON_EXECUTABLE} (Python ${Python3_VERSION})")

set(BC_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/bearing_cert)
add_library(bc_python MODULE core.cc)
target_link_libraries(bc_python PRIVATE pybind11::headers Python3::Module bc_commands bc_reports bc_analysis
  nlohmann_json::nlohmann_json bearing_cert_warnings)
set_target_properties(bc_python PROPERTIES
  OUTPUT_NAME _core PREFIX "" SUFFIX ".${Python3_SOABI}${CMAKE_SHARED_MODULE_SUFFIX}"
  LIBRARY_OUTPUT_DIRECTORY ${BC_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Only PyInit__core is exported: the static libraries' symbols stay inside.
target_link_options(bc_python PRIVATE LINKER:--exclude-libs,ALL)

# The pure-Python layer, copied beside the extension.
set(BC_PYTHON_SOURCES __init__.py _convert.py _results.py)
set(_bc_copied "")
foreach(_f IN LISTS BC_PYTHON_SOURCES)
  add_custom_command(OUTPUT ${BC_PYTHON_PACKAGE_DIR}/${_f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/bearing_cert/${_f} ${BC_PYTHON_PACKAGE_DIR}/${_f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bearing_cert/${_f})
  list(APPEND _bc_copied ${BC_PYTHON_PACKAGE_DIR}/${_f})
endforeach()
add_custom_target(bc_python_files DEPENDS ${_bc_copied})
add_dependencies(bc_python bc_python_files)
# Where `import bearing_cert` finds the build tree's package (tests/CMakeLists.txt).
set_target_properties(bc_python PROPERTIES BC_PYTHONPATH ${CMAKE_CURRENT_BINARY_DIR})

# Installed into the interpreter's site-packages under the prefix: on Debian
# lib/python3.X/dist-packages, which /usr/bin/python3 has on sys.path for the
# prefix /usr/local. OPTIONAL: a build of other targets alone (scripts/run.sh
# builds only bearing-cert) still installs.
get_filename_component(_bc_site "${Python3_SITEARCH}" NAME)
set(BC_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_bc_site}"
  CACHE STRING "Where cmake --install puts the bearing_cert package (relative to the prefix, or absolute)")
install(TARGETS bc_python LIBRARY DESTINATION ${BC_PYTHON_INSTALL_DIR}/bearing_cert OPTIONAL)
install(FILES ${_bc_copied} DESTINATION ${BC_PYTHON_INSTALL_DIR}/bearing_cert OPTIONAL)
