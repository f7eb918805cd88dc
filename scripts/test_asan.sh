#!/usr/bin/env bash
# The whole ctest suite under AddressSanitizer + UndefinedBehaviorSanitizer (docs/robustness.md).
# Separate tree build-asan/: -O1 (a third of the compile time of -O2 and fast enough to run the suite), our own
# asserts and Eigen's bounds checks on, CGAL's internal checks off (CGAL_NDEBUG: they turn Mesh_3 quadratic),
# no benchmarks. Every sanitizer report aborts its test (-fno-sanitize-recover). The only suppressions are in
# tests/sanitizers/ (third-party code, each justified there).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
jobs="${VTRECON_JOBS:-2}"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Asan -DVTRECON_SANITIZE=address,undefined \
  -DCMAKE_CXX_FLAGS_ASAN="-O1 -DCGAL_NDEBUG" -DVTRECON_BUILD_BENCH=OFF > build-asan.configure.log 2>&1 \
  || { cat build-asan.configure.log; exit 1; }
cmake --build build-asan -j "$jobs"
supp="$PWD/tests/sanitizers"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0:suppressions=$supp/asan.supp"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
ctest --test-dir build-asan --output-on-failure -j "$jobs"
