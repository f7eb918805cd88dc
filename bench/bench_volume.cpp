// Volume meshing time (CGAL Mesh_3, sequential, default optimisers: perturbation + exudation) of the acoustic
// sanity tube (radius 10 mm, length 100 mm, labelled caps), from ~12k to ~100k tetrahedra by element size.
// Counters: tets, tets_per_s (CPU), min dihedral. Target: under 10 s for ~100k tetrahedra on the 2-core VM.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "../tests/mesh/volume_test_shapes.hpp"  // the same tube the tests mesh
#include <vtrecon/mesh/mesh_volume.hpp>
#include <vtrecon/mesh/tet_quality.hpp>

using namespace vtrecon;

namespace {

// Argument: element size in tenths of a millimetre (facet_size = cell_size).
void BM_MeshVolumeCylinder(benchmark::State& state) {
  const TriMesh surface = test::labelled_cylinder(10.0, 100.0);
  VolumeMeshOptions o;
  o.facet_size_mm = o.cell_size_mm = state.range(0) / 10.0;
  o.edge_size_mm = std::min(o.edge_size_mm, o.facet_size_mm);
  int tets = 0;
  double min_dihedral = 0;
  for (auto _ : state) {
    VolumeMeshResult r = mesh_volume(surface, o);
    tets = r.mesh.num_tets();
    state.PauseTiming();
    min_dihedral = tet_quality(r.mesh).min_dihedral_min_deg;
    state.ResumeTiming();
  }
  state.counters["tets"] = tets;
  state.counters["tets_per_s"] = benchmark::Counter(tets, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["min_dihedral_deg"] = min_dihedral;
}
BENCHMARK(BM_MeshVolumeCylinder)->Arg(25)->Arg(16)->Arg(11)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
