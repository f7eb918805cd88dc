#include <vtrecon/cavity/compare_frame_with_truth.hpp>
#include <vtrecon/cavity/load_ground_truth.hpp>
#include <vtrecon/mesh/io.hpp>

namespace vtrecon {

FrameTruth compare_frame_with_truth(const FrameResult& frame, const ReconstructOptions& options,
                                    const std::filesystem::path& scene_file, const std::string& truth_mesh,
                                    nlohmann::json& report) {
  FrameTruth truth;
  if (!truth_mesh.empty())
    truth.mesh = load_mesh(truth_mesh);
  else if (!options.ground_truth.empty())
    truth.mesh = load_ground_truth_cavity(scene_file.parent_path() / options.ground_truth,
                                          scene_file.string() + ": /reconstruction/ground_truth");
  if (!truth.mesh) return truth;
  CompareSectionsOptions co;
  co.window_radius_mm = options.window_radius_mm;
  truth.sections = compare_sections(frame.sections, *truth.mesh, co);
  report["sections_vs_truth"] = to_json(*truth.sections);
  return truth;
}

}  // namespace vtrecon
