#pragma once
// `vtrecon sequence`: the stages of a sequence run, each in its own file.
//   surface (sequence_frames.cpp): every frame reconstructed (reconstruct_sequence over TBB), its certified surface
//     and area function written to frames/frame_NNNN/ as soon as it and all earlier frames are done;
//   volume (sequence_volume.cpp): one tet mesh of the first good frame, deformed frame by frame (TetDeformer);
//   series (sequence_series.cpp): area_functions.csv, heat map, formants.csv and tracks, utterance.wav, report;
//   movie (sequence_movie.cpp): PNG frames (and an mp4 when ffmpeg is on PATH).
// Every later stage reads what the earlier ones wrote (never in-memory copies), so a resumed run computes from the
// same bytes as an uninterrupted one.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <vtrecon/mesh/deform_tet_mesh.hpp>
#include <vtrecon/mesh/sequence_io.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>

#include "sequence_manifest.hpp"

namespace vtrecon::tool {

struct SequenceRunOptions {
  std::filesystem::path sequence_file, out;
  int threads = 1;
  bool resume = false, volume = false, render = false, acoustics = false;
  VolumeMeshOptions volume_mesh;
  TetDeformOptions deform;
  int render_width = 960, render_height = 540;  // pixels of each movie frame's 3D view
  double fps = 10.0;                            // of the mp4
  // Wall-clock seconds per frame of the surface stage (SequenceOptions::frame_time_limit_s), 0 = none. Not part of
  // the run's identity: a resume with another limit retries the frames that ran out and keeps the others.
  double frame_timeout_s = 0;
};

// What the surface stage knows of a frame (from this run or the manifest).
struct FrameState {
  int index = 0;
  double time_s = 0;
  bool ok = false;
  bool resumed = false;
  std::string error;
  nlohmann::json info;       // the manifest's summary of the frame
};

std::string frame_dir(int frame);  // "frames/frame_0007"

// Stage 1. Returns one state per frame.
std::vector<FrameState> run_surface_stage(const SequenceDescription& seq, const SequenceRunOptions& o,
                                          RunManifest& manifest);
// Stage 2. Returns the volume part of the report.
nlohmann::json run_volume_stage(const std::vector<FrameState>& frames, const SequenceRunOptions& o,
                                RunManifest& manifest);
// Stage 3. Writes the series files and returns their part of the report.
nlohmann::json run_series_stage(const std::vector<FrameState>& frames, const SequenceRunOptions& o,
                                RunManifest& manifest);
// Stage 4.
nlohmann::json run_movie_stage(const SequenceDescription& seq, const std::vector<FrameState>& frames,
                               const SequenceRunOptions& o);

int run_sequence(const SequenceRunOptions& o);

}  // namespace vtrecon::tool
