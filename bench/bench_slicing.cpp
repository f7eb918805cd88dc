// Slicing and ray casting on a ~300k-triangle scene: a bent tube (the tract, 236k triangles) beside a finely
// tessellated sphere (82k triangles), 100 planes normal to the tube's centre line. Single thread.
//  * BM_SliceScene: slice_scene over the 100 planes (BVH query + segment chaining), per plane.
//  * BM_SliceMeshAllTriangles: the same planes by brute force over all triangles, for comparison.
//  * BM_TrianglesNearPlane: the BVH query alone.
//  * BM_InPlaneRaysStream / BM_InPlaneRaysSingle: 1024 in-plane rays from the midline point of each plane, the raw
//    Embree throughput LoS is compared against (counter "rays_per_s").
//  * BM_Refit: moving the tube (fixed connectivity) and committing.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <vtrecon/cavity/slicing_grid.hpp>
#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/geom/slice_mesh.hpp>

#include "slicing_test_shapes.hpp"

using namespace vtrecon;

namespace {

std::vector<Eigen::Vector3d> centre_line() {
  std::vector<Eigen::Vector3d> p;
  const double rho = 25.0;
  for (double z = -5.0; z < 40.0; z += 0.5) p.emplace_back(0, 0, z);
  for (int k = 0; k <= 80; ++k) {
    const double a = 0.5 * M_PI * k / 80;
    p.emplace_back(rho - rho * std::cos(a), 0, 40.0 + rho * std::sin(a));
  }
  for (double x = rho + 0.5; x <= 80.0; x += 0.5) p.emplace_back(x, 0, 65.0);
  return p;
}

struct Fixture {
  std::vector<Eigen::Vector3d> centre = centre_line();
  test::Shape tube = test::tube(centre, 10.0, 420);
  test::Shape sphere = test::icosphere(15.0, 6, {45, 0, 20});
  std::vector<MeshView> views = {tube.view(), sphere.view()};
  EmbreeScene scene{views};
  SlicingGrid grid;
  Fixture() {
    MidlinePlanesOptions o;
    o.u_hint = {0, 1, 0};
    // 100 planes over the tract between glottis and lips.
    std::vector<Eigen::Vector3d> inner(centre.begin() + 10, centre.end() - 10);
    double len = 0.0;
    for (size_t i = 1; i < inner.size(); ++i) len += (inner[i] - inner[i - 1]).norm();
    o.spacing_mm = len / 99.0;
    grid = planes_along_midline(inner, o);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_SliceScene(benchmark::State& state) {
  Fixture& f = fixture();
  long tested = 0, chains = 0;
  for (auto _ : state) {
    for (const GridPlane& gp : f.grid.planes) {
      SliceResult r = slice_scene(f.scene, gp.plane);
      tested += r.diagnostics.triangles_tested;
      chains += static_cast<long>(r.slice.chains.size());
      benchmark::DoNotOptimize(r);
    }
  }
  const double planes = static_cast<double>(state.iterations()) * f.grid.planes.size();
  state.counters["triangles"] = f.scene.num_triangles();
  state.counters["planes"] = static_cast<double>(f.grid.planes.size());
  state.counters["tested_per_plane"] = tested / planes;
  state.counters["chains_per_plane"] = chains / planes;
  state.counters["planes_per_s"] = benchmark::Counter(planes, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SliceScene)->Unit(benchmark::kMillisecond);

void BM_SliceMeshAllTriangles(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    for (const GridPlane& gp : f.grid.planes)
      for (int g = 0; g < 2; ++g) benchmark::DoNotOptimize(slice_mesh(f.views[g], gp.plane, g));
  }
  state.counters["planes_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * f.grid.planes.size(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SliceMeshAllTriangles)->Unit(benchmark::kMillisecond);

void BM_TrianglesNearPlane(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) {
    for (const GridPlane& gp : f.grid.planes)
      benchmark::DoNotOptimize(f.scene.triangles_near_plane(gp.plane.normal, gp.plane.normal.dot(gp.plane.origin)));
  }
  state.counters["planes_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * f.grid.planes.size(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TrianglesNearPlane)->Unit(benchmark::kMillisecond);

std::vector<Ray> fan_rays(const Fixture& f, int per_plane) {
  std::vector<Ray> rays;
  for (const GridPlane& gp : f.grid.planes)
    for (int k = 0; k < per_plane; ++k) {
      const double a = 2.0 * M_PI * k / per_plane;
      Ray r;
      r.origin = gp.plane.origin;
      r.direction = std::cos(a) * gp.plane.u + std::sin(a) * gp.plane.v;
      r.t_far = 40.0;
      rays.push_back(r);
    }
  return rays;
}

void BM_InPlaneRaysStream(benchmark::State& state) {
  Fixture& f = fixture();
  const int per_plane = 1024;
  const std::vector<Ray> rays = fan_rays(f, per_plane);
  std::vector<RayHit> hits(per_plane);
  long missed = 0;
  for (auto _ : state) {
    for (size_t p = 0; p < f.grid.planes.size(); ++p) {
      f.scene.intersect(std::span<const Ray>(rays.data() + p * per_plane, per_plane), hits);
      for (const RayHit& h : hits) missed += !h.hit();
    }
  }
  const double n = static_cast<double>(state.iterations()) * rays.size();
  state.counters["rays_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["ms_per_plane"] = benchmark::Counter(static_cast<double>(state.iterations()) * f.grid.planes.size(),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                                                      benchmark::Counter::OneK::kIs1000);
  state.counters["missed"] = missed / std::max(1.0, static_cast<double>(state.iterations()));
}
BENCHMARK(BM_InPlaneRaysStream)->Unit(benchmark::kMillisecond);

void BM_InPlaneRaysSingle(benchmark::State& state) {
  Fixture& f = fixture();
  const std::vector<Ray> rays = fan_rays(f, 1024);
  for (auto _ : state) {
    for (const Ray& r : rays) benchmark::DoNotOptimize(f.scene.intersect(r));
  }
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * rays.size(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InPlaneRaysSingle)->Unit(benchmark::kMillisecond);

void BM_Refit(benchmark::State& state) {
  Fixture& f = fixture();
  std::vector<double> moved = f.tube.V;
  int frame = 0;
  for (auto _ : state) {
    const double dz = 0.01 * (++frame % 2 ? 1 : -1);
    for (size_t i = 2; i < moved.size(); i += 3) moved[i] += dz;
    f.scene.refit(0, moved.data(), f.tube.num_vertices());
    f.scene.commit();
  }
  f.scene.refit(0, f.tube.V.data(), f.tube.num_vertices());
  f.scene.commit();
  state.counters["triangles"] = f.tube.num_faces();
}
BENCHMARK(BM_Refit)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
