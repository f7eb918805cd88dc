// Volume meshing time (CGAL Mesh_3, sequential, default optimisers: perturbation + exudation) of the acoustic
// sanity tube (radius 10 mm, length 100 mm, labelled caps), from ~12k to ~100k tetrahedra by element size, and of
// the two cavities the pipeline meshes: the default phantom's ground truth and its reconstruction (the phantom and
// reconstruction of tests/pipeline/test_quality_regression.cpp, built once outside the timing).
// Counters: tets, tets_per_s (CPU), min dihedral, max radius-edge, seconds of refinement and of optimisation.
// Target: under 10 s for ~100k tetrahedra on the 2-core VM. Gmsh side by side: scripts/volume_compare.sh.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <stdexcept>

#include "../tests/mesh/volume_test_shapes.hpp"  // the same tube the tests mesh
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/mesh/tet_quality.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>

using namespace vtrecon;

namespace {

// Argument: element size in tenths of a millimetre (facet_size = cell_size).
void BM_TetrahedralizeCylinder(benchmark::State& state) {
  const TriMesh surface = test::labelled_cylinder(10.0, 100.0);
  VolumeMeshOptions o;
  o.facet_size_mm = o.cell_size_mm = state.range(0) / 10.0;
  o.edge_size_mm = std::min(o.edge_size_mm, o.facet_size_mm);
  int tets = 0;
  double min_dihedral = 0;
  for (auto _ : state) {
    VolumeMeshResult r = tetrahedralize(surface, o);
    tets = r.mesh.num_tets();
    state.PauseTiming();
    min_dihedral = tet_quality(r.mesh).min_dihedral_min_deg;
    state.ResumeTiming();
  }
  state.counters["tets"] = tets;
  state.counters["tets_per_s"] = benchmark::Counter(tets, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["min_dihedral_deg"] = min_dihedral;
}
BENCHMARK(BM_TetrahedralizeCylinder)->Arg(25)->Arg(16)->Arg(11)->Unit(benchmark::kSecond)->Iterations(1);

// The default phantom with its four side branches, 0.5 mm gaps and 1 mm overlaps (test_quality_regression).
const PhantomResult& phantom() {
  static const PhantomResult ph = [] {
    PhantomOptions o;
    o.branches = {"piriform", "vallecula", "sublingual", "interdental"};
    o.gap_mm = 0.5;
    o.overlap_mm = 1.0;
    return make_phantom(o);
  }();
  return ph;
}

// Its reconstruction: branching loft, 2 mm plane spacing — bridge strips, fins where branches merge, blind caps.
const TriMesh& reconstructed_cavity() {
  static const TriMesh surface = [] {
    ReconstructOptions o;
    o.loft = LoftMethod::branching;
    o.spacing_mm = 2.0;
    EmbreeScene bvh = build_scene_bvh(phantom().scene);
    FrameResult r = reconstruct_frame(phantom().scene, bvh, o);
    if (!r.certification || !r.certification->certified())
      throw std::runtime_error("bench_volume: the reconstructed phantom cavity is not certified: " + r.loft_error);
    return r.surface;
  }();
  return surface;
}

void mesh_and_count(benchmark::State& state, const TriMesh& surface, const VolumeMeshOptions& o = {}) {
  VolumeMeshResult r;
  for (auto _ : state) r = tetrahedralize(surface, o);
  const TetQuality q = tet_quality(r.mesh);
  state.counters["tets"] = q.tets;
  state.counters["tets_per_s"] = benchmark::Counter(q.tets, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["min_dihedral_deg"] = q.min_dihedral_min_deg;
  state.counters["max_radius_edge"] = q.radius_edge_max;
  state.counters["seconds_refine"] = r.diagnostics.seconds_refine;
  state.counters["seconds_optimise"] = r.diagnostics.seconds_optimise;
}

void BM_TetrahedralizePhantomGroundTruth(benchmark::State& state) {
  const TriMesh& surface = phantom().cavity;
  mesh_and_count(state, surface);
}
BENCHMARK(BM_TetrahedralizePhantomGroundTruth)->Unit(benchmark::kSecond)->Iterations(1);

void BM_TetrahedralizePhantomReconstructed(benchmark::State& state) {
  const TriMesh& surface = reconstructed_cavity();
  mesh_and_count(state, surface);
}
BENCHMARK(BM_TetrahedralizePhantomReconstructed)->Unit(benchmark::kSecond)->Iterations(1);

// Side by side in one run (issue 17): the reconstructed default phantom cavity with
//   0: the defaults (perturb to 10.2 deg, then exude to 11 deg)
//   1: exudation also before perturbation
//   2: 1 + a coarser bisection of the implicit boundary (1e-6 of the domain's diameter, 0.2 um)
//   3: 2 + the acoustic size: cells and boundary facets up to lambda/10 at 10 kHz = 3.4 mm
VolumeMeshOptions variant(int v) {
  VolumeMeshOptions o;
  if (v >= 1) o.exude_before_perturb = true;
  if (v >= 2) o.boundary_relative_error = 1e-6;
  if (v >= 3) o.cell_size_mm = o.facet_size_mm = 3.4;
  return o;
}

void BM_TetrahedralizePhantomReconstructedVariants(benchmark::State& state) {
  mesh_and_count(state, reconstructed_cavity(), variant(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_TetrahedralizePhantomReconstructedVariants)->DenseRange(0, 3)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
