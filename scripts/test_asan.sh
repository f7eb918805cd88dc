#!/usr/bin/env bash
# Test executables under AddressSanitizer + UndefinedBehaviorSanitizer (docs/robustness.md), in build-asan/:
# -O1, our asserts and Eigen's bounds checks on, CGAL's internal checks off (CGAL_NDEBUG: they make Mesh_3
# quadratic), no benchmarks. Every report aborts its test (-fno-sanitize-recover, halt_on_error). The only
# suppressions are in tests/sanitizers/ (third-party code, each with its reason).
#
# VTRECON_ASAN_TESTS picks the test executables (default below: the readers, the mesh module and the fuzz
# regressions -- what fits CI's time); "all" builds and runs the whole suite, tool included. The Python package is
# not built here: an ASan-built extension cannot be loaded by the system's (uninstrumented) interpreter; its pytest
# files run in the main build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
jobs="${VTRECON_JOBS:-2}"
tests="${VTRECON_ASAN_TESTS:-test_fuzz_regressions test_geom test_mesh}"
if [ "$tests" = "all" ]; then depend=ON; targets=(all); else depend=OFF; read -r -a targets <<< "$tests"; fi
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Asan -DVTRECON_SANITIZE=address,undefined \
  -DCMAKE_CXX_FLAGS_ASAN="-O1 -DCGAL_NDEBUG" -DVTRECON_BUILD_BENCH=OFF -DVTRECON_BUILD_PYTHON=OFF \
  -DVTRECON_TESTS_DEPEND_ON_TOOL=$depend \
  > build-asan.configure.log 2>&1 || { cat build-asan.configure.log; exit 1; }
cmake --build build-asan -j "$jobs" --target "${targets[@]}"
supp="$PWD/tests/sanitizers"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:suppressions=$supp/asan.supp"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
# Test executables not built here are listed by ctest as <target>_NOT_BUILT: left out; so is the install test,
# which needs every target (it runs in the main build).
echo "ASan+UBSan suite: ${targets[*]}"
if [ "$tests" = "all" ]; then exclude='_NOT_BUILT$'; else exclude='_NOT_BUILT$|^package_install$'; fi
ctest --test-dir build-asan --output-on-failure -j "$jobs" -E "$exclude"
