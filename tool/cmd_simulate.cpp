// vtrecon simulate CONFIG --out DIR: muscle activations through the FEM tongue, one Badin scene per frame
// (see docs/biomech.md).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "progress.hpp"
#include <vtrecon/biomech/simulate_sequence.hpp>
#include <vtrecon/error.hpp>

namespace vtrecon::tool {

namespace {

struct SimulateArgs {
  std::string config, out;
  int frames = 0;
};

int run_simulate(const SimulateArgs& a) {
  const SimulationConfig cfg = read_simulation_config(a.config);
  ProgressBar bar("simulate");
  SimulateOptions o;
  o.frames = a.frames;
  o.progress = [&](double f) { bar.update(f); };
  const SimulateSummary s = simulate_sequence(cfg, a.out, o);
  bar.finish();
  std::printf("frames %d, converged %d, max penetration %.3f mm, max |volume change| %.3f %%, %.1f s\n", s.frames,
              s.converged, s.max_penetration_mm, s.max_volume_change_percent, s.seconds);
  std::printf("jaw axis through (%.2f, %.2f, %.2f) mm, direction (%.4f, %.4f, %.4f)\n", s.jaw_axis_point[0],
              s.jaw_axis_point[1], s.jaw_axis_point[2], s.jaw_axis_direction[0], s.jaw_axis_direction[1],
              s.jaw_axis_direction[2]);
  std::printf("wrote %s/sequence.json, %s/simulation.json, %s/frames/NNNN/scene.json\n", a.out.c_str(), a.out.c_str(),
              a.out.c_str());
  if (s.converged < s.frames) spdlog::warn("{} of {} frames did not converge (see simulation.json)", s.frames - s.converged, s.frames);
  return 0;
}

}  // namespace

void register_simulate(CLI::App& app, Action& action) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Muscle-driven FEM tongue and kinematic jaw in the Badin scene: a config JSON of muscle activations (presets "
      "/i/, /a/, keyframes) in, one scene per frame out (frames/NNNN/scene.json), with sequence.json and "
      "simulation.json. Example: vtrecon simulate meshes/artisynth_badin/simulate_i.json --out out/i --frames 5");
  sub->add_option("config", args->config, "Simulation config JSON (docs/biomech.md)")->required();
  sub->add_option("--out", args->out, "Output folder")->required();
  sub->add_option("--frames", args->frames, "Number of frames, evenly spaced from the first to the last keyframe "
                                            "(default: one per keyframe)")
      ->check(CLI::NonNegativeNumber);
  sub->callback([args, &action] { action = [args] { return run_simulate(*args); }; });
}

}  // namespace vtrecon::tool
