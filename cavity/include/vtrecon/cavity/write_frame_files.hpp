#pragma once
// The files `vtrecon reconstruct` writes for one reconstructed frame besides report.json (docs/outputs.md), each
// with its part of report.json: the tables, the certified surface (with its comparison to the ground truth and an
// optional remeshing), and every certified stretch. File and key names are part of the output contract.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>
#include <vtrecon/cavity/compare_frame_with_truth.hpp>
#include <vtrecon/cavity/compare_stretch_volume.hpp>
#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/find_stretches.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>

namespace vtrecon {

// sections.json (sections_file_json.hpp, the articulators named in scene order) and area_function.csv
// (frame_outputs.hpp) in `dir`, each written atomically.
void write_frame_tables(const FrameResult& frame, const std::vector<std::string>& articulator_names,
                        const std::filesystem::path& dir);

struct FrameSurfaceFiles {
  bool written = false;  // the surface was certified: cavity.ply, .stl, .vtp and .obj are in `dir`
  std::string problems;  // why the lofted surface failed certification ("; "-joined); empty otherwise
  std::optional<SurfaceComparison> vs_truth;  // the written surface against the truth's mesh, when there is one
};

// When frame.certification says certified: writes cavity.ply, cavity.stl, cavity.vtp and cavity.obj (labels in
// PLY, VTP and OBJ groups), compares the surface with truth.mesh ("surface_vs_truth"), and, with
// remesh_edge_mm > 0, remeshes it isotropically to that edge length (remesh_surface.hpp: labels and the rims
// between them kept), writes cavity_remeshed.ply, adds "remesh" {target_edge_mm, faces, diagnostics} and replaces
// frame.surface by the remeshed one. Nothing is written for a surface that was not lofted or not certified.
FrameSurfaceFiles write_frame_surface(FrameResult& frame, const FrameTruth& truth, double remesh_edge_mm,
                                      const std::filesystem::path& dir, nlohmann::json& report);

struct StretchFile {
  std::size_t index = 0;                          // into FrameResult::stretches
  std::string file;                               // cavity_stretch_<index>.ply
  std::optional<StretchComparison> vs_truth;      // when there is a truth mesh
  std::optional<StretchVolumeComparison> volume;  // when the truth is a closed lumen (volumes by sections)
};

struct FrameStretchFiles {
  std::vector<StretchFile> written;  // the certified stretches, in grid order
  TriMesh all;                       // all of them as one multi-component mesh "cavity_stretches" (may be empty)
};

// Every stretch's record in report["stretches"] (stretch_report.hpp); each certified one written as
// cavity_stretch_<k>.ply with "file", its comparison with truth.mesh ("vs_truth", in a window of window_radius_mm)
// and, when the truth is a closed manifold, its volume by sections against the truth's ("volume",
// compare_stretch_volume.hpp); all certified ones together as cavity_stretches.ply when there is any. A stretch
// that failed certification is reported with its reason and never written.
FrameStretchFiles write_frame_stretches(const FrameResult& frame, const FrameTruth& truth, double window_radius_mm,
                                        const std::filesystem::path& dir, nlohmann::json& report);

}  // namespace vtrecon
