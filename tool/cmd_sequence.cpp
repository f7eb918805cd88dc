// vtrecon sequence: a whole utterance, frame by frame (see docs/sequences.md and sequence_run.hpp for the stages).
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "sequence_run.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/output_manifest.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::tool {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// What determines the outputs (not the thread count: results are identical for any).
json run_identity(const SequenceRunOptions& o) {
  return {{"sequence_sha256", sha256_file(o.sequence_file)}, {"sequence", fs::absolute(o.sequence_file).string()},
          {"volume", o.volume}, {"render", o.render}, {"acoustics", o.acoustics},
          {"volume_mesh", to_json(o.volume_mesh)},
          {"deform", {{"stiffening", o.deform.stiffening}, {"remesh_min_dihedral_deg", o.deform.remesh_min_dihedral_deg},
                      {"remesh_max_radius_edge", o.deform.remesh_max_radius_edge},
                      {"remesh_max_volume_error", o.deform.remesh_max_volume_error},
                      {"untangle_sweeps", o.deform.untangle_sweeps}}},
          {"render_size", {o.render_width, o.render_height}}, {"fps", o.fps}};
}

// A fresh run removes what an earlier run in DIR left (only our own outputs); a resume removes temporaries only.
void prepare_out(const SequenceRunOptions& o) {
  fs::create_directories(o.out);
  std::error_code ec;
  if (!o.resume) {
    for (const char* d : {"frames", "volume", "movie"}) fs::remove_all(o.out / d, ec);
    for (const char* f : {"manifest.json", "cavity.pvd", "area_functions.csv", "area_heat_map.png", "formants.csv",
                          "formant_tracks.png", "utterance.wav", "movie.mp4", "sequence_report.json", "timing.json"})
      fs::remove(o.out / f, ec);
    return;
  }
  std::vector<fs::path> tmp;
  for (auto it = fs::recursive_directory_iterator(o.out, ec); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_regular_file() && (it->path().extension() == ".tmp" || name.find(".tmp.") != std::string::npos))
      tmp.push_back(it->path());
  }
  for (const auto& p : tmp) fs::remove(p, ec);
}

json frames_report(const std::vector<FrameState>& frames) {
  json list = json::array();
  for (const FrameState& f : frames) {
    json j = {{"frame", f.index}, {"time_s", f.time_s}, {"status", f.ok ? "done" : "failed"}};
    if (!f.ok) j["error"] = f.error.empty() ? f.info.value("error", std::string("unknown")) : f.error;
    j["surface"] = f.info;
    list.push_back(j);
  }
  return list;
}

// Frames grouped by one hash of their surface info ("connectivity_sha256": faces; "labels_sha256": face labels).
json hash_groups(const std::vector<FrameState>& frames, const std::string& key) {
  std::map<std::string, std::vector<int>> groups;
  for (const FrameState& f : frames)
    if (f.ok) groups[f.info.value(key, std::string())].push_back(f.index);
  json g = json::array();
  for (const auto& [hash, idx] : groups) g.push_back({{key, hash}, {"frames", idx}});
  return {{"identical", groups.size() <= 1}, {"groups", g}};
}

// Summary figures of the deforming mesh over all frames.
json volume_summary(const json& v) {
  double min_dihedral = 180, max_re = 0, max_dist = 0, max_verr = 0;
  int inverted = 0, n = 0;
  for (const json& f : v["frames"]) {
    if (f.value("status", "") != "done") continue;
    const json& q = f["info"];
    ++n;
    min_dihedral = std::min(min_dihedral, q["min_dihedral_deg"].get<double>());
    max_re = std::max(max_re, q["radius_edge_max"].get<double>());
    inverted = std::max(inverted, q["inverted"].get<int>());
    max_dist = std::max(max_dist, q["boundary_distance_max_mm"].get<double>());
    max_verr = std::max(max_verr, std::abs(q["volume_error_percent"].get<double>()));
  }
  return {{"frames_meshed", n}, {"min_dihedral_deg", min_dihedral}, {"radius_edge_max", max_re},
          {"max_inverted", inverted}, {"boundary_distance_max_mm", max_dist},
          {"volume_error_max_percent", max_verr}, {"remesh_events", v["events"]}};
}

}  // namespace

int run_sequence(const SequenceRunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const SequenceDescription seq = read_sequence(o.sequence_file);
  prepare_out(o);
  RunManifest manifest(o.out, run_identity(o));
  if (o.resume && !manifest.load()) spdlog::info("resume: no manifest in {}, starting from scratch", o.out.string());
  json timing = {{"threads", o.threads}};
  const std::vector<FrameState> frames = run_surface_stage(seq, o, manifest);
  timing["surface_s"] = seconds();
  json report = {{"sequence", o.sequence_file.filename().string()}, {"frames", frames_report(frames)}};
  std::vector<int> failed;
  for (const FrameState& f : frames)
    if (!f.ok) failed.push_back(f.index);
  report["connectivity"] = hash_groups(frames, "connectivity_sha256");
  report["labels"] = hash_groups(frames, "labels_sha256");
  if (o.volume) {
    json v = run_volume_stage(frames, o, manifest);
    timing["volume"] = v["timing"];
    v.erase("timing");
    timing["volume_s"] = seconds() - timing["surface_s"].get<double>();
    report["volume_summary"] = volume_summary(v);
    report["volume"] = v;
  }
  const double before_series = seconds();
  report["series"] = run_series_stage(frames, o, manifest);
  timing["series_s"] = seconds() - before_series;
  if (o.render) {
    const double before = seconds();
    report["movie"] = run_movie_stage(seq, frames, o);
    timing["movie_s"] = seconds() - before;
  }
  const int n = static_cast<int>(frames.size());
  report["summary"] = {{"frames", n}, {"done", n - static_cast<int>(failed.size())}, {"failed", failed.size()},
                       {"failed_frames", failed}};
  write_file_atomic(o.out / "sequence_report.json", [&](std::ostream& s) { s << report.dump(1) << '\n'; });
  timing["total_s"] = seconds();
  write_file_atomic(o.out / "timing.json", [&](std::ostream& s) { s << timing.dump(1) << '\n'; });
  std::printf("%d frames: %d done, %zu failed%s; %.1f s; wrote %s\n", n, n - static_cast<int>(failed.size()),
              failed.size(), failed.empty() ? "" : (" (first: frame " + std::to_string(failed.front()) + ")").c_str(),
              seconds(), (o.out / "sequence_report.json").string().c_str());
  return failed.empty() ? 0 : 1;
}

void register_sequence(CLI::App& app, Action& action) {
  auto o = std::make_shared<SequenceRunOptions>();
  auto seq = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand(
      "sequence",
      "Reconstruct every frame of a sequence (SEQUENCE.json, docs/sequence.schema.json): surfaces with fixed "
      "connectivity, area_functions.csv and a heat map; --volume a deforming tet mesh (cavity.pvd), --acoustics "
      "formants.csv, formant tracks and utterance.wav, --render movie frames (+ mp4). A failing frame is recorded in "
      "sequence_report.json and the others complete (exit 1); --frame-timeout bounds each frame's time. --resume "
      "skips frames whose outputs match the manifest.\nExample:\n  vtrecon phantom --from a --to i --frames 30 --out ai\n  vtrecon sequence "
      "ai/sequence.json --out ai_run --threads 2 --volume --acoustics --render");
  c->add_option("sequence", *seq, "Sequence file (JSON)")->required();
  c->add_option("--out", *out, "Output folder")->required();
  c->add_option("--threads", o->threads, "Frames reconstructed in parallel (0 = all cores)")->capture_default_str();
  c->add_flag("--resume", o->resume, "Keep frames whose outputs match DIR/manifest.json; redo the rest");
  c->add_option("--frame-timeout", o->frame_timeout_s,
                "Wall-clock seconds per frame (surface stage, loading included); a frame still running stops at its "
                "next plane or loft and is recorded as failed (--resume retries it); 0 = no limit")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) {
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            return end != v.c_str() && *end == '\0' && std::isfinite(x) && x >= 0
                       ? std::string()
                       : "expected a number of seconds >= 0 (0 = no limit), found '" + v + "'";
          },
          "SECONDS"));
  c->add_flag("--volume", o->volume, "Deforming tetrahedral mesh: volume/cavity_NNNN.msh/.vtu and cavity.pvd");
  c->add_flag("--render", o->render, "Movie frames movie/frame_NNNN.png (+ movie.mp4 with ffmpeg)");
  c->add_flag("--acoustics", o->acoustics, "formants.csv, formant_tracks.png and utterance.wav");
  c->add_option("--remesh-min-dihedral", o->deform.remesh_min_dihedral_deg,
                "Remesh a frame whose deformed mesh has a smaller dihedral angle (degrees)")->capture_default_str();
  c->add_option("--untangle-sweeps", o->deform.untangle_sweeps,
                "Before remeshing, repair a frame's bad elements for at most this many sweeps, sliding wall nodes "
                "along the surface (0 = remesh at once)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--stiffening", o->deform.stiffening, "Element stiffening exponent of the mesh motion (0 = harmonic)")
      ->capture_default_str();
  c->footer("Example:\n  vtrecon phantom --from a --to i --frames 30 --out /tmp/seq\n  vtrecon sequence /tmp/seq/sequence.json --out /tmp/seq_rec");
  c->callback([&action, o, seq, out] {
    o->sequence_file = *seq;
    o->out = *out;
    action = [o] { return run_sequence(*o); };
  });
}

}  // namespace vtrecon::tool
