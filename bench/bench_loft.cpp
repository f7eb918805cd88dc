// Lofting and certification time per frame on the default phantom (0.5 mm gaps, 1 mm overlaps, all side
// branches), sections cut exactly from the ground-truth cavity every 1 mm along the midline, so only the loft
// and the checks are timed. Single thread. Target (issue 5): <= 0.2 s per frame for the branching loft with checks.
#include <benchmark/benchmark.h>

#include <vtrecon/cavity/certify_surface.hpp>
#include <vtrecon/cavity/loft_branching.hpp>
#include <vtrecon/cavity/loft_tube.hpp>

#include "phantom_sections.hpp"

namespace {

using namespace vtrecon;

const std::vector<Section>& sections(bool branches) {
  static std::vector<Section> with, without;
  std::vector<Section>& s = branches ? with : without;
  if (s.empty()) {
    PhantomOptions o;
    o.gap_mm = 0.5;
    o.overlap_mm = 1.0;
    if (branches) o.branches = phantom_branch_names();
    s = test::phantom_sections(make_phantom(o), 1.0);
  }
  return s;
}

void BM_BranchingLoftWithChecks(benchmark::State& state) {
  const std::vector<Section>& s = sections(true);
  for (auto _ : state) {
    BranchingLoftResult r = loft_branching(s);  // certifies (self-intersections included)
    benchmark::DoNotOptimize(r.mesh.F.data());
    state.counters["faces"] = r.mesh.num_faces();
  }
  state.counters["sections"] = static_cast<double>(s.size());
}
BENCHMARK(BM_BranchingLoftWithChecks)->Unit(benchmark::kMillisecond);

void BM_BranchingLoftOnly(benchmark::State& state) {
  const std::vector<Section>& s = sections(true);
  BranchingLoftOptions o;
  o.certify = false;
  for (auto _ : state) benchmark::DoNotOptimize(loft_branching(s, o).mesh.F.data());
}
BENCHMARK(BM_BranchingLoftOnly)->Unit(benchmark::kMillisecond);

void BM_TubeLoftWithChecks(benchmark::State& state) {
  const std::vector<Section>& s = sections(false);
  TubeLoftOptions o;
  o.samples = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(loft_tube(s, o).mesh.F.data());
  state.counters["sections"] = static_cast<double>(s.size());
}
BENCHMARK(BM_TubeLoftWithChecks)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
