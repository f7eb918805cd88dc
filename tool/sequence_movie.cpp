// vtrecon sequence, stage 4: the movie. One PNG per good frame (movie/frame_NNNN.png, NNNN the sequence frame):
// the lateral view of the articulators (see-through) with the cavity, beside the frame's area function, one fixed
// camera for all frames (fitted to the union of the cavities and frame 0's articulators); an H.264 mp4 by ffmpeg
// when it is on PATH. Deterministic: same inputs, same pixels (on the same machine).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "progress.hpp"
#include "sequence_run.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>
#include <vtrecon/viewer_offscreen/camera.hpp>
#include <vtrecon/viewer_offscreen/plot_area_function.hpp>
#include <vtrecon/viewer_offscreen/render_scene.hpp>

extern char** environ;

namespace vtrecon::tool {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool on_path(const char* program) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty() && ::access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

int run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The frame's area function as a curve (from the stage 1 CSV).
AreaCurve curve_of(const fs::path& csv) {
  AreaCurve c;
  c.label = "area function";
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string s, a;
    std::getline(ss, s, ',');
    std::getline(ss, a, ',');
    c.s_mm.push_back(std::stod(s));
    c.area_mm2.push_back(std::stod(a));
  }
  return c;
}

// left | right, top-aligned, on white.
Image side_by_side(const Image& left, const Image& right) {
  Image out(left.width + right.width, std::max(left.height, right.height));
  auto blit = [&](const Image& src, int x0) {
    for (int y = 0; y < src.height; ++y)
      std::copy_n(src.rgb.begin() + static_cast<long>(y) * src.width * 3, src.width * 3,
                  out.rgb.begin() + (static_cast<long>(y) * out.width + x0) * 3);
  };
  blit(left, 0);
  blit(right, left.width);
  return out;
}

std::string mp4_of(const SequenceRunOptions& o, json& j) {
  if (!on_path("ffmpeg")) return "ffmpeg is not on PATH: no mp4 written (install the Debian package ffmpeg)";
  const fs::path mp4 = o.out / "movie.mp4";
  char fps[32];
  std::snprintf(fps, sizeof fps, "%g", o.fps);
  try {
    // ffmpeg writes the temporary file itself ("-f mp4": its name does not end in .mp4).
    write_file_atomic_at(mp4, [&](const fs::path& tmp) {
      // One encoder thread and no encoder/time metadata: the same frames give the same bytes.
      const int rc = run_program({"ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-framerate", fps,
                                  "-pattern_type", "glob", "-i", (o.out / "movie" / "frame_*.png").string(), "-vf",
                                  "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
                                  "-threads", "1", "-map_metadata", "-1", "-fflags", "+bitexact", "-flags:v",
                                  "+bitexact", "-f", "mp4", tmp.string()});
      if (rc != 0) throw RunError("ffmpeg failed (exit code " + std::to_string(rc) + "): no mp4 written");
    });
  } catch (const RunError& e) {
    return e.what();
  }
  j["mp4"] = "movie.mp4";
  return "";
}

}  // namespace

json run_movie_stage(const SequenceDescription& seq, const std::vector<FrameState>& frames,
                     const SequenceRunOptions& o) {
  fs::create_directories(o.out / "movie");
  std::vector<int> good;
  for (const FrameState& f : frames)
    if (f.ok) good.push_back(f.index);
  json j = {{"frames", json::array()}};
  if (good.empty()) return j;
  const Scene first = load_sequence_frame(seq, good.front());
  Eigen::AlignedBox3d box = scene_bounds(first, nullptr);
  for (int k : good) {
    const TriMesh c = load_mesh(o.out / frame_dir(k) / "cavity.ply");
    box.extend(Eigen::Vector3d(c.V.colwise().minCoeff().transpose()));
    box.extend(Eigen::Vector3d(c.V.colwise().maxCoeff().transpose()));
  }
  const double aspect = static_cast<double>(o.render_width) / o.render_height;
  const Camera cam = fit_camera(ViewPreset::lateral, box, anatomical_frame(first.landmarks), aspect);
  RenderOptions ro;
  ro.width = o.render_width;
  ro.height = o.render_height;
  ro.supersample = 2;
  SceneStyle style;
  style.articulator_opacity = 0.3;
  AreaPlotOptions po;
  po.width = o.render_width * 2 / 3;
  po.height = o.render_height;
  OffscreenRenderer renderer;
  FrameProgress bar("movie", static_cast<int>(good.size()));
  int done = 0;
  for (int k : good) {
    const Scene scene = load_sequence_frame(seq, k);
    const TriMesh cavity = load_mesh(o.out / frame_dir(k) / "cavity.ply");
    const RenderInput in = scene_render_input(scene, &cavity, {}, {}, style);
    Image view = renderer.render(in, cam, ro).image;
    char label[64];
    std::snprintf(label, sizeof label, "frame %d   t = %.3f s", k, seq.frames[static_cast<size_t>(k)].time_s);
    stamp_text(view, label, Corner::top_left);
    po.title = "Area function, frame " + std::to_string(k);
    const Image plot = plot_area_function(curve_of(o.out / frame_dir(k) / "area_function.csv"), nullptr, po);
    const std::string name = "movie/frame_" + frame_key(k) + ".png";
    write_png(side_by_side(view, plot), o.out / name);
    j["frames"].push_back(name);
    bar.update(++done, 0);
  }
  bar.finish();
  const std::string why = mp4_of(o, j);
  if (!why.empty()) {
    spdlog::warn("movie: {}", why);
    j["mp4_message"] = why;
  }
  return j;
}

}  // namespace vtrecon::tool
