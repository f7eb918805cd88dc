#pragma once
// A reconstructed frame against its ground-truth cavity, when it has one: the truth mesh a reconstruction is
// compared with, and the frame's sections compared with the truth cut by the same planes (what `vtrecon
// reconstruct` reports as "sections_vs_truth" and draws as the reference area function).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vtrecon/cavity/compare_sections.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct FrameTruth {
  std::optional<TriMesh> mesh;                 // the ground-truth cavity (mm); empty when there is none
  std::optional<SectionsComparison> sections;  // the frame's sections against it; set whenever `mesh` is
};

// The truth is `truth_mesh` (any mesh file) when not empty, else the ground_truth.json named by the scene's
// /reconstruction/ground_truth (options.ground_truth, relative to `scene_file`; load_ground_truth.hpp), else none.
// With a truth, the frame's sections are compared with it in a window of options.window_radius_mm and the comparison
// is added to `report` as "sections_vs_truth". InputError when a named file cannot be read.
FrameTruth compare_frame_with_truth(const FrameResult& frame, const ReconstructOptions& options,
                                    const std::filesystem::path& scene_file, const std::string& truth_mesh,
                                    nlohmann::json& report);

}  // namespace vtrecon
