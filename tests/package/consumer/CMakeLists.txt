# A tiny outside project built against an installed VTRecon (tests/package/test_install.cmake).
cmake_minimum_required(VERSION 3.25)
project(vtrecon_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(VTRecon 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE VTRecon::cavity VTRecon::mesh)
