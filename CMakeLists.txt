cmake_minimum_required(VERSION 3.25)
project(VTRecon VERSION 0.1.0 LANGUAGES CXX)

# Vocal-tract reconstruction library and tool. GPL-3.0-or-later (CGAL 2D booleans and Mesh_3 are GPL).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VTRECON_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VTRECON_BUILD_BENCH "Build the Google Benchmark suites" ON)
option(VTRECON_BUILD_PYTHON "Build the Python package (python/), when pybind11 and Python 3 headers are found" ON)
# Sanitizer builds (docs/robustness.md): "address,undefined" (scripts/test.sh runs the whole suite so, in
# build-asan/) or "thread" (scripts/tsan.sh). Applied to every target of ours; third-party libraries stay as
# Debian built them. -fno-sanitize-recover: the first report aborts the test, so CI cannot pass over one.
set(VTRECON_SANITIZE "" CACHE STRING "Sanitizers for every target: empty, address,undefined or thread")
# libFuzzer harnesses (tests/fuzz, clang only, scripts/fuzz.sh); implies address,undefined instrumentation.
option(VTRECON_BUILD_FUZZERS "Build the libFuzzer harnesses in tests/fuzz (clang)" OFF)
if(VTRECON_BUILD_FUZZERS)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=address,undefined)
elseif(VTRECON_SANITIZE)
  add_compile_options(-fsanitize=${VTRECON_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${VTRECON_SANITIZE})
endif()

# A compiler cache shares objects between build trees (developers keep several); CI has none and is unaffected.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Third-party data beside the checkout (../shared); tests skip when it is absent.
get_filename_component(VTRECON_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(PNG REQUIRED)
find_package(OpenSSL REQUIRED)  # libcrypto: SHA-256 of outputs in resume manifests

# Warnings for our own code only.
function(vtrecon_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
endfunction()

# Module DAG: geom <- mesh <- cavity <- {acoustics, biomech, viewer_offscreen} <- tool
# Before any folder that adds tests (python/ adds its pytest files to ctest).
if(VTRECON_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(geom)
add_subdirectory(mesh)
add_subdirectory(cavity)
add_subdirectory(acoustics)
add_subdirectory(biomech)
add_subdirectory(viewer_offscreen)
add_subdirectory(tool)

# Install rules and the CMake package VTRecon (cmake/VTReconInstall.cmake, docs/cmake_package.md). The package's
# config looks up the libraries' private dependencies: the pkg-config ones as NAME=module.
set(VTRECON_PKG_CONFIG_MODULES "OSMESA=osmesa;CAIRO=cairo;SNDFILE=sndfile;FFTW3=fftw3")
include(cmake/VTReconInstall.cmake)

# Python package (docs/python.md): on by default, built only when pybind11 and the Python headers are found.
# Debian's python3-numpy/-meshio/-distributed/-vtk9 install for /usr/bin/python3, so that interpreter is the default
# even when another python3 (pyenv) comes first in PATH; -DPython_EXECUTABLE=... (or Python3_EXECUTABLE) overrides.
if(VTRECON_BUILD_PYTHON)
  if(DEFINED Python3_EXECUTABLE AND NOT DEFINED Python_EXECUTABLE)
    set(Python_EXECUTABLE ${Python3_EXECUTABLE})
  elseif(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(Python_FOUND AND pybind11_FOUND)
    message(STATUS "Python package: ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")
    add_subdirectory(python)
  else()
    message(STATUS "Python package skipped: needs pybind11-dev and python3-dev (scripts/install_deps.sh)")
  endif()
endif()

if(VTRECON_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(VTRECON_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(VTRECON_BUILD_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
