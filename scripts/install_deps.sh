#!/usr/bin/env bash
# Installs the Debian 12 packages VTRecon needs, only those that are missing. Idempotent, non-interactive.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev   # CGAL 5.5: 2D booleans, Delaunay, PMP, Mesh_3
  libembree-dev                                      # ray casting, BVH queries
  libassimp-dev                                      # mesh IO
  libeigen3-dev
  libsuitesparse-dev                                 # CHOLMOD: sparse Cholesky of the FEM tongue (biomech)
  libtbb-dev
  libosmesa6-dev                                     # off-screen OpenGL
  libcairo2-dev libpng-dev                           # 2D plots, PNG
  libsndfile1-dev libfftw3-dev                       # WAV, FFT
  libsuitesparse-dev libspectra-dev                  # 3D acoustics: UMFPACK sparse LU, shift-invert eigensolver
  nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libgtest-dev libbenchmark-dev
  gmsh python3-meshio praat                          # real readers/analysers used by the tests
  pybind11-dev python3-dev python3-numpy             # the Python package (python/), for /usr/bin/python3
  python3-pytest python3-distributed                 # its tests (ctest -R python_), Dask sweeps
  python3-vtk9 assimp-utils                          # readers of our outputs in the tests (VTK, assimp)
  python3-matplotlib                                 # the docs/python.md example
  libssl-dev                                         # SHA-256 of outputs (vtrecon sequence --resume manifest)
  ffmpeg python3-jsonschema                          # movie.mp4 of vtrecon sequence --render; schema checks in tests
)
# Optional, only for -DVTRECON_BUILD_BASELINES=ON (bench/baselines/openvdb_cavity; off by default):
#   apt-get install libopenvdb-dev libboost-iostreams-dev
#   apt-get install libgmsh-dev time                   # bench/baselines/gmsh_volume, scripts/volume_compare.sh
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then missing+=("$p"); fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
