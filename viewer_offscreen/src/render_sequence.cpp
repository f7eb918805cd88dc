#include <vtrecon/viewer_offscreen/render_sequence.hpp>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

extern char** environ;

namespace vtrecon {

bool ffmpeg_available() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const std::filesystem::path p = std::filesystem::path(dir) / "ffmpeg";
    if (::access(p.c_str(), X_OK) == 0) return true;
  }
  return false;
}

namespace {

// Runs a program without a shell (no quoting problems with paths), stdin/stdout untouched; returns its exit code.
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

std::string time_label(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "t = %.3f s", t);
  return buf;
}

}  // namespace

SequenceResult render_sequence(std::span<const Scene> scenes, std::span<const double> times_s,
                               const SequenceOptions& o) {
  if (scenes.empty()) throw InputError("render_sequence: no frames given");
  if (!times_s.empty() && times_s.size() != scenes.size())
    throw InputError("render_sequence: " + std::to_string(times_s.size()) + " times for " +
                     std::to_string(scenes.size()) + " frames; expected one time per frame or none");
  if (o.out_dir.empty()) throw InputError("render_sequence: no output folder given");
  if (!(o.fps > 0 && std::isfinite(o.fps)))
    throw InputError("render_sequence: fps " + std::to_string(o.fps) + " must be > 0");
  check_image_size(o.render.width, o.render.height, "render_sequence");
  if (scenes.size() > 100000) throw InputError("render_sequence: more than 100000 frames; expected fewer");
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (!std::filesystem::is_directory(o.out_dir))
    throw InputError("render_sequence: cannot create the output folder " + o.out_dir.string());

  SequenceResult res;
  // One camera for all frames, fitted to the union of every frame's bounds: the scale stays fixed.
  if (o.camera) {
    check_camera(*o.camera, "render_sequence");
    res.camera = *o.camera;
  } else {
    Eigen::AlignedBox3d all;
    for (const Scene& s : scenes) {
      const Eigen::AlignedBox3d b = scene_bounds(s, nullptr);
      if (!b.isEmpty()) all.extend(b);
    }
    const double aspect = static_cast<double>(o.render.width) / o.render.height;
    res.camera = fit_camera(o.view, all, anatomical_frame(scenes.front().landmarks), aspect, o.orthographic);
  }

  const int digits = scenes.size() > 10000 ? 5 : 4;
  OffscreenRenderer renderer;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    const RenderInput in = scene_render_input(scenes[k], nullptr, {}, {}, o.style);
    RenderResult r = renderer.render(in, res.camera, o.render);
    const double t = times_s.empty() ? static_cast<double>(k) / o.fps : times_s[k];
    if (o.time_stamp) stamp_text(r.image, time_label(t), Corner::top_left);
    char name[32];
    std::snprintf(name, sizeof name, "%0*zu.png", digits, k);
    const std::filesystem::path path = o.out_dir / (o.prefix + name);
    write_png(r.image, path);
    res.frames.push_back(path);
  }
  res.seconds_per_frame =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / static_cast<double>(scenes.size());

  if (o.mp4) {
    if (!ffmpeg_available()) {
      res.mp4_message = "ffmpeg is not on PATH: no mp4 written (install the Debian package ffmpeg)";
      return res;
    }
    const std::filesystem::path mp4 = o.out_dir / (o.prefix + "sequence.mp4");
    char fps[32];
    std::snprintf(fps, sizeof fps, "%g", o.fps);
    // ffmpeg writes the temporary file itself ("-f mp4": its name does not end in .mp4).
    write_file_atomic_at(mp4, [&](const std::filesystem::path& tmp) {
      // yuv420p needs even sizes; pad by one pixel rather than scale, so frames stay pixel-exact.
      const int rc = run_program({"ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-framerate", fps, "-i",
                                  (o.out_dir / (o.prefix + "%0" + std::to_string(digits) + "d.png")).string(),
                                  "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
                                  "-movflags", "+faststart", "-f", "mp4", tmp.string()});
      if (rc != 0)
        throw RunError("render_sequence: ffmpeg failed (exit code " + std::to_string(rc) + ") assembling " +
                       mp4.string() + " from the PNG frames");
    });
    res.mp4 = mp4;
  }
  return res;
}

}  // namespace vtrecon
