#!/usr/bin/env bash
# ThreadSanitizer run of the threaded paths (frame-parallel sequences over TBB, and every other test executable
# named in TSAN_TESTS), in build-tsan/ (-O1). Not part of CI (a second instrumented build of the CGAL units).
# TBB itself is Debian's, not instrumented: tests/sanitizers/tsan.supp says which of its reports are ignored, why.
set -euo pipefail
cd "$(dirname "$0")/.."
tests="${TSAN_TESTS:-test_reconstruct_sequence}"
bash scripts/install_deps.sh
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Tsan -DVTRECON_SANITIZE=thread -DCMAKE_CXX_FLAGS_TSAN="-O1 -DCGAL_NDEBUG" \
  -DVTRECON_BUILD_BENCH=OFF > build-tsan.configure.log 2>&1 || { cat build-tsan.configure.log; exit 1; }
# shellcheck disable=SC2086
cmake --build build-tsan -j "${VTRECON_JOBS:-1}" --target vtrecon $tests
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp"
for t in $tests; do
  exe=$(find build-tsan/tests -name "$t" -type f -executable | head -1)
  echo "tsan: $exe"
  "$exe" --gtest_brief=1
done
