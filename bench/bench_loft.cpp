// Lofting and certification time per frame on the default phantom (0.5 mm gaps, 1 mm overlaps, all side
// branches), sections cut exactly from the ground-truth cavity every 1 mm along the midline, so only the loft
// and the checks are timed (the refined case: 2 mm sections plus planes inserted at events, cut from the truth).
// Single thread. Target (issue 5): <= 0.2 s per frame for the branching loft with checks.
#include <benchmark/benchmark.h>

#include <optional>

#include <vtrecon/cavity/certify_surface.hpp>
#include <vtrecon/cavity/loft_branching.hpp>
#include <vtrecon/cavity/loft_tube.hpp>
#include <vtrecon/cavity/refine_sections.hpp>

#include "phantom_sections.hpp"

namespace {

using namespace vtrecon;

const PhantomResult& phantom(bool branches) {
  static std::optional<PhantomResult> with, without;
  std::optional<PhantomResult>& p = branches ? with : without;
  if (!p) {
    PhantomOptions o;
    o.gap_mm = 0.5;
    o.overlap_mm = 1.0;
    if (branches) o.branches = phantom_branch_names();
    p = make_phantom(o);
  }
  return *p;
}

const std::vector<Section>& sections(bool branches) {
  static std::vector<Section> with, without;
  std::vector<Section>& s = branches ? with : without;
  if (s.empty()) s = test::phantom_sections(phantom(branches), 1.0);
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

// Adaptive planes at events (refine_sections) on exact sections 2 mm apart, the inserted planes cut from the truth,
// then the branching loft with certification: the issue-5 surface without the cost of boundary detection.
void BM_RefinedBranchingLoftWithChecks(benchmark::State& state) {
  const PhantomResult& ph = phantom(true);
  const std::vector<Section> s = test::phantom_sections(ph, 2.0);
  const MeshView view{ph.cavity.V.data(), ph.cavity.num_vertices(), ph.cavity.F.data(), ph.cavity.num_faces()};
  const DetectSectionFn exact = [&](const Plane& plane, const Section&) {
    return test::section_from_slice(slice_mesh(view, plane).slice, 0.0);
  };
  for (auto _ : state) {
    const RefineSectionsResult refined = refine_sections(s, exact);
    BranchingLoftResult r = loft_branching(refined.sections);
    benchmark::DoNotOptimize(r.mesh.F.data());
    state.counters["inserted"] = refined.diagnostics.inserted_planes;
    state.counters["faces"] = r.mesh.num_faces();
  }
  state.counters["sections"] = static_cast<double>(s.size());
}
BENCHMARK(BM_RefinedBranchingLoftWithChecks)->Unit(benchmark::kMillisecond);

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
