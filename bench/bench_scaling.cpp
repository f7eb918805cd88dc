// How each stage's cost scales (issue 9), single thread, on the default phantom (0.5 mm gaps, 1 mm overlaps, all
// side branches) regenerated at a higher tessellation (PhantomOptions::resolution; the triangle count grows with its
// square) so the geometry stays the same while the articulators get finer:
//  * BM_Bvh/T, BM_Slicing/T, BM_Los/T, BM_Gc/T, BM_FrameLosTube/T: BVH build, slicing of 100 planes, LoS (1024
//    rays) on 100 planes, GC on 100 planes, the whole LoS + tube frame, for T ~ 50k, 200k, 1M, 4M triangles.
//  * BM_SliceLosPlanes/P, BM_LosRays/R: slicing + LoS against the number of planes (25..200) and LoS against the rays
//    per plane (256..4096) at the default tessellation (~89k triangles).
// Counters: triangles, planes, rays, ns_per_plane / ns_per_ray / ns_per_triangle. Fixtures are built lazily on a
// benchmark's first run and only the current size is kept (the "4M" phantom, 3.57M triangles, takes ~35 s and
// 1.5 GB), so `--benchmark_filter=BM_Los/50000` runs one case quickly. The timed loops exclude phantom generation;
// the seeds and planes are those a LoS reconstruct_frame of the same phantom uses.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/geom/slice_mesh.hpp>

namespace {

using namespace vtrecon;

// Target triangle counts -> phantom resolution (measured: 52k at 0.75, 334k at 2, 1.29M at 4; ~ 89k * r^2).
double resolution_for(int triangles) { return std::sqrt(triangles / 89432.0); }

struct Case {
  PhantomResult phantom;
  std::unique_ptr<EmbreeScene> bvh;
  std::map<int, FrameResult> grids;  // planes -> a LoS frame (loft none) giving the planes and their seeds
  std::vector<PlaneSlice> slices;    // of grids[100], for GC
};

// One phantom kept at a time: a request for another tessellation frees the previous one first.
Case& fixture(int triangles) {
  static int current = -1;
  static std::unique_ptr<Case> c;
  if (current != triangles) {
    c.reset();
    c = std::make_unique<Case>();
    PhantomOptions o;
    o.gap_mm = 0.5;
    o.overlap_mm = 1.0;
    o.branches = phantom_branch_names();
    o.resolution = triangles > 0 ? resolution_for(triangles) : 1.0;
    c->phantom = make_phantom(o);
    c->bvh = std::make_unique<EmbreeScene>(build_scene_bvh(c->phantom.scene));
    current = triangles;
  }
  return *c;
}

const FrameResult& grid(Case& c, int planes) {
  auto it = c.grids.find(planes);
  if (it != c.grids.end()) return it->second;
  ReconstructOptions o;
  o.method = BoundaryMethod::los;
  o.loft = LoftMethod::none;
  o.planes = planes;
  o.leak_retry_shifts.clear();  // the planes of the grid, not moved ones: every size slices the same planes
  return c.grids.emplace(planes, reconstruct_frame(c.phantom.scene, *c.bvh, o)).first->second;
}

void common_counters(benchmark::State& state, const Case& c) {
  state.counters["triangles"] = c.bvh->num_triangles();
}

// Wall time of a benchmark's loop, for the ns-per-item counters (Google Benchmark's inverted rates print as "s").
struct LoopClock {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
};

void per_item(benchmark::State& state, const char* name, const LoopClock& clock, double items_per_iteration) {
  state.counters[name] = 1e9 * clock.seconds() / (items_per_iteration * static_cast<double>(state.iterations()));
}

void BM_Bvh(benchmark::State& state) {
  Case& c = fixture(static_cast<int>(state.range(0)));
  const LoopClock clock;
  for (auto _ : state) {
    EmbreeScene bvh = build_scene_bvh(c.phantom.scene);
    benchmark::DoNotOptimize(bvh.num_triangles());
  }
  per_item(state, "ns_per_triangle", clock, c.bvh->num_triangles());
  common_counters(state, c);
}

void slice_all(benchmark::State& state, Case& c, const FrameResult& g) {
  long tested = 0;
  for (auto _ : state) {
    for (const GridPlane& gp : g.grid.planes) {
      SliceResult r = slice_scene(*c.bvh, gp.plane);
      tested += r.diagnostics.triangles_tested;
      benchmark::DoNotOptimize(r.slice.chains.data());
    }
  }
  state.counters["planes"] = static_cast<double>(g.grid.planes.size());
  state.counters["tested_per_plane"] =
      static_cast<double>(tested) / (static_cast<double>(state.iterations()) * g.grid.planes.size());
}

void BM_Slicing(benchmark::State& state) {
  Case& c = fixture(static_cast<int>(state.range(0)));
  const FrameResult& g = grid(c, 100);
  const LoopClock clock;
  slice_all(state, c, g);
  per_item(state, "ns_per_plane", clock, static_cast<double>(g.grid.planes.size()));
  common_counters(state, c);
}

// LoS from each plane's seed, as reconstruct_frame calls it.
int los_all(const Case& c, const FrameResult& g, int rays) {
  LosOptions lo;
  lo.rays = rays;
  int leaked = 0;
  for (const Section& s : g.sections) {
    try {
      leaked += detect_boundary_los(*c.bvh, s.plane, s.seed, lo).polygons.empty();
    } catch (const RunError&) {
      ++leaked;
    }
  }
  return leaked;
}

void BM_Los(benchmark::State& state) {
  Case& c = fixture(static_cast<int>(state.range(0)));
  const FrameResult& g = grid(c, 100);
  int leaked = 0;
  const LoopClock clock;
  for (auto _ : state) leaked = los_all(c, g, 1024);
  per_item(state, "ns_per_ray", clock, 1024.0 * g.sections.size());
  common_counters(state, c);
  state.counters["planes"] = static_cast<double>(g.sections.size());
  state.counters["leaked"] = leaked;
}

void BM_Gc(benchmark::State& state) {
  Case& c = fixture(static_cast<int>(state.range(0)));
  const FrameResult& g = grid(c, 100);
  if (c.slices.empty())
    for (const Section& s : g.sections) c.slices.push_back(slice_scene(*c.bvh, s.plane).slice);
  ReconstructOptions ro;
  long segments = 0;
  for (const PlaneSlice& s : c.slices)
    for (const SlicePolyline& ch : s.chains) segments += static_cast<long>(ch.points.size());
  int failed = 0;
  const LoopClock clock;
  for (auto _ : state) {
    failed = 0;
    for (size_t i = 0; i < c.slices.size(); ++i) {
      GcOptions go = ro.gc;
      go.window = {g.sections[i].seed, ro.window_radius_mm, false};
      try {
        benchmark::DoNotOptimize(detect_boundary_gc(c.slices[i], g.sections[i].seed, go).polygons.size());
      } catch (const RunError&) {
        ++failed;
      }
    }
  }
  per_item(state, "ns_per_plane", clock, static_cast<double>(c.slices.size()));
  common_counters(state, c);
  state.counters["planes"] = static_cast<double>(c.slices.size());
  state.counters["cut_points_per_plane"] = static_cast<double>(segments) / std::max<size_t>(1, c.slices.size());
  state.counters["failed"] = failed;
}

void BM_FrameLosTube(benchmark::State& state) {
  Case& c = fixture(static_cast<int>(state.range(0)));
  ReconstructOptions o;
  o.method = BoundaryMethod::los;
  o.loft = LoftMethod::tube;
  o.planes = 100;
  bool certified = false;
  StageTimes sum;
  for (auto _ : state) {
    FrameResult r = reconstruct_frame(c.phantom.scene, *c.bvh, o);
    certified = r.certification && r.certification->certified();
    sum.slicing += r.times.slicing;
    sum.boundary += r.times.boundary;
    sum.loft += r.times.loft;
    sum.certify += r.times.certify;
  }
  common_counters(state, c);
  const double n = static_cast<double>(state.iterations());
  state.counters["certified"] = certified;
  state.counters["slicing_ms"] = 1e3 * sum.slicing / n;
  state.counters["boundary_ms"] = 1e3 * sum.boundary / n;
  state.counters["loft_ms"] = 1e3 * sum.loft / n;
  state.counters["certify_ms"] = 1e3 * sum.certify / n;
}

void BM_SliceLosPlanes(benchmark::State& state) {
  Case& c = fixture(0);
  const FrameResult& g = grid(c, static_cast<int>(state.range(0)));
  LosOptions lo;
  const LoopClock clock;
  for (auto _ : state) {
    for (const Section& s : g.sections) {
      benchmark::DoNotOptimize(slice_scene(*c.bvh, s.plane).slice.chains.data());
      try {
        benchmark::DoNotOptimize(detect_boundary_los(*c.bvh, s.plane, s.seed, lo).polygons.size());
      } catch (const RunError&) {
      }
    }
  }
  per_item(state, "ns_per_plane", clock, static_cast<double>(g.sections.size()));
  common_counters(state, c);
  state.counters["planes"] = static_cast<double>(g.sections.size());
}

void BM_LosRays(benchmark::State& state) {
  Case& c = fixture(0);
  const FrameResult& g = grid(c, 100);
  const int rays = static_cast<int>(state.range(0));
  const LoopClock clock;
  for (auto _ : state) benchmark::DoNotOptimize(los_all(c, g, rays));
  per_item(state, "ns_per_ray", clock, static_cast<double>(rays) * g.sections.size());
  common_counters(state, c);
  state.counters["rays"] = rays;
  state.counters["planes"] = static_cast<double>(g.sections.size());
}
}  // namespace

int main(int argc, char** argv) {
  // Single thread throughout, Embree's BVH build included (it would otherwise use every core through TBB).
  const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  // Registered size by size (not function by function), so a full run generates each phantom once.
  // Names are given without the argument: Google Benchmark appends "/<arg>" itself.
  using Fn = void (*)(benchmark::State&);
  const std::pair<const char*, Fn> per_size[] = {
      {"BM_Bvh", BM_Bvh}, {"BM_Slicing", BM_Slicing}, {"BM_Los", BM_Los}, {"BM_Gc", BM_Gc},
      {"BM_FrameLosTube", BM_FrameLosTube}};
  for (int t : {50000, 200000, 1000000, 4000000})
    for (const auto& [name, fn] : per_size)
      benchmark::RegisterBenchmark(name, fn)->Arg(t)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_SliceLosPlanes", BM_SliceLosPlanes)
      ->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_LosRays", BM_LosRays)
      ->Arg(256)->Arg(512)->Arg(1024)->Arg(2048)->Arg(4096)->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
