#!/usr/bin/env bash
# Builds everything and runs every test through ctest. This is what CI runs (.ci/run).
# Then it builds a set of tests with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/ and runs them
# (scripts/test_asan.sh, docs/robustness.md): the readers, geom, mesh and the fuzz regressions, about 11 minutes
# cold on 2 cores. VTRECON_ASAN=0 skips it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "${VTRECON_JOBS:-2}"
if [ "${VTRECON_ASAN:-1}" = "1" ]; then
  bash scripts/test_asan.sh
fi
