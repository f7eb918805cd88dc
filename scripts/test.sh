#!/usr/bin/env bash
# Builds everything and runs every test through ctest. This is what CI runs (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "${VTRECON_JOBS:-2}"
