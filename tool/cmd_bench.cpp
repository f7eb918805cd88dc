// vtrecon bench SCENE: what one frame costs, stage by stage, against two floors measured in the same run on the same
// scene: the time to merely load the meshes, and Embree's throughput for as many in-plane rays as LoS casts (planes x
// rays per plane). Quoting stage times as ratios to these floors makes figures comparable across machines.
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/geom/ray_fan.hpp>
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
  const std::vector<Point2> directions = fan_directions(rays_per_plane);
  std::vector<Ray> rays;
  rays.reserve(r.sections.size() * static_cast<size_t>(rays_per_plane));
  for (const Section& s : r.sections) {
    const std::vector<Ray> fan = ray_fan(s.plane, s.seed, directions, 2.0 * max_distance);
    rays.insert(rays.end(), fan.begin(), fan.end());
  }
  return rays;
}

// Load floor: the median over the runs of load_scene (the first load also pays for a cold file cache).
Scene load_scene_timed(const Options& opt, double& load_s) {
  Scene scene;
  std::vector<double> loads;
  for (int i = 0; i < opt.runs; ++i) {
    const Clock::time_point t0 = Clock::now();
    scene = load_scene(opt.scene);
    loads.push_back(seconds_since(t0));
  }
  load_s = median(loads);
  return scene;
}

// Per-run stage times; the last run's result.
struct StageRuns {
  std::vector<double> bvh, grid, slicing, boundary, refine, loft, certify, total;
  FrameResult last;
};

// The BVH is rebuilt every run: its build is a stage of a frame (sequences refit instead, not measured here). The
// last run's BVH is left in `scene_bvh` for the ray floor.
StageRuns time_stages(const Scene& scene, const ReconstructOptions& ro, int runs,
                      std::optional<EmbreeScene>& scene_bvh) {
  StageRuns s;
  for (int i = 0; i < runs; ++i) {
    scene_bvh.reset();  // freeing the previous BVH is not part of the build
    const Clock::time_point t0 = Clock::now();
    scene_bvh.emplace(build_scene_bvh(scene));
    const double bvh_s = seconds_since(t0);
    s.last = reconstruct_frame(scene, *scene_bvh, ro);
    s.bvh.push_back(bvh_s);
    s.grid.push_back(s.last.times.grid);
    s.slicing.push_back(s.last.times.slicing);
    s.boundary.push_back(s.last.times.boundary);
    s.refine.push_back(s.last.times.refine);
    s.loft.push_back(s.last.times.loft);
    s.certify.push_back(s.last.times.certify);
    s.total.push_back(s.last.times.total + bvh_s);
  }
  return s;
}

struct RayFloor {
  std::size_t rays = 0;
  long hits = 0;
  double seconds = 0, rays_per_s = 0;
};

// Physical reference: the same number of in-plane rays LoS casts, as one stream query on the same BVH.
RayFloor time_ray_floor(const FrameResult& last, const ReconstructOptions& ro, const EmbreeScene& scene_bvh, int runs) {
  const std::vector<Ray> rays = in_plane_rays(last, ro.los.rays, ro.los.max_distance_mm);
  std::vector<RayHit> hits(rays.size());
  std::vector<double> ray_times;
  RayFloor f;
  f.rays = rays.size();
  for (int i = 0; i < runs; ++i) {
    const Clock::time_point t0 = Clock::now();
    scene_bvh.intersect(rays, hits);
    ray_times.push_back(seconds_since(t0));
  }
  for (const RayHit& h : hits) f.hits += h.hit() ? 1 : 0;
  f.seconds = median(ray_times);
  f.rays_per_s = f.seconds > 0 ? static_cast<double>(rays.size()) / f.seconds : 0;
  return f;
}

// Median stage times and their ratios to the two floors.
struct StageMedians {
  nlohmann::json stages, over_load = nlohmann::json::object(), over_rays = nlohmann::json::object();
};

StageMedians stage_medians(const StageRuns& s, double load_s, double ray_s) {
  const double total_med = median(s.total);
  const double after_bvh = median([&] {
    std::vector<double> v;
    for (size_t i = 0; i < s.total.size(); ++i) v.push_back(s.total[i] - s.bvh[i]);
    return v;
  }());
  StageMedians m;
  m.stages = {{"bvh", median(s.bvh)},           {"grid", median(s.grid)},     {"slicing", median(s.slicing)},
              {"boundary", median(s.boundary)}, {"refine", median(s.refine)}, {"loft", median(s.loft)},
              {"certify", median(s.certify)},   {"total", total_med},         {"total_after_bvh", after_bvh}};
  for (auto it = m.stages.begin(); it != m.stages.end(); ++it) {
    const double v = it.value().get<double>();
    m.over_load[it.key()] = load_s > 0 ? v / load_s : 0;
    m.over_rays[it.key()] = ray_s > 0 ? v / ray_s : 0;
  }
  return m;
}

// Everything one bench run found.
struct Bench {
  const Options& opt;
  const Scene& scene;
  const ReconstructOptions& ro;
  int triangles = 0;
  const FrameResult& last;
  double load_s = 0;
  RayFloor rays;
  StageMedians medians;
  bool certified() const { return last.certification && last.certification->certified(); }
};

nlohmann::json bench_json(const Bench& b) {
  return {
      {"scene", b.opt.scene},
      {"method", boundary_method_name(b.ro.method)},
      {"loft", loft_method_name(b.ro.loft)},
      {"runs", b.opt.runs},
      {"articulators", b.scene.articulators.size()},
      {"triangles", b.triangles},
      {"planes", b.last.sections.size()},
      {"leaked_planes", b.last.leaked_planes.size()},
      {"surface_faces", b.last.surface.F.rows()},
      {"certified", b.certified()},
      {"loft_error", b.last.loft_error},
      {"median_stage_times_s", b.medians.stages},
      {"load_floor_s", b.load_s},
      {"ray_floor",
       {{"rays", b.rays.rays},
        {"rays_per_plane", b.ro.los.rays},
        {"hits", b.rays.hits},
        {"time_s", b.rays.seconds},
        {"rays_per_s", b.rays.rays_per_s}}},
      {"stage_over_load_floor", b.medians.over_load},
      {"stage_over_ray_floor", b.medians.over_rays},
      {"peak_rss_mib", peak_rss_mib()},
  };
}

void print_bench(const Bench& b) {
  const FrameResult& last = b.last;
  std::cout << std::fixed;
  std::cout << b.opt.scene << ": " << b.scene.articulators.size() << " articulators, " << b.triangles << " triangles, "
            << last.sections.size() << " planes (" << last.leaked_planes.size() << " leaked), method "
            << boundary_method_name(b.ro.method) << ", loft " << loft_method_name(b.ro.loft) << ", median of "
            << b.opt.runs << " runs\n";
  std::cout << "  surface: " << last.surface.F.rows() << " faces, "
            << (b.certified()                   ? std::string("certified")
                : !last.loft_error.empty()      ? "none: " + last.loft_error
                : b.ro.loft == LoftMethod::none ? std::string("none (--loft none)")
                                                : std::string("NOT certified"))
            << '\n';
  std::cout << "  stage            time [ms]   x load floor   x ray floor\n";
  for (const char* k :
       {"bvh", "grid", "slicing", "boundary", "refine", "loft", "certify", "total", "total_after_bvh"}) {
    const double v = b.medians.stages[k].get<double>();
    std::cout << "  " << std::left << std::setw(16) << k << std::right << std::setw(10) << std::setprecision(2)
              << 1e3 * v << std::setw(15) << std::setprecision(3) << b.medians.over_load[k].get<double>()
              << std::setw(14) << b.medians.over_rays[k].get<double>() << '\n';
  }
  std::cout << std::setprecision(2) << "  load floor: " << 1e3 * b.load_s << " ms (load_scene, " << b.triangles
            << " triangles)\n";
  std::cout << "  ray floor: " << b.rays.rays << " in-plane rays (" << last.sections.size() << " planes x "
            << b.ro.los.rays << ") in " << 1e3 * b.rays.seconds << " ms = " << std::setprecision(2)
            << b.rays.rays_per_s / 1e6 << " Mrays/s (" << b.rays.hits << " hits)\n";
  std::cout << "  peak memory: " << std::setprecision(1) << peak_rss_mib() << " MiB (ru_maxrss)\n";
}

int run(const Options& opt) {
  if (opt.runs < 1) throw InputError("--runs: expected a positive number of runs, got " + std::to_string(opt.runs));
  double load_s = 0;
  const Scene scene = load_scene_timed(opt, load_s);
  ReconstructOptions ro = reconstruct_options_from_json(scene.reconstruction, opt.scene);
  if (!opt.method.empty()) set_reconstruct_option(ro, "method", opt.method);
  if (!opt.loft.empty()) set_reconstruct_option(ro, "loft", opt.loft);

  int triangles = 0;
  for (const Articulator& a : scene.articulators) triangles += static_cast<int>(a.mesh.F.rows());
  spdlog::info("{}: {} articulators, {} triangles, method {}, loft {}, {} runs", opt.scene, scene.articulators.size(),
               triangles, boundary_method_name(ro.method), loft_method_name(ro.loft), opt.runs);

  std::optional<EmbreeScene> scene_bvh;
  const StageRuns runs = time_stages(scene, ro, opt.runs, scene_bvh);
  const RayFloor rays = time_ray_floor(runs.last, ro, *scene_bvh, opt.runs);
  const Bench b{opt, scene, ro, triangles, runs.last, load_s, rays, stage_medians(runs, load_s, rays.seconds)};
  if (opt.json)
    std::cout << bench_json(b).dump(1) << '\n';
  else
    print_bench(b);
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
