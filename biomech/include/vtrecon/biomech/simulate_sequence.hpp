#pragma once
// `vtrecon simulate`: a keyframed activation sequence through the FEM tongue, written as one scene per frame.
// Output folder:
//   frames/NNNN/scene.json   the Badin scene with the deformed tongue and the moved mandible (meshes of fixed
//                            connectivity, frames/NNNN/tongue.obj and mandible.obj); the other articulators are
//                            referenced (paths relative to the frame's folder), not copied
//   sequence.json            the frames with their times
//   simulation.json          per frame: Newton iterations, residual, volume, penetration, muscle forces
// Frames are solved in order, each from the previous frame's solution (continuation from it when Newton fails); a
// frame that does not converge is reported (converged: false) and the sequence goes on.
#include <filesystem>
#include <functional>

#include <vtrecon/biomech/simulation_config.hpp>

namespace vtrecon {

struct SimulateOptions {
  int frames = 0;                          // 0: one frame per keyframe; else frames evenly spaced first..last
  std::function<void(double)> progress;    // fraction of frames done
};

struct SimulateSummary {
  int frames = 0, converged = 0;
  double max_penetration_mm = 0, max_volume_change_percent = 0, seconds = 0;
  double jaw_axis_point[3] = {0, 0, 0}, jaw_axis_direction[3] = {0, 0, 0};
};

SimulateSummary simulate_sequence(const SimulationConfig& config, const std::filesystem::path& out_dir,
                                  const SimulateOptions& options = {});

}  // namespace vtrecon
