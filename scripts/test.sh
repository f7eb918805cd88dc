#!/usr/bin/env bash
# Builds everything and runs every test through ctest. This is what CI runs (.ci/run).
# VTRECON_ASAN=1 also builds a set of tests with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/ and
# runs them (scripts/test_asan.sh, docs/robustness.md). Off by default until that suite has been seen green on
# the CI machine; turning it on for CI is changing the default below to 1.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "${VTRECON_JOBS:-2}"
if [ "${VTRECON_ASAN:-0}" = "1" ]; then
  bash scripts/test_asan.sh
fi
