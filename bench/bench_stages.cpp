// The stages not covered by the other suites, on the default phantom (0.5 mm gaps, 1 mm overlaps, all side
// branches), single thread:
//  * BM_LoadScene: reading meshes/phantom_default/scene.json and its seven PLY meshes (the IO floor of a frame);
//  * BM_CheckMesh: check_mesh with the self-intersection test on the reconstructed cavity (GC, branching, 2 mm);
//  * BM_RemeshSurface: isotropic remeshing of that cavity to 1 mm, certified;
//  * BM_WriteTetMesh/<format>: writing a volume mesh of that cavity (coarse sizes, meshed once) in each format.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>
#include <unistd.h>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/cavity/remesh_surface.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/scene_io.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>
#include <vtrecon/mesh/write_tet_mesh.hpp>

namespace {

using namespace vtrecon;

const TriMesh& reconstructed_cavity() {
  static std::optional<TriMesh> cavity;
  if (!cavity) {
    PhantomOptions po;
    po.gap_mm = 0.5;
    po.overlap_mm = 1.0;
    po.branches = phantom_branch_names();
    const PhantomResult ph = make_phantom(po);
    ReconstructOptions o;
    o.loft = LoftMethod::branching;
    o.spacing_mm = 2.0;
    EmbreeScene bvh = build_scene_bvh(ph.scene);
    cavity = reconstruct_frame(ph.scene, bvh, o).surface;
  }
  return *cavity;
}

const TetMesh& volume_mesh() {
  static std::optional<TetMesh> mesh;
  if (!mesh) {
    VolumeMeshOptions o;
    o.facet_size_mm = o.cell_size_mm = 4.0;
    o.facet_distance_mm = 0.2;
    mesh = tetrahedralize(reconstructed_cavity(), o).mesh;
  }
  return *mesh;
}

void BM_LoadScene(benchmark::State& state) {
  const std::filesystem::path file = std::filesystem::path(VTRECON_SOURCE_DIR) / "meshes/phantom_default/scene.json";
  long triangles = 0;
  for (auto _ : state) {
    const Scene s = load_scene(file);
    triangles = 0;
    for (const Articulator& a : s.articulators) triangles += a.mesh.num_faces();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_LoadScene)->Unit(benchmark::kMillisecond);

void BM_CheckMesh(benchmark::State& state) {
  const TriMesh& m = reconstructed_cavity();
  for (auto _ : state) benchmark::DoNotOptimize(check_mesh(m));
  state.counters["faces"] = m.num_faces();
}
BENCHMARK(BM_CheckMesh)->Unit(benchmark::kMillisecond);

void BM_RemeshSurface(benchmark::State& state) {
  const TriMesh& m = reconstructed_cavity();
  RemeshResult r;
  for (auto _ : state) r = remesh_surface(m, {.target_edge_mm = 1.0});
  state.counters["faces_after"] = r.mesh.num_faces();
  state.counters["retries"] = r.diagnostics.retries;
}
BENCHMARK(BM_RemeshSurface)->Unit(benchmark::kMillisecond);

void BM_WriteTetMesh(benchmark::State& state) {
  static const TetMeshFormat formats[] = {TetMeshFormat::msh41, TetMeshFormat::msh22, TetMeshFormat::vtu_base64,
                                          TetMeshFormat::vtu_ascii, TetMeshFormat::medit, TetMeshFormat::tetgen};
  static const char* extensions[] = {".msh", ".msh", ".vtu", ".vtu", ".mesh", ".node"};
  const auto k = static_cast<size_t>(state.range(0));
  const TetMesh& m = volume_mesh();
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("vtrecon_bench_" + std::to_string(getpid()) + extensions[k]);
  WriteTetMeshOptions w;
  w.format = formats[k];
  for (auto _ : state) write_tet_mesh(m, file, w);
  state.SetLabel(tet_mesh_format_name(formats[k]));
  state.counters["tets"] = m.num_tets();
  state.counters["MiB"] = static_cast<double>(std::filesystem::file_size(file)) / (1 << 20);
  for (const char* ext : {".node", ".ele", ".face"}) std::filesystem::remove(std::filesystem::path(file).replace_extension(ext));
  std::filesystem::remove(file);
}
BENCHMARK(BM_WriteTetMesh)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
