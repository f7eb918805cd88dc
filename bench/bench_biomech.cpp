// One quasi-static tongue frame solved from the previous frame's solution (a keyframed /i/ transition in 20
// frames: the step between two frames), with and without contact. Speed only; correctness is in tests/biomech.
#include <benchmark/benchmark.h>

#include <vtrecon/biomech/simulation_config.hpp>
#include <vtrecon/biomech/tongue_simulation.hpp>
#include <vtrecon/mesh/io.hpp>

#include "test_paths.hpp"

using namespace vtrecon;

static void BM_TongueFrameFromPrevious(benchmark::State& st) {
  const auto shared = vtrecon::test::shared_dir() / "meshes";
  TongueModelFiles files;
  files.directory = shared / "artisynth-fem";
  files.surface = shared / "artisynth-badin" / "tongue.obj";
  std::vector<TriMesh> obstacles;
  for (const char* n : {"mandible", "maxilla", "velum", "pharynx"})
    obstacles.push_back(load_mesh(shared / "artisynth-badin" / (std::string(n) + ".obj")));
  TongueSimulationOptions o;
  o.contact = st.range(0) != 0;
  TongueSimulation sim(load_tongue_model(files), obstacles, 0, o);
  TongueState target = sim.rest_state();
  for (size_t k = 0; k < sim.model().muscles.size(); ++k) {
    if (sim.model().muscles[k].group == "GGP") target.activation[k] = 1.0;
    if (sim.model().muscles[k].group == "SL") target.activation[k] = 0.3;
  }
  const std::vector<TongueState> keys{sim.rest_state(), target};
  // Frames 9 and 10 of 20 (mid-transition).
  const TongueState s9 = interpolate_keyframes({0, 1}, keys, 9 / 19.0), s10 = interpolate_keyframes({0, 1}, keys, 10 / 19.0);
  const TongueFrame prev = sim.solve(s9);
  int it = 0;
  for (auto _ : st) {
    const TongueFrame f = sim.solve(s10, prev.positions, s9);
    it = f.newton_iterations;
    benchmark::DoNotOptimize(f.positions.data());
  }
  st.counters["newton_iterations"] = it;
}
BENCHMARK(BM_TongueFrameFromPrevious)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
