#pragma once
// PNG sequences of a moving tract: one picture per frame, one fixed camera and scale for all frames (fitted to the
// union of all frames' bounds), the frame's time in a corner, files frame_0000.png, frame_0001.png, ... that sort;
// optionally assembled into an H.264 mp4 by ffmpeg when it is installed.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <vtrecon/mesh/scene.hpp>
#include <vtrecon/viewer_offscreen/camera.hpp>
#include <vtrecon/viewer_offscreen/render_meshes.hpp>
#include <vtrecon/viewer_offscreen/render_scene.hpp>

namespace vtrecon {

struct SequenceOptions {
  std::filesystem::path out_dir;         // created if missing
  std::string prefix = "frame_";
  ViewPreset view = ViewPreset::lateral;
  std::optional<Camera> camera;          // explicit camera instead of the fitted preset
  bool orthographic = false;
  RenderOptions render;
  SceneStyle style;
  bool time_stamp = true;                // "t = 0.120 s" in the top left corner
  bool mp4 = false;                      // assemble <out_dir>/<prefix>sequence.mp4 (needs ffmpeg on PATH)
  double fps = 25.0;
};

struct SequenceResult {
  std::vector<std::filesystem::path> frames;
  std::optional<std::filesystem::path> mp4;  // set when the mp4 was written
  std::string mp4_message;                    // why there is no mp4 (ffmpeg missing or failed), else empty
  Camera camera;                              // the camera used for every frame
  double seconds_per_frame = 0.0;             // mean render + write time
};

// `times_s` empty (frame k at k / fps) or one time per scene. InputError for mismatched lengths or no scenes;
// a missing ffmpeg is not an error (reported in mp4_message) unless the mp4 was asked for and ffmpeg failed.
SequenceResult render_sequence(std::span<const Scene> scenes, std::span<const double> times_s,
                               const SequenceOptions& options);

// True when an `ffmpeg` executable is on PATH.
bool ffmpeg_available();

}  // namespace vtrecon
