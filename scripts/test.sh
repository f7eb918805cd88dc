#!/usr/bin/env bash
# Builds everything and runs every test through ctest, then builds the tests again with AddressSanitizer and
# UndefinedBehaviorSanitizer (build-asan/, -O1, no benchmarks) and runs the whole suite once more under them.
# This is what CI runs (.ci/run). VTRECON_SKIP_ASAN=1 skips the sanitizer half (e.g. for a quick local run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "${VTRECON_JOBS:-2}"
if [ "${VTRECON_SKIP_ASAN:-0}" != "1" ]; then
  bash scripts/test_asan.sh
fi
