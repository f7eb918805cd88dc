// vtrecon sequence, stage 1: every frame's surface and area function (reconstruct_sequence over TBB).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iomanip>
#include <map>
#include <sstream>

#include "progress.hpp"
#include "sequence_run.hpp"
#include <vtrecon/cavity/reconstruct_sequence.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/output_manifest.hpp>
#include <vtrecon/mesh/scene_io.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::tool {

namespace fs = std::filesystem;
using nlohmann::json;

std::string frame_dir(int frame) { return "frames/frame_" + frame_key(frame); }

namespace {

// One row per plane: the tract's own section (the polygon holding the seed, else the largest) as area_mm2, the
// whole plane as total_area_mm2, polygon count (a change between frames is a topology event), leaked = 1 for a
// plane without area. What acoustics::read_area_function_csv reads.
std::string area_function_csv(const FrameResult& r) {
  std::ostringstream o;
  o << std::setprecision(17);
  o << "s_mm,area_mm2,total_area_mm2,polygons,perimeter_mm,leaked\n";
  for (const Section& s : r.sections) {
    const SectionPolygon* main = nullptr;
    for (const SectionPolygon& p : s.polygons) {
      if (contains(p.shape.outer, s.seed)) {
        main = &p;
        break;
      }
      if (!main || p.area > main->area) main = &p;
    }
    o << s.s << ',' << (main ? main->area : 0.0) << ',' << s.area << ',' << s.polygons.size() << ','
      << (main ? main->perimeter : 0.0) << ',' << (s.polygons.empty() ? 1 : 0) << '\n';
  }
  return o.str();
}

// The face array only: what a deforming mesh and any solver reusing the mesh need to be identical. The labels are
// hashed apart: a face's label is the articulator its section edge lies on, so it changes where the junction of two
// articulators slides along the tract (by a sample or a plane between frames) while the faces stay the same.
std::string connectivity_hash(const TriMesh& m) {
  const std::vector<int> bytes(m.F.data(), m.F.data() + m.F.size());
  return sha256_bytes(bytes.data(), bytes.size() * sizeof(int));
}

std::string labels_hash(const TriMesh& m) {
  if (!m.has_labels()) return sha256_bytes("", 0);
  const std::vector<int> bytes(m.labels.data(), m.labels.data() + m.labels.size());
  return sha256_bytes(bytes.data(), bytes.size() * sizeof(int));
}

json faces_per_label(const TriMesh& m) {
  std::map<std::string, int> count;
  for (Eigen::Index f = 0; f < m.labels.size(); ++f) ++count[surface_label_name(m.labels[f])];
  return count;
}

// Writes a finished frame and returns its state; the manifest records it.
FrameState write_frame(const SequenceFrame& f, int k, double time_s, const fs::path& out, RunManifest& manifest) {
  FrameState st;
  st.index = k;
  st.time_s = time_s;
  const std::string dir = frame_dir(k);
  fs::create_directories(out / dir);
  std::vector<std::string> files;
  json info = {{"time_s", time_s}};
  const FrameResult& r = f.result;
  if (f.error.empty()) {
    write_file_atomic(out / dir / "area_function.csv", [&](std::ostream& o) { o << area_function_csv(r); });
    files.push_back(dir + "/area_function.csv");
    info["planes"] = r.sections.size();
    info["leaked_planes"] = r.leaked_planes;
    info["shifted_planes"] = r.shifted_planes;
    info["warnings"] = r.warnings;
    info["stretches"] = r.stretches.size();
  }
  if (!f.error.empty()) st.error = f.error;
  else if (r.surface.num_faces() == 0) st.error = "no surface: " + (r.loft_error.empty() ? "too few planes" : r.loft_error);
  else if (!r.certification || !r.certification->certified()) {
    std::string p;
    if (r.certification)
      for (const auto& s : r.certification->problems) p += (p.empty() ? "" : "; ") + s;
    st.error = "surface failed certification: " + p;
  } else {
    save_mesh(r.surface, out / dir / "cavity.ply");
    files.push_back(dir + "/cavity.ply");
    info["faces"] = r.surface.num_faces();
    info["vertices"] = r.surface.num_vertices();
    info["connectivity_sha256"] = connectivity_hash(r.surface);
    info["labels_sha256"] = labels_hash(r.surface);
    info["faces_per_label"] = faces_per_label(r.surface);
    info["surface_volume_mm3"] = r.certification->check.volume;
    st.ok = true;
  }
  if (!st.error.empty()) info["error"] = st.error;
  st.info = info;
  manifest.record("surface", k, st.ok ? "done" : "failed", info, files);
  return st;
}

// The options every frame is reconstructed with: frame 0's scene "reconstruction" with the sequence's merged in.
ReconstructOptions sequence_options(const SequenceDescription& seq) {
  const fs::path scene_file = seq.frames.front().scene.empty() ? seq.base_scene : seq.frames.front().scene;
  Scene s = read_scene_description(scene_file);
  if (!seq.reconstruction.empty()) s.reconstruction.merge_patch(seq.reconstruction);
  return reconstruct_options_from_json(s.reconstruction, scene_file.string());
}

}  // namespace

std::vector<FrameState> run_surface_stage(const SequenceDescription& seq, const SequenceRunOptions& o,
                                          RunManifest& manifest) {
  const int n = static_cast<int>(seq.frames.size());
  std::vector<FrameState> states(static_cast<size_t>(n));
  std::vector<int> pending;
  int done = 0, failed = 0;
  for (int k = 0; k < n; ++k) {
    const json* e = o.resume ? manifest.valid_entry("surface", k) : nullptr;
    if (e && e->at("status") == "done") {
      states[static_cast<size_t>(k)] = {k, seq.frames[static_cast<size_t>(k)].time_s, true, true, "", e->at("info")};
      ++done;
    } else {
      pending.push_back(k);
    }
  }
  if (o.resume) spdlog::info("resume: {} of {} frames complete, {} to do", done, n, pending.size());
  if (pending.empty()) return states;
  const ReconstructOptions ro = sequence_options(seq);
  SequenceOptions so;
  so.threads = o.threads;
  so.frame_time_limit_s = o.frame_timeout_s;
  so.frame_numbers = pending;  // messages name the sequence's frame numbers, not the positions in `pending`
  FrameProgress bar("sequence", n);
  bar.update(done, failed);
  const FrameSource source = [&](int i) {
    const int k = pending[static_cast<size_t>(i)];
    try {
      return load_sequence_frame(seq, k);
    } catch (const InputError& e) {
      throw RunError(std::string("cannot load the frame: ") + e.what());  // this frame fails, the others go on
    }
  };
  const FrameSink sink = [&](SequenceFrame&& f) {
    const int k = pending[static_cast<size_t>(f.index)];
    FrameState st = write_frame(f, k, seq.frames[static_cast<size_t>(k)].time_s, o.out, manifest);
    if (!st.ok) {
      ++failed;
      spdlog::warn("frame {} failed: {}", k, st.error);
    }
    states[static_cast<size_t>(k)] = std::move(st);
    bar.update(++done, failed);
  };
  reconstruct_sequence(static_cast<int>(pending.size()), source, ro, so, sink);
  bar.finish();
  return states;
}

}  // namespace vtrecon::tool
