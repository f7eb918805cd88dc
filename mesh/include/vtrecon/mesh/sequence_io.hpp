#pragma once
// Sequence files (JSON, schema docs/sequence.schema.json): the frames of a moving tract, each with its time in
// seconds and either its own scene file or one base scene with per-frame replacement meshes and/or transforms of
// named articulators. Paths are relative to the sequence file's folder. `vtrecon phantom --from --to --frames`
// writes one; `vtrecon sequence` reads it.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

struct SequenceFrameSpec {
  double time_s = 0;                                   // strictly increasing over the frames
  std::filesystem::path scene;                         // resolved scene file; empty: the base scene
  std::map<std::string, std::filesystem::path> meshes; // articulator name -> replacement mesh file (resolved)
  std::map<std::string, Eigen::Matrix4d> transforms;   // articulator name -> transform replacing the scene's (mm)
};

struct SequenceDescription {
  std::filesystem::path source;        // the sequence file (empty when built in memory)
  std::string name;
  std::filesystem::path base_scene;    // resolved; required when a frame has no scene of its own
  // Merged (JSON merge patch) over every frame's scene "reconstruction" object: e.g. {"loft": "tube", "planes": 80}
  // so that every frame has the same plane count and hence the same surface connectivity.
  nlohmann::json reconstruction = nlohmann::json::object();
  std::vector<SequenceFrameSpec> frames;
};

// Reads and validates the sequence (not the scenes). InputError naming the file, the JSON path, what was found and
// what was expected: unknown keys, no frames, times not finite or not increasing, a frame with neither a scene nor a
// base scene, scene and meshes in one frame.
SequenceDescription read_sequence(const std::filesystem::path& json_file);

// Loads frame k's scene: its scene file, or the base scene with the frame's meshes and transforms applied, and the
// sequence's reconstruction merged in. InputError (naming the sequence file and the frame) for k out of range, an
// articulator name the scene lacks, or any error of the scene or its meshes.
Scene load_sequence_frame(const SequenceDescription& sequence, int k);

// Writes the sequence (paths relative to the file's folder), atomically.
void save_sequence(const SequenceDescription& sequence, const std::filesystem::path& json_file);

}  // namespace vtrecon
