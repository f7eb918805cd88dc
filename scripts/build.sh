#!/usr/bin/env bash
# Configures and builds VTRecon (Release) in ./build with two jobs (CGAL translation units need ~2-4 GB each).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.configure.log 2>&1 || { cat build.configure.log; exit 1; }
cmake --build build -j "${VTRECON_JOBS:-2}"
