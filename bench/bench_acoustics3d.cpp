// 3D Helmholtz speed on the default cavity (the ~77k-tet cavity.msh of scripts/run.sh, or $VTRECON_CAVITY_MSH):
// one frequency (assembled system, one factorisation + solve), a 500-frequency sweep to 10 kHz on 2 TBB threads,
// and the modal path with 20 lossless modes (Spectra shift-invert), each with linear (arg 1) and quadratic (arg 2)
// elements. Targets (issue 18, linear): one frequency <= 0.5 s, 500 frequencies <= 2 min, 20 modes <= 20 s.
// Zero outlet, impedance walls (the defaults of `vtrecon acoustics3d`).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include <vtrecon/acoustics/helmholtz_modes.hpp>
#include <vtrecon/acoustics/helmholtz_solver.hpp>
#include <vtrecon/mesh/read_tet_mesh.hpp>

using namespace vtrecon;
using namespace vtrecon::acoustics;

namespace {

std::filesystem::path cavity_file() {
  if (const char* p = std::getenv("VTRECON_CAVITY_MSH")) return p;
  return std::filesystem::path(VTRECON_SOURCE_DIR) / "results/default/cavity.msh";
}

const HelmholtzSystem* system_of_order(int order) {
  static std::map<int, HelmholtzSystem> systems;
  if (!std::filesystem::exists(cavity_file())) return nullptr;
  auto it = systems.find(order);
  if (it == systems.end()) {
    Helmholtz3dOptions o;
    o.threads = 2;
    it = systems.emplace(order, build_helmholtz_system(make_acoustic_mesh(read_tet_mesh(cavity_file()), {order}), o))
             .first;
  }
  return &it->second;
}

void counters(benchmark::State& state, const HelmholtzSystem& s) {
  state.counters["tets"] = s.mesh.num_elements();
  state.counters["nodes"] = s.mesh.num_nodes();
}

void BM_Assemble(benchmark::State& state) {
  if (!std::filesystem::exists(cavity_file())) return state.SkipWithError("no cavity.msh: run scripts/run.sh");
  const AcousticMesh m = make_acoustic_mesh(read_tet_mesh(cavity_file()), {static_cast<int>(state.range(0))});
  for (auto _ : state) benchmark::DoNotOptimize(assemble_helmholtz(m));
  state.counters["nodes"] = m.num_nodes();
}
BENCHMARK(BM_Assemble)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1);

void BM_OneFrequency(benchmark::State& state) {
  const HelmholtzSystem* s = system_of_order(static_cast<int>(state.range(0)));
  if (!s) return state.SkipWithError("no cavity.msh: run scripts/run.sh");
  for (auto _ : state) benchmark::DoNotOptimize(solve_pressure(*s, 1000.0));
  counters(state, *s);
}
BENCHMARK(BM_OneFrequency)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(2);

void BM_Sweep500(benchmark::State& state) {
  const HelmholtzSystem* s = system_of_order(static_cast<int>(state.range(0)));
  if (!s) return state.SkipWithError("no cavity.msh: run scripts/run.sh");
  std::vector<double> f;
  for (int i = 1; i <= 500; ++i) f.push_back(20.0 * i);
  for (auto _ : state) benchmark::DoNotOptimize(sweep_frequencies(*s, f));
  counters(state, *s);
  state.counters["threads"] = 2;
}
BENCHMARK(BM_Sweep500)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_Modal20(benchmark::State& state) {
  const HelmholtzSystem* s = system_of_order(static_cast<int>(state.range(0)));
  if (!s) return state.SkipWithError("no cavity.msh: run scripts/run.sh");
  ModalOptions o;
  o.count = 20;
  double f20 = 0;
  for (auto _ : state) f20 = compute_modes(*s, o).frequency.back();
  counters(state, *s);
  state.counters["f20_Hz"] = f20;
}
BENCHMARK(BM_Modal20)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
BENCHMARK_MAIN();
