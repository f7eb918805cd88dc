#pragma once
// The `vtrecon simulate` configuration: which model, which scene, and the muscle activations over time.
//
//   {
//     "fem_dir": "../../shared/meshes/artisynth-fem",        // relative to the config file
//     "scene": "../meshes/artisynth_badin/scene.json",       // the Badin scene (tongue surface, obstacles)
//     "jaw_deg": 0,                                           // default opening for keyframes without one
//     "preset": "/i/", "muscles": {"SL": 0.5},                // a single target (when there are no keyframes)
//     "keyframes": [{"time_s": 0, "preset": "rest"},
//                   {"time_s": 0.2, "preset": "/a/", "muscles": {"GGP": 0.2}, "jaw_deg": 10}],
//     "material": {"c10_Pa": 1037, "c20_Pa": 486, "bulk_Pa": 103700, "max_stiffening": 10},
//     "contact": {"enabled": true, "stiffness_N_per_mm": 20}
//   }
// Muscle names: a group (GGP, GGM, GGA, STY, HG, MH, GH, VERT, TRANS, IL, SL) sets both sides, NAME_L / NAME_R
// one side. A keyframe's preset is applied first, then its `muscles` override single entries. Without keyframes
// the sequence is rest (time 0) -> the top-level target (time 1). Activations are interpolated linearly between
// keyframes (the thesis' MAP interpolation).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <vtrecon/biomech/tongue_simulation.hpp>

namespace vtrecon {

struct Keyframe {
  double time_s = 0;
  std::map<std::string, double> muscles;  // as written (group or side names), preset already expanded
  double jaw_deg = 0;
  std::string json_path;                  // e.g. "/keyframes/1", for messages
};

struct SimulationConfig {
  std::filesystem::path file;             // the config file
  std::filesystem::path fem_dir, scene;   // resolved against the config file's folder
  std::vector<Keyframe> keyframes;        // sorted by time, at least one
  TongueSimulationOptions options;
};

// Built-in activation presets of the thesis (eq. 11.1): "/i/" GGP 1.0 + SL 0.3, "/a/" HG 0.7 + GGA 0.7, "rest".
std::map<std::string, double> activation_preset(const std::string& name);

// Reads and validates the file. InputError "<file>:<line>: <json path>: found ..., expected ..." for unknown keys,
// wrong types, activations outside 0..1, unknown presets, keyframe times not increasing.
SimulationConfig read_simulation_config(const std::filesystem::path& file);

// Per-model-muscle activations of a keyframe. InputError naming the config file, line and JSON path for a muscle
// name that is not in the model.
TongueState resolve_keyframe(const SimulationConfig& config, const Keyframe& k, const TongueModel& model);

// The state at time t (linear interpolation between the resolved keyframes; constant outside).
TongueState interpolate_keyframes(const std::vector<double>& times, const std::vector<TongueState>& states, double t);

// Line (1-based) of the value at a JSON pointer ("/keyframes/1/muscles/GGX") in JSON text, 0 when not found.
int json_line_of(const std::string& text, const std::string& pointer);

}  // namespace vtrecon
