// Time per frame of the off-screen renderer: one phantom frame (render only, and render + PNG), a 30-frame phantom
// sequence to PNGs, and the real Badin articulators. Run: build-*/bench/bench_render
#include <benchmark/benchmark.h>

#include <filesystem>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/viewer_offscreen/render_scene.hpp>
#include <vtrecon/viewer_offscreen/render_sequence.hpp>

using namespace vtrecon;

namespace {

const std::vector<Scene>& phantom_frames() {
  static const std::vector<Scene> frames = [] {
    std::vector<Scene> f;
    make_phantom_sequence({}, area_function_preset("a"), area_function_preset("i"), 30,
                          [&](int, const PhantomResult& r) { f.push_back(r.scene); });
    return f;
  }();
  return frames;
}

long triangles(const Scene& s) {
  long n = 0;
  for (const Articulator& a : s.articulators) n += a.mesh.num_faces();
  return n;
}

// Args: width, height, supersampling factor.
void BM_RenderPhantomFrame(benchmark::State& state) {
  const Scene& s = phantom_frames().front();
  RenderOptions o;
  o.width = static_cast<int>(state.range(0));
  o.height = static_cast<int>(state.range(1));
  o.supersample = static_cast<int>(state.range(2));
  const Camera c = fit_camera(ViewPreset::lateral, scene_bounds(s, nullptr), anatomical_frame(s.landmarks),
                              double(o.width) / o.height);
  SceneStyle style;
  style.articulator_opacity = 0.5;
  const RenderInput in = scene_render_input(s, nullptr, {}, {}, style);
  OffscreenRenderer r;
  for (auto _ : state) benchmark::DoNotOptimize(r.render(in, c, o).image.rgb.data());
  state.counters["triangles"] = static_cast<double>(triangles(s));
  state.counters["s_per_frame"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
// llvmpipe rasterises on worker threads: wall-clock time is the time per frame, not the main thread's CPU time.
BENCHMARK(BM_RenderPhantomFrame)->Args({800, 600, 1})->Args({800, 600, 3})->Args({1600, 1200, 3})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole 30-frame sequence: render, time stamp, PNG write per frame.
void BM_RenderPhantomSequence30(benchmark::State& state) {
  const auto& frames = phantom_frames();
  SequenceOptions o;
  o.out_dir = std::filesystem::temp_directory_path() / "vtrecon_bench_render_sequence";
  o.render.width = 800;
  o.render.height = 600;
  o.style.articulator_opacity = 0.5;
  double spf = 0;
  for (auto _ : state) spf = render_sequence(frames, {}, o).seconds_per_frame;
  std::filesystem::remove_all(o.out_dir);
  state.counters["frames"] = static_cast<double>(frames.size());
  state.counters["s_per_frame"] = spf;
}
BENCHMARK(BM_RenderPhantomSequence30)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

void BM_RenderBadin(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::path(VTRECON_SHARED_DIR) / "meshes/artisynth-badin";
  if (!std::filesystem::exists(dir)) {
    state.SkipWithError("../shared is absent");
    return;
  }
  Scene s;
  for (const char* n : {"tongue", "mandible", "maxilla", "velum", "pharynx", "larynx", "hyoid", "lips"}) {
    Articulator a;
    a.name = n;
    a.role = role_from_name(n).value_or(Role::other);
    a.mesh = load_mesh(dir / (std::string(n) + ".obj"));
    s.articulators.push_back(std::move(a));
  }
  RenderOptions o;
  o.width = 1600;
  o.height = 1200;
  SceneStyle style;
  style.articulator_opacity = 0.4;
  const RenderInput in = scene_render_input(s, nullptr, {}, {}, style);
  const Camera c = fit_camera(ViewPreset::lateral, scene_bounds(s, nullptr), {}, 4.0 / 3.0);
  OffscreenRenderer r;
  for (auto _ : state) benchmark::DoNotOptimize(r.render(in, c, o).image.rgb.data());
  state.counters["triangles"] = static_cast<double>(triangles(s));
}
BENCHMARK(BM_RenderBadin)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
