# A downstream project: finds the installed bearing-cert package and uses it.
cmake_minimum_required(VERSION 3.16)
project(bearing_cert_consumer LANGUAGES CXX)
find_package(bearing_cert REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE bearing_cert::verify)
