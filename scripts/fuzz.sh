#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz, clang with ASan+UBSan, build-fuzz/) and runs each for SECONDS
# (default 600) one after the other on one core. Not part of CI. Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
# Each target starts from its committed seeds (tests/fuzz/corpus/<target>) plus what earlier runs found
# (build-fuzz/corpus/<target>); crashes, hangs (> 10 s per input) and inputs needing > 2 GB land in
# build-fuzz/artifacts/<target>/. A summary line per target: executions, executions per second, new corpus
# entries, findings. Copy every finding into tests/fuzz/regressions/<target>/ and fix it: the normal test suite
# (test_fuzz_regressions) replays those files through the same readers.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(obj ply assimp scene fem_ansys fem_tetgen msh area_function)
bash scripts/install_deps.sh
need=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVTRECON_BUILD_FUZZERS=ON \
  -DVTRECON_BUILD_TESTS=OFF -DVTRECON_BUILD_BENCH=OFF > build-fuzz.configure.log 2>&1 \
  || { cat build-fuzz.configure.log; exit 1; }
cmake --build build-fuzz -j "${VTRECON_JOBS:-1}" --target "${targets[@]/#/fuzz_}"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for t in "${targets[@]}"; do
  work="build-fuzz/corpus/$t" art="build-fuzz/artifacts/$t"
  mkdir -p "$work" "$art"
  log="build-fuzz/fuzz_$t.log"
  touch "$log.start"
  set +e
  "build-fuzz/tests/fuzz/fuzz_$t" "$work" "tests/fuzz/corpus/$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$art/" > "$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  speed=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  added=$(grep -o 'stat::new_units_added: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  found=$(find "$art" -type f -newer "$log.start" | wc -l)  # this run's findings only
  echo "fuzz_$t: ${seconds} s, ${runs} executions, ${speed} exec/s, ${added} new corpus entries, ${found} findings (exit $rc, log $log)"
  [ "$rc" -eq 0 ] && [ "$found" -eq 0 ] || status=1
done
exit $status
