// vtrecon sequence, stage 2: the deforming tetrahedral mesh. The first good frame is meshed once (Mesh_3); every
// later frame moves that mesh's nodes onto its surface (TetDeformer: boundary nodes by their barycentric map,
// interior nodes by the stiffened harmonic extension). A frame whose deformed mesh falls below the quality bound is
// remeshed and becomes the reference of the frames after it (a reported event).
#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>
#include <sstream>

#include "progress.hpp"
#include "sequence_run.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/read_tet_mesh.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>
#include <vtrecon/mesh/write_tet_mesh.hpp>

namespace vtrecon::tool {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string volume_file(const char* stem, int frame, const char* ext) {
  return std::string("volume/") + stem + "_" + frame_key(frame) + ext;
}

class VolumeStage {
 public:
  VolumeStage(const std::vector<FrameState>& frames, const SequenceRunOptions& o, RunManifest& m)
      : frames_(frames), o_(o), manifest_(m) {}
  json run();

 private:
  TriMesh surface_of(int k) const { return load_mesh(o_.out / frame_dir(k) / "cavity.ply"); }
  void make_reference(int k, const TriMesh& surface, std::vector<std::string>& files);
  void use_reference(int r);
  json deform_frame(const FrameState& st, std::vector<std::string>& files);
  void write_outputs(const json& per_frame);

  const std::vector<FrameState>& frames_;
  const SequenceRunOptions& o_;
  RunManifest& manifest_;
  std::optional<TetDeformer> deformer_;
  int ref_ = -1;               // frame whose mesh the deformer holds (or the manifest says is current)
  int prev_frame_ = -1, prev_ref_ = -1;
  std::optional<MatrixX3d> prev_nodes_;
  json events_ = json::array();
  double mesh_seconds_ = 0;
};

// Meshes frame k and makes it the reference; the deformer is built from the mesh as read back from its file, so a
// resumed run (which can only read the file) deforms from exactly the same numbers.
void VolumeStage::make_reference(int k, const TriMesh& surface, std::vector<std::string>& files) {
  const auto t0 = std::chrono::steady_clock::now();
  const VolumeMeshResult vm = tetrahedralize(surface, o_.volume_mesh);
  mesh_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string file = volume_file("reference", k, ".msh");
  write_tet_mesh(vm.mesh, o_.out / file);
  files.push_back(file);
  deformer_.emplace(read_tet_mesh(o_.out / file), surface, o_.deform);
  ref_ = k;
}

void VolumeStage::use_reference(int r) {
  if (deformer_ && ref_ == r) return;
  deformer_.emplace(read_tet_mesh(o_.out / volume_file("reference", r, ".msh")), surface_of(r), o_.deform);
  ref_ = r;
}

json VolumeStage::deform_frame(const FrameState& st, std::vector<std::string>& files) {
  const int k = st.index;
  const TriMesh surface = surface_of(k);
  if (ref_ < 0) make_reference(k, surface, files);
  else use_reference(ref_);
  TetDeformResult r = deformer_->deform(surface);
  bool remeshed = ref_ == k;
  if (r.below_bound && !remeshed) {
    if (r.untangled)
      spdlog::warn("frame {}: deformed mesh below the quality bound ({}; {} after a local repair of {} sweeps): "
                   "remeshing", k, r.bound_reason_before_untangle, r.bound_reason, r.untangle.sweeps);
    else
      spdlog::warn("frame {}: deformed mesh below the quality bound ({}): remeshing", k, r.bound_reason);
    events_.push_back({{"frame", k}, {"event", "remesh"}, {"reason", r.bound_reason}, {"previous_reference", ref_}});
    make_reference(k, surface, files);
    r = deformer_->deform(surface);
    remeshed = true;
  }
  MatrixX3d step = MatrixX3d::Zero(r.mesh.num_nodes(), 3);  // displacement from the previous frame (same mesh)
  if (prev_frame_ >= 0 && prev_ref_ == ref_) {
    if (!prev_nodes_) prev_nodes_ = deformer_->deform(surface_of(prev_frame_)).mesh.V;
    step = r.mesh.V - *prev_nodes_;
  }
  WriteTetMeshOptions wo;
  wo.point_vectors = {{"displacement_mm", step}, {"displacement_from_reference_mm", r.displacement}};
  for (const char* ext : {".msh", ".vtu"}) {
    write_tet_mesh(r.mesh, o_.out / volume_file("cavity", k, ext), wo);
    files.push_back(volume_file("cavity", k, ext));
  }
  const BoundaryNodeMap check = map_boundary_nodes(r.mesh, surface);  // measured, not assumed
  const double sv = st.info.value("surface_volume_mm3", 0.0);
  prev_nodes_ = r.mesh.V;
  return {{"reference_frame", ref_}, {"remeshed", remeshed}, {"nodes", r.quality.nodes}, {"tets", r.quality.tets},
          {"min_dihedral_deg", r.quality.min_dihedral_min_deg}, {"radius_edge_max", r.quality.radius_edge_max},
          {"inverted", r.quality.inverted}, {"slivers_below_10deg", r.quality.slivers},
          {"below_bound", r.below_bound}, {"bound_reason", r.bound_reason},
          {"boundary_distance_max_mm", check.max_distance_mm}, {"tet_volume_mm3", r.quality.volume_mm3},
          {"surface_volume_mm3", sv},
          {"volume_error_percent", sv > 0 ? 100 * (r.quality.volume_mm3 - sv) / sv : 0.0},
          {"step_displacement_max_mm", step.rowwise().norm().maxCoeff()},
          {"untangled", r.untangled},
          {"untangle", {{"bound_reason_before", r.bound_reason_before_untangle},
                        {"bad_elements_before", r.untangle.bad_before}, {"bad_elements_after", r.untangle.bad_after},
                        {"inverted_before", r.untangle.inverted_before},
                        {"inverted_after", r.untangle.inverted_after}, {"moved_nodes", r.untangle.moved_nodes},
                        {"slid_boundary_nodes", r.untangle.slid_boundary_nodes}, {"sweeps", r.untangle.sweeps}}}};
}

void VolumeStage::write_outputs(const json& per_frame) {
  std::ostringstream pvd, csv;
  pvd.precision(10);
  csv.precision(10);
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  csv << "frame,time_s,reference_frame,nodes,tets,min_dihedral_deg,radius_edge_max,inverted,"
         "boundary_distance_max_mm,tet_volume_mm3,surface_volume_mm3,volume_error_percent\n";
  for (const json& f : per_frame) {
    if (f.value("status", "") != "done") continue;
    const int k = f["frame"];
    const json& q = f["info"];
    pvd << "<DataSet timestep=\"" << f["time_s"].get<double>() << "\" part=\"0\" file=\""
        << volume_file("cavity", k, ".vtu") << "\"/>\n";
    csv << k << ',' << f["time_s"].get<double>() << ',' << q["reference_frame"].get<int>() << ','
        << q["nodes"].get<int>() << ',' << q["tets"].get<int>() << ',' << q["min_dihedral_deg"].get<double>() << ','
        << q["radius_edge_max"].get<double>() << ',' << q["inverted"].get<int>() << ','
        << q["boundary_distance_max_mm"].get<double>() << ',' << q["tet_volume_mm3"].get<double>() << ','
        << q["surface_volume_mm3"].get<double>() << ',' << q["volume_error_percent"].get<double>() << '\n';
  }
  pvd << "</Collection>\n</VTKFile>\n";
  write_file_atomic(o_.out / "cavity.pvd", [&](std::ostream& s) { s << pvd.str(); });
  write_file_atomic(o_.out / "volume/quality.csv", [&](std::ostream& s) { s << csv.str(); });
  manifest_.record_files("volume", {"cavity.pvd", "volume/quality.csv"});
}

json VolumeStage::run() {
  fs::create_directories(o_.out / "volume");
  json per_frame = json::array();
  FrameProgress bar("deforming tet mesh", static_cast<int>(frames_.size()));
  int done = 0, failed = 0;
  for (const FrameState& st : frames_) {
    bar.update(done++, failed);
    json rec = {{"frame", st.index}, {"time_s", st.time_s}};
    if (!st.ok) {
      rec["status"] = "skipped";
      rec["reason"] = "no certified surface";
      per_frame.push_back(rec);
      continue;
    }
    const json* e = o_.resume ? manifest_.valid_entry("volume", st.index) : nullptr;
    json info;
    if (e && e->at("status") == "done") {
      info = e->at("info");
      if (info.value("remeshed", false) && info["reference_frame"] != ref_ && ref_ >= 0)
        events_.push_back({{"frame", st.index}, {"event", "remesh"}, {"reason", info.value("remesh_reason", "")},
                           {"previous_reference", ref_}});
      ref_ = info["reference_frame"];
      prev_nodes_.reset();
    } else {
      std::vector<std::string> files;
      try {
        const int before = ref_;
        info = deform_frame(st, files);
        if (info["remeshed"].get<bool>() && before >= 0) info["remesh_reason"] = events_.back()["reason"];
      } catch (const std::exception& ex) {  // InputError or RunError of this frame's mesh: the others go on
        ++failed;
        spdlog::warn("frame {}: volume mesh failed: {}", st.index, ex.what());
        manifest_.record("volume", st.index, "failed", {{"error", ex.what()}}, {});
        rec["status"] = "failed";
        rec["error"] = ex.what();
        per_frame.push_back(rec);
        continue;
      }
      manifest_.record("volume", st.index, "done", info, files);
    }
    prev_frame_ = st.index;
    prev_ref_ = ref_;
    rec["status"] = "done";
    rec["info"] = info;
    per_frame.push_back(rec);
  }
  bar.update(done, failed);
  bar.finish();
  write_outputs(per_frame);
  // Times go to timing.json (run_sequence moves "timing" there): the report itself is deterministic.
  return {{"frames", per_frame}, {"events", events_}, {"failed", failed}, {"timing", {{"mesh_volume_s", mesh_seconds_}}}};
}

}  // namespace

json run_volume_stage(const std::vector<FrameState>& frames, const SequenceRunOptions& o, RunManifest& manifest) {
  return VolumeStage(frames, o, manifest).run();
}

}  // namespace vtrecon::tool
