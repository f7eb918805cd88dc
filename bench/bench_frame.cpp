// Frame-level cost and how it scales (issue 9): reconstruct_frame on the default phantom (0.5 mm gaps, 1 mm
// overlaps, all side branches) against the number of planes (25..200, by the spacing) and, for LoS, the rays per
// plane (256..4096). The BVH is built once outside the timed loop: its cost is BM_SceneBvh below. Tube
// loft, so every configuration produces a surface. Single thread. Targets: near-linear in planes and rays.
#include <benchmark/benchmark.h>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>

namespace {

using namespace vtrecon;

struct Fixture {
  PhantomResult phantom;
  EmbreeScene bvh;
  double length = 0;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    PhantomOptions o;
    o.gap_mm = 0.5;
    o.overlap_mm = 1.0;
    o.branches = phantom_branch_names();
    PhantomResult p = make_phantom(o);
    EmbreeScene bvh = build_scene_bvh(p.scene);
    double length = 0;
    const auto& m = p.scene.landmarks.midline;
    for (size_t i = 1; i < m.size(); ++i) length += (m[i] - m[i - 1]).norm();
    return Fixture{std::move(p), std::move(bvh), length};
  }();
  return f;
}

ReconstructOptions options(BoundaryMethod method, int planes, int rays) {
  ReconstructOptions o;
  o.method = method;
  o.loft = LoftMethod::tube;
  o.spacing_mm = fixture().length / planes;
  o.los.rays = rays;
  return o;
}

void run_frame(benchmark::State& state, const ReconstructOptions& o) {
  const Fixture& f = fixture();
  size_t planes = 0, leaked = 0;
  for (auto _ : state) {
    FrameResult r = reconstruct_frame(f.phantom.scene, f.bvh, o);
    benchmark::DoNotOptimize(r.surface.F.data());
    planes = r.sections.size();
    leaked = r.leaked_planes.size();
  }
  state.counters["planes"] = static_cast<double>(planes);
  state.counters["leaked"] = static_cast<double>(leaked);
  state.counters["planes_per_s"] =
      benchmark::Counter(static_cast<double>(planes), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_SceneBvh(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    EmbreeScene bvh = build_scene_bvh(f.phantom.scene);
    benchmark::DoNotOptimize(bvh.num_triangles());
  }
  state.counters["triangles"] = f.bvh.num_triangles();
}
BENCHMARK(BM_SceneBvh)->Unit(benchmark::kMillisecond);

// Arguments: planes, rays per plane.
void BM_FrameLosTube(benchmark::State& state) {
  const int planes = static_cast<int>(state.range(0)), rays = static_cast<int>(state.range(1));
  run_frame(state, options(BoundaryMethod::los, planes, rays));
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(planes) * rays,
                                                    benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FrameLosTube)
    ->ArgsProduct({{25, 50, 100, 200}, {1024}})
    ->ArgsProduct({{100}, {256, 512, 2048, 4096}})
    ->Unit(benchmark::kMillisecond);

void BM_FrameGcTube(benchmark::State& state) {
  run_frame(state, options(BoundaryMethod::gc, static_cast<int>(state.range(0)), 1024));
}
BENCHMARK(BM_FrameGcTube)->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
