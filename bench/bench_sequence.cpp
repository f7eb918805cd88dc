// Frame-level parallelism (issue 9): reconstruct_sequence over a 30-frame /a/ -> /i/ phantom sequence (0.5 mm
// gaps, 1 mm overlaps, no side branches so every frame keeps its connectivity) on 1 and 2 threads. Each frame
// builds its own BVH (timed: it is part of the per-frame cost of a sequence). The phantom frames are generated once,
// outside the timed loop. Counter frames_per_s; the speed-up is the ratio of the 2- and 1-thread rates of a pair.
//  * BM_SequenceLosTube/threads: LoS (1024 rays), tube loft, 80 planes (a fixed count: the tract's length changes).
//  * BM_SequenceGcBranching/threads: GC, branching loft, 2 mm planes (the scene's defaults).
#include <benchmark/benchmark.h>

#include <vector>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/reconstruct_sequence.hpp>

namespace {

using namespace vtrecon;

constexpr int kFrames = 30;

const std::vector<Scene>& scenes() {
  static const std::vector<Scene> s = [] {
    std::vector<Scene> out;
    PhantomOptions o;
    o.gap_mm = 0.5;
    o.overlap_mm = 1.0;
    make_phantom_sequence(o, area_function_preset("a"), area_function_preset("i"), kFrames,
                          [&](int, const PhantomResult& r) { out.push_back(r.scene); });
    return out;
  }();
  return s;
}

void run(benchmark::State& state, const ReconstructOptions& ro) {
  const std::vector<Scene>& s = scenes();
  SequenceOptions so;
  so.threads = static_cast<int>(state.range(0));
  int failed = 0, certified = 0, threads = 0;
  double bvh = 0;
  for (auto _ : state) {
    const SequenceResult r = reconstruct_sequence(s, ro, so);
    failed = static_cast<int>(r.failed_frames.size());
    threads = r.threads;
    certified = 0;
    bvh = 0;
    for (const SequenceFrame& f : r.frames) {
      certified += f.result.certification && f.result.certification->certified();
      bvh += f.bvh_seconds;
    }
  }
  state.counters["threads"] = threads;
  state.counters["frames"] = kFrames;
  state.counters["failed"] = failed;
  state.counters["certified"] = certified;
  state.counters["bvh_ms_per_frame"] = 1e3 * bvh / kFrames;
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(kFrames), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_SequenceLosTube(benchmark::State& state) {
  ReconstructOptions o;
  o.method = BoundaryMethod::los;
  o.loft = LoftMethod::tube;
  o.planes = 80;
  run(state, o);
}
// Real time: the work runs on the arena's threads, not only on the benchmark's own.
BENCHMARK(BM_SequenceLosTube)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_SequenceGcBranching(benchmark::State& state) {
  ReconstructOptions o;
  o.method = BoundaryMethod::gc;
  o.loft = LoftMethod::branching;
  o.spacing_mm = 2.0;
  run(state, o);
}
BENCHMARK(BM_SequenceGcBranching)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
