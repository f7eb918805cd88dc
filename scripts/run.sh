#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the bundled default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
scene=meshes/phantom_default/scene.json
out=results/default
./build/tool/vtrecon check-scene "$scene"
echo "results: $(pwd)/$out"
