#include <vtrecon/cavity/write_frame_files.hpp>

#include <vtrecon/cavity/frame_outputs.hpp>
#include <vtrecon/cavity/remesh_surface.hpp>
#include <vtrecon/cavity/sections_file_json.hpp>
#include <vtrecon/cavity/stretch_report.hpp>
#include <vtrecon/mesh/append_meshes.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/is_closed_manifold.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon {

namespace fs = std::filesystem;

namespace {

// Isotropic remeshing keeps the labels and the rims between them and is certified again.
void remesh_certified(FrameResult& r, double edge_mm, const fs::path& out, nlohmann::json& report) {
  RemeshOptions rm;
  rm.target_edge_mm = edge_mm;
  RemeshResult rr = remesh_surface(r.surface, rm);
  report["remesh"] = {
      {"target_edge_mm", edge_mm}, {"faces", rr.mesh.num_faces()}, {"diagnostics", to_json(rr.diagnostics)}};
  r.surface = std::move(rr.mesh);
  save_mesh(r.surface, out / "cavity_remeshed.ply");
}

// One certified stretch: its file, and its comparisons with the truth (surface distances; volumes by sections when
// the truth is a closed lumen, an open reference tube having no area in its planes).
StretchFile write_stretch(const FrameResult& r, size_t k, double window_radius, const FrameTruth& truth,
                          bool truth_closed, const fs::path& out, nlohmann::json& j) {
  const Stretch& st = r.stretches[k];
  const PlaneRun run{st.first_plane, st.last_plane};
  StretchFile written;
  written.index = k;
  written.file = "cavity_stretch_" + std::to_string(k) + ".ply";
  save_mesh(st.surface, out / written.file);
  j["file"] = written.file;
  if (truth.mesh) {
    written.vs_truth = compare_stretch(st.surface, *truth.mesh, r.sections, run, window_radius);
    j["vs_truth"] = to_json(*written.vs_truth);
  }
  if (!truth_closed || !truth.sections) return written;
  written.volume = compare_stretch_volume(r.sections, *truth.sections, run, st.certification->check.volume);
  if (written.volume) j["volume"] = to_json(*written.volume);
  return written;
}

}  // namespace

void write_frame_tables(const FrameResult& r, const std::vector<std::string>& names, const fs::path& out) {
  write_file_atomic(out / "sections.json",
                    [&](std::ostream& o) { o << sections_file_json(r.sections, names).dump(1) << '\n'; });
  write_file_atomic(out / "area_function.csv",
                    [&](std::ostream& o) { o << area_function_csv(area_function_rows(r.sections)); });
}

FrameSurfaceFiles write_frame_surface(FrameResult& r, const FrameTruth& truth, double remesh_edge_mm,
                                      const fs::path& out, nlohmann::json& report) {
  FrameSurfaceFiles files;
  if (!r.certification) return files;
  if (!r.certification->certified()) {
    for (const std::string& p : r.certification->problems) files.problems += (files.problems.empty() ? "" : "; ") + p;
    return files;
  }
  for (const char* f : {"cavity.ply", "cavity.stl", "cavity.vtp", "cavity.obj"}) save_mesh(r.surface, out / f);
  files.written = true;
  if (truth.mesh) {
    files.vs_truth = compare_surfaces(r.surface, *truth.mesh);
    report["surface_vs_truth"] = to_json(*files.vs_truth);
  }
  if (remesh_edge_mm > 0) remesh_certified(r, remesh_edge_mm, out, report);
  return files;
}

FrameStretchFiles write_frame_stretches(const FrameResult& r, const FrameTruth& truth, double window_radius,
                                        const fs::path& out, nlohmann::json& report) {
  const bool truth_closed = truth.mesh && is_closed_manifold(*truth.mesh);
  FrameStretchFiles files;
  nlohmann::json stretches = nlohmann::json::array();
  std::vector<const TriMesh*> certified;
  for (size_t k = 0; k < r.stretches.size(); ++k) {
    const Stretch& st = r.stretches[k];
    nlohmann::json j = stretch_report_json(st, k, static_cast<int>(k) == r.longest_stretch);
    if (st.certified()) {
      files.written.push_back(write_stretch(r, k, window_radius, truth, truth_closed, out, j));
      certified.push_back(&st.surface);
    }
    stretches.push_back(j);
  }
  files.all = append_meshes(certified, "cavity_stretches");
  if (files.all.num_faces() > 0) save_mesh(files.all, out / "cavity_stretches.ply");
  report["stretches"] = stretches;
  return files;
}

}  // namespace vtrecon
