#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the bundled default scene: the default phantom
# (side branches, 0.5 mm gaps, 1 mm overlaps) reconstructed with growing circles and the branching loft, compared
# with its ground truth, meshed with tetrahedra (Gmsh .msh with labelled boundaries), rendered, and sent through the
# 1D acoustic model.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
scene=meshes/phantom_default/scene.json
out=results/default
./build/tool/vtrecon reconstruct "$scene" --out "$out" --volume --render --acoustics
echo "results: $(pwd)/$out (report.json, cavity.ply, cavity.stl, cavity.msh, sections.json, area_function.csv, *.png, formants.json, vowel.wav)"
