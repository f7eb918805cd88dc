// Boundary detection per plane on a phantom-sized section: an elliptic tract (semi-axes 12 x 8 mm, 301 mm^2)
// between a lower and an upper articulator band, finely tessellated (2 x 2000 vertices), with a 0.5 mm slit at
// each side. LoS casts 1024 rays in the mid-plane of the bands extruded into a ~300k-triangle scene, next to the
// pure ray casting of the same rays (the method's overhead is the difference). Single thread.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <vtrecon/cavity/detect_boundary_cf.hpp>
#include <vtrecon/cavity/detect_boundary_gb.hpp>
#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/cavity/detect_boundary_los.hpp>
#include <vtrecon/geom/embree_scene.hpp>

using namespace vtrecon;

namespace {

constexpr double kA = 12.0, kB = 8.0, kThick = 3.0;

// A band between the ellipses (a, b) and (a + t, b + t) over angles [t0, t1], CCW.
Ring2 band(double t0, double t1, int n) {
  Ring2 r;
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + (t1 - t0) * i / n;
    r.push_back({(kA + kThick) * std::cos(t), (kB + kThick) * std::sin(t)});
  }
  for (int i = n; i >= 0; --i) {
    const double t = t0 + (t1 - t0) * i / n;
    r.push_back({kA * std::cos(t), kB * std::sin(t)});
  }
  return r;
}

struct Phantom {
  PlaneSlice slice;
  std::vector<std::vector<double>> V;
  std::vector<std::vector<int>> F;
  std::vector<MeshView> views;
  explicit Phantom(int n = 999, int layers = 38) {
    const double g = 0.5 / kA;  // angular width of a 0.5 mm slit at the ends of the major axis
    const Ring2 lower = band(std::numbers::pi, 2 * std::numbers::pi, n);
    const Ring2 upper = band(g, std::numbers::pi - g, n);
    slice.chains = {{lower, true, 0}, {upper, true, 1}};
    // Extrusion z in [-5, 5] with `layers` rows of quads: 2 * vertices * layers triangles per band.
    for (const Ring2* r : {&lower, &upper}) {
      std::vector<double> v;
      std::vector<int> f;
      const int m = static_cast<int>(r->size());
      for (int k = 0; k <= layers; ++k)
        for (const Point2& p : *r) v.insert(v.end(), {p.x(), p.y(), -5.0 + 10.0 * k / layers});
      for (int k = 0; k < layers; ++k)
        for (int i = 0; i < m; ++i) {
          const int j = (i + 1) % m, a = k * m;
          const int b = (k + 1) * m;
          f.insert(f.end(), {a + i, a + j, b + j, a + i, b + j, b + i});
        }
      V.push_back(std::move(v));
      F.push_back(std::move(f));
    }
    for (size_t k = 0; k < V.size(); ++k)
      views.push_back({V[k].data(), static_cast<int>(V[k].size() / 3), F[k].data(), static_cast<int>(F[k].size() / 3)});
  }
};

const Phantom& phantom() {
  static const Phantom p;
  return p;
}

void BM_GC_per_plane(benchmark::State& state) {
  const Phantom& p = phantom();
  GcOptions o;
  o.window.radius_mm = 25;
  o.r_min_mm = 0.5;
  double area = 0;
  int disks = 0;
  for (auto _ : state) {
    const Section s = detect_boundary_gc(p.slice, {0, 0}, o);
    area = s.area;
    disks = s.diagnostics.disks;
    benchmark::DoNotOptimize(s.polygons.size());  // not the double: DoNotOptimize(double&) clobbers it (1.7.1)
  }
  state.counters["area_mm2"] = area;
  state.counters["disks"] = disks;
  state.counters["segments"] = 2 * p.slice.chains[0].points.size();
}
BENCHMARK(BM_GC_per_plane)->Unit(benchmark::kMillisecond);

void BM_CF_per_plane(benchmark::State& state) {
  const Phantom& p = phantom();
  CfOptions o;
  o.window.radius_mm = 25;
  double area = 0;
  for (auto _ : state) {
    const Section s = detect_boundary_cf(p.slice, {0, 0}, o);
    area = s.area;
    benchmark::DoNotOptimize(s.polygons.size());  // not the double: DoNotOptimize(double&) clobbers it (1.7.1)
  }
  state.counters["area_mm2"] = area;
}
BENCHMARK(BM_CF_per_plane)->Unit(benchmark::kMillisecond);

void BM_GB_per_plane_leaks(benchmark::State& state) {
  const Phantom& p = phantom();
  GbOptions o;
  o.window.radius_mm = 25;
  for (auto _ : state) benchmark::DoNotOptimize(detect_boundary_gb(p.slice, {0, 0}, o).diagnostics.leaked);
}
BENCHMARK(BM_GB_per_plane_leaks)->Unit(benchmark::kMillisecond);

std::vector<Ray> fan(int n) {
  std::vector<Ray> rays(n);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    rays[i].origin = Eigen::Vector3d::Zero();
    rays[i].direction = {std::cos(a), std::sin(a), 0.0};
    rays[i].t_far = 40.0;
  }
  return rays;
}

void BM_LoS_per_plane_1024(benchmark::State& state) {
  const Phantom& p = phantom();
  const EmbreeScene scene(p.views);
  double area = 0;
  int bridged = 0;
  for (auto _ : state) {
    const Section s = detect_boundary_los(scene, Plane{}, {0, 0}, {});
    area = s.area;
    bridged = s.diagnostics.rays_bridged;
    benchmark::DoNotOptimize(s.polygons.size());  // not the double: DoNotOptimize(double&) clobbers it (1.7.1)
  }
  state.counters["area_mm2"] = area;
  state.counters["rays_bridged"] = bridged;
  state.counters["triangles"] = scene.num_triangles();
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(BM_LoS_per_plane_1024)->Unit(benchmark::kMillisecond);

// The same 1024 rays, ray casting only: the Embree throughput of this machine on this scene.
void BM_pure_raycast_1024(benchmark::State& state) {
  const Phantom& p = phantom();
  const EmbreeScene scene(p.views);
  const std::vector<Ray> rays = fan(1024);
  std::vector<RayHit> hits(rays.size());
  for (auto _ : state) {
    scene.intersect(rays, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["triangles"] = scene.num_triangles();
  state.SetItemsProcessed(state.iterations() * 1024);
}
BENCHMARK(BM_pure_raycast_1024)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
