#!/usr/bin/env bash
# ThreadSanitizer run of the threaded paths (docs/robustness.md, "Sanitizers"), in build-tsan/ (-O1). Not part of CI
# (a second instrumented build of the CGAL units: ~40 min at -j1 on the loaded 2-core VM).
#   * TSAN_TESTS (default: test_reconstruct_sequence test_tool_sequence): test executables to build and run; the
#     tool is built too, instrumented, so the tests that run `vtrecon sequence` check its frame-parallel stage.
#     GTEST_FILTER (gtest's own variable) narrows the tests inside them.
#   * TSAN_PYTHON=1 also builds the instrumented Python extension and runs python/tests/test_sweep.py with the
#     system interpreter, libtsan preloaded (the interpreter itself is not instrumented).
# TBB itself is Debian's, not instrumented: tests/sanitizers/tsan.supp says which of its reports are ignored, why.
# Every test executable runs, even after one fails; the exit code is that of the last failure.
set -uo pipefail
cd "$(dirname "$0")/.."
tests="${TSAN_TESTS:-test_reconstruct_sequence test_tool_sequence}"
python="${TSAN_PYTHON:-0}"
bash scripts/install_deps.sh || exit 1
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Tsan -DVTRECON_SANITIZE=thread -DCMAKE_CXX_FLAGS_TSAN="-O1 -DCGAL_NDEBUG" \
  -DVTRECON_BUILD_BENCH=OFF -DVTRECON_TESTS_DEPEND_ON_TOOL=OFF > build-tsan.configure.log 2>&1 ||
  { cat build-tsan.configure.log; exit 1; }
targets="vtrecon $tests"
[ "$python" = 1 ] && targets="$targets _vtrecon"
# shellcheck disable=SC2086
cmake --build build-tsan -j "${VTRECON_JOBS:-1}" --target $targets || exit 1
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp"
status=0
for t in $tests; do
  exe=$(find build-tsan/tests -name "$t" -type f -executable | head -1)
  echo "tsan: $exe"
  start=$(date +%s)
  "$exe" --gtest_brief=1 || { rc=$?; echo "tsan: $t FAILED (exit $rc)"; status=$rc; }
  echo "tsan: $t took $(( $(date +%s) - start )) s"
done
if [ "$python" = 1 ]; then
  # Dask reschedules the frames of a worker that a report stopped, so the tests could still pass: every process
  # writes its reports to its own file under $logs instead, and any such file fails the run.
  lib=$(gcc -print-file-name=libtsan.so)
  logs="$PWD/build-tsan/tsan-python"
  rm -rf "$logs" && mkdir -p "$logs"
  echo "tsan: python/tests/test_sweep.py with LD_PRELOAD=$lib, reports in $logs"
  start=$(date +%s)
  TSAN_OPTIONS="$TSAN_OPTIONS:log_path=$logs/report" LD_PRELOAD="$lib" PYTHONPATH="$PWD/build-tsan/python" \
    /usr/bin/python3 -m pytest -q -p no:cacheprovider python/tests/test_sweep.py ||
    { rc=$?; echo "tsan: test_sweep.py FAILED (exit $rc)"; status=$rc; }
  if [ -n "$(ls -A "$logs")" ]; then echo "tsan: reports in $logs:"; ls "$logs"; status=1; fi
  echo "tsan: test_sweep.py took $(( $(date +%s) - start )) s"
fi
exit $status
