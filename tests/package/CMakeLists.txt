# A downstream project: finds the installed bearing-cert package and uses it.
# It sets no floating-point flags of its own (run.sh builds it in Release with
# the default flags): honest rounding must come from the exported targets.
cmake_minimum_required(VERSION 3.16)
project(bearing_cert_consumer LANGUAGES CXX)
find_package(bearing_cert REQUIRED)
# GMP rationals check the enclosures exactly (the consumer's own dependency).
find_path(GMPXX_INCLUDE_DIR gmpxx.h REQUIRED)
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
add_executable(consumer main.cc)
target_include_directories(consumer PRIVATE ${GMPXX_INCLUDE_DIR})
target_link_libraries(consumer PRIVATE bearing_cert::verify ${GMPXX_LIBRARY} ${GMP_LIBRARY})
