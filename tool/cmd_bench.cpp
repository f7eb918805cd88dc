// vtrecon bench SCENE: what one frame costs, stage by stage, against two floors measured in the same run on the same
// scene: the time to merely load the meshes, and Embree's throughput for as many in-plane rays as LoS casts (planes x
// rays per plane). Quoting stage times as ratios to these floors makes figures comparable across machines.
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/scene_io.hpp>

namespace vtrecon::tool {
namespace {

struct Options {
  std::string scene, method, loft;
  int runs = 5;
  bool json = false;
};

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux reports KiB
}

// The rays LoS casts: `rays_per_plane` directions evenly spread in each plane, from the section's seed (the view
// point LoS would use) or, for a leaked plane without one, from the grid's midline point.
std::vector<Ray> in_plane_rays(const FrameResult& r, int rays_per_plane, double max_distance) {
  std::vector<Ray> rays;
  rays.reserve(r.sections.size() * static_cast<size_t>(rays_per_plane));
  for (const Section& s : r.sections) {
    const Eigen::Vector3d origin = s.plane.to_3d(s.seed);
    for (int k = 0; k < rays_per_plane; ++k) {
      const double a = 2.0 * std::numbers::pi * k / rays_per_plane;
      Ray ray;
      ray.origin = origin;
      ray.direction = std::cos(a) * s.plane.u + std::sin(a) * s.plane.v;
      ray.t_far = 2.0 * max_distance;
      rays.push_back(ray);
    }
  }
  return rays;
}

int run(const Options& opt) {
  if (opt.runs < 1) throw InputError("--runs: expected a positive number of runs, got " + std::to_string(opt.runs));
  // Load floor: median over the runs too (the first load also pays for a cold file cache).
  Scene scene;
  std::vector<double> loads;
  Clock::time_point t0;
  for (int i = 0; i < opt.runs; ++i) {
    t0 = Clock::now();
    scene = load_scene(opt.scene);
    loads.push_back(seconds_since(t0));
  }
  const double load_s = median(loads);

  ReconstructOptions ro = reconstruct_options_from_json(scene.reconstruction, opt.scene);
  if (!opt.method.empty()) set_reconstruct_option(ro, "method", opt.method);
  if (!opt.loft.empty()) set_reconstruct_option(ro, "loft", opt.loft);

  int triangles = 0;
  for (const Articulator& a : scene.articulators) triangles += static_cast<int>(a.mesh.F.rows());
  spdlog::info("{}: {} articulators, {} triangles, method {}, loft {}, {} runs", opt.scene,
               scene.articulators.size(), triangles, boundary_method_name(ro.method), loft_method_name(ro.loft),
               opt.runs);

  // The BVH is rebuilt every run: its build is a stage of a frame (sequences refit instead, not measured here).
  std::vector<double> bvh, grid, slicing, boundary, refine, loft, certify, total;
  FrameResult last;
  std::optional<EmbreeScene> scene_bvh;
  for (int i = 0; i < opt.runs; ++i) {
    scene_bvh.reset();  // freeing the previous BVH is not part of the build
    t0 = Clock::now();
    scene_bvh.emplace(build_scene_bvh(scene));
    const double bvh_s = seconds_since(t0);
    last = reconstruct_frame(scene, *scene_bvh, ro);
    bvh.push_back(bvh_s);
    grid.push_back(last.times.grid);
    slicing.push_back(last.times.slicing);
    boundary.push_back(last.times.boundary);
    refine.push_back(last.times.refine);
    loft.push_back(last.times.loft);
    certify.push_back(last.times.certify);
    total.push_back(last.times.total + bvh_s);
  }

  // Physical reference: the same number of in-plane rays LoS casts, as one stream query on the same BVH.
  const std::vector<Ray> rays = in_plane_rays(last, ro.los.rays, ro.los.max_distance);
  std::vector<RayHit> hits(rays.size());
  std::vector<double> ray_times;
  long hit_count = 0;
  for (int i = 0; i < opt.runs; ++i) {
    t0 = Clock::now();
    scene_bvh->intersect(rays, hits);
    ray_times.push_back(seconds_since(t0));
  }
  for (const RayHit& h : hits) hit_count += h.hit() ? 1 : 0;
  const double ray_s = median(ray_times);
  const double rays_per_s = ray_s > 0 ? static_cast<double>(rays.size()) / ray_s : 0;

  const bool certified = last.certification && last.certification->certified();
  const double total_med = median(total);
  const double after_bvh = median([&] {
    std::vector<double> v;
    for (size_t i = 0; i < total.size(); ++i) v.push_back(total[i] - bvh[i]);
    return v;
  }());
  nlohmann::json stages = {{"bvh", median(bvh)},           {"grid", median(grid)},     {"slicing", median(slicing)},
                           {"boundary", median(boundary)}, {"refine", median(refine)}, {"loft", median(loft)},
                           {"certify", median(certify)},   {"total", total_med},       {"total_after_bvh", after_bvh}};
  nlohmann::json ratios_load = nlohmann::json::object(), ratios_rays = nlohmann::json::object();
  for (auto it = stages.begin(); it != stages.end(); ++it) {
    const double v = it.value().get<double>();
    ratios_load[it.key()] = load_s > 0 ? v / load_s : 0;
    ratios_rays[it.key()] = ray_s > 0 ? v / ray_s : 0;
  }
  nlohmann::json report = {
      {"scene", opt.scene},
      {"method", boundary_method_name(ro.method)},
      {"loft", loft_method_name(ro.loft)},
      {"runs", opt.runs},
      {"articulators", scene.articulators.size()},
      {"triangles", triangles},
      {"planes", last.sections.size()},
      {"leaked_planes", last.leaked_planes.size()},
      {"surface_faces", last.surface.F.rows()},
      {"certified", certified},
      {"loft_error", last.loft_error},
      {"median_stage_times_s", stages},
      {"load_floor_s", load_s},
      {"ray_floor", {{"rays", rays.size()}, {"rays_per_plane", ro.los.rays}, {"hits", hit_count},
                     {"time_s", ray_s}, {"rays_per_s", rays_per_s}}},
      {"stage_over_load_floor", ratios_load},
      {"stage_over_ray_floor", ratios_rays},
      {"peak_rss_mib", peak_rss_mib()},
  };
  if (opt.json) {
    std::cout << report.dump(1) << '\n';
    return 0;
  }
  std::cout << std::fixed;
  std::cout << opt.scene << ": " << scene.articulators.size() << " articulators, " << triangles << " triangles, "
            << last.sections.size() << " planes (" << last.leaked_planes.size() << " leaked), method "
            << boundary_method_name(ro.method) << ", loft " << loft_method_name(ro.loft) << ", median of "
            << opt.runs << " runs\n";
  std::cout << "  surface: " << last.surface.F.rows() << " faces, "
            << (certified                   ? std::string("certified")
                : !last.loft_error.empty()  ? "none: " + last.loft_error
                : ro.loft == LoftMethod::none ? std::string("none (--loft none)")
                                              : std::string("NOT certified"))
            << '\n';
  std::cout << "  stage            time [ms]   x load floor   x ray floor\n";
  for (const char* k : {"bvh", "grid", "slicing", "boundary", "refine", "loft", "certify", "total", "total_after_bvh"}) {
    const double v = stages[k].get<double>();
    std::cout << "  " << std::left << std::setw(16) << k << std::right << std::setw(10) << std::setprecision(2)
              << 1e3 * v << std::setw(15) << std::setprecision(3) << ratios_load[k].get<double>() << std::setw(14)
              << ratios_rays[k].get<double>() << '\n';
  }
  std::cout << std::setprecision(2) << "  load floor: " << 1e3 * load_s << " ms (load_scene, " << triangles
            << " triangles)\n";
  std::cout << "  ray floor: " << rays.size() << " in-plane rays (" << last.sections.size() << " planes x "
            << ro.los.rays << ") in " << 1e3 * ray_s << " ms = " << std::setprecision(2) << rays_per_s / 1e6
            << " Mrays/s (" << hit_count << " hits)\n";
  std::cout << "  peak memory: " << std::setprecision(1) << peak_rss_mib() << " MiB (ru_maxrss)\n";
  return 0;
}

}  // namespace

void register_bench(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "bench",
      "Time one frame's reconstruction stage by stage (median of --runs), with peak memory and two floors measured "
      "in the same run: the scene load time and Embree's time for as many in-plane rays as LoS casts");
  auto opt = std::make_shared<Options>();
  cmd->add_option("scene", opt->scene, "Scene file (JSON, see docs/scene.md)")->required();
  cmd->add_option("--runs", opt->runs, "Number of runs; stage times are their medians (default 5)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--method", opt->method, "Boundary detection: GC, LoS, CF, GB (default: the scene's, else GC)")
      ->transform(CLI::IsMember({"GC", "LoS", "CF", "GB"}, CLI::ignore_case));
  cmd->add_option("--loft", opt->loft, "Surface: branching, tube, none (default: the scene's, else branching)")
      ->transform(CLI::IsMember({"tube", "branching", "none"}, CLI::ignore_case));
  cmd->add_flag("--json", opt->json, "Print the report as JSON (units in the field names)");
  cmd->footer("Example:\n  vtrecon bench meshes/phantom_default/scene.json --runs 7 --method gc --loft branching");
  cmd->callback([opt, &action] { action = [opt] { return run(*opt); }; });
}

}  // namespace vtrecon::tool
