// vtrecon reconstruct SCENE --out DIR: the whole pipeline for one frame.
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <vtrecon/acoustics/write_frame_acoustics.hpp>
#include <vtrecon/cavity/compare_frame_with_truth.hpp>
#include <vtrecon/cavity/frame_outputs.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/cavity/write_frame_files.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/scene_io.hpp>
#include <vtrecon/mesh/tetrahedralize_to_files.hpp>
#include <vtrecon/mesh/validate_scene.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>
#include <vtrecon/viewer_offscreen/write_frame_pictures.hpp>

#include "commands.hpp"
#include "output_staging.hpp"
#include "progress.hpp"

namespace vtrecon::tool {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string scene, out, method, loft, grid, truth;
  double spacing = 0;
  bool json = false, render = false, acoustics = false, volume = false;
  std::vector<std::string> formats;
  double remesh = 0;
};

void print_sections_vs_truth(const SectionsComparison& sc) {
  spdlog::info(
      "sections vs truth: {} compared, |area error| median {:.3f}%, p95 {:.3f}%, max {:.3f}%; polygon "
      "counts equal in {:.1f}%",
      sc.compared, 100 * sc.median_abs_error, 100 * sc.p95_abs_error, 100 * sc.max_abs_error,
      100 * sc.polygon_count_agreement);
}

// The certified surface in every format (write_frame_files.hpp), meshed with tetrahedra on request (cavity.msh
// and --formats, boundary labels carried to the boundary faces). Returns the exit code so far.
int write_surface(FrameResult& r, const FrameTruth& truth, const Options& opt, const fs::path& out,
                  nlohmann::json& report) {
  int exit_code = 0;
  if (!r.loft_error.empty()) {
    spdlog::error("{}; no surface written, see report.json", r.loft_error);
    exit_code = 1;
  }
  const FrameSurfaceFiles sf = write_frame_surface(r, truth, opt.remesh, out, report);
  if (!sf.problems.empty()) {
    spdlog::error("the surface failed certification ({}); cavity.ply/stl not written, see report.json", sf.problems);
    return 1;
  }
  if (sf.vs_truth)
    spdlog::info("surface vs truth: mean {:.4f} mm, p95 {:.4f} mm, max {:.4f} mm, volume error {:.3f}%",
                 sf.vs_truth->mean, sf.vs_truth->p95, sf.vs_truth->max, 100 * sf.vs_truth->volume_error);
  if (!sf.written || !opt.volume) return exit_code;
  ProgressBar vbar("volume mesh");
  const VolumeMeshFiles vm = tetrahedralize_to_files(r.surface, VolumeMeshOptions{}, out, "cavity", opt.formats,
                                                     [&](double f) { vbar.update(f); });
  vbar.finish();
  report["volume_mesh"] = vm.report;
  spdlog::info("volume mesh: {} tetrahedra in {:.1f} s", vm.tetrahedra, vm.seconds);
  return exit_code;
}

void print_stretches(const FrameResult& r, const FrameStretchFiles& files) {
  for (const StretchFile& f : files.written) {
    const Stretch& st = r.stretches[f.index];
    if (const auto& c = f.vs_truth)
      spdlog::info(
          "stretch {} (planes {}..{}, s {:.1f}..{:.1f} mm) vs truth: stretch -> truth mean {:.3f} p95 "
          "{:.3f} mm; truth in range -> stretch mean {:.3f} p95 {:.3f} mm",
          f.index, st.first_plane, st.last_plane, st.s_begin, st.s_end, c->stretch_to_reference.mean,
          c->stretch_to_reference.p95, c->reference_to_stretch.mean, c->reference_to_stretch.p95);
    if (const auto& v = f.volume)
      spdlog::info(
          "stretch {}: volume by sections {:.0f} mm3, truth by the same planes {:.0f} mm3 ({:+.1f}%), "
          "surface {:.0f} mm3",
          f.index, v->sections_mm3, v->truth_sections_mm3, 100 * v->error, v->surface_mm3);
  }
}

ReconstructOptions options_of(const Options& opt, const Scene& scene) {
  ReconstructOptions ro = reconstruct_options_from_json(scene.reconstruction, opt.scene);
  if (!opt.method.empty()) set_reconstruct_option(ro, "method", opt.method);
  if (!opt.loft.empty()) set_reconstruct_option(ro, "loft", opt.loft);
  if (!opt.grid.empty()) set_reconstruct_option(ro, "grid", opt.grid);
  if (opt.spacing > 0) ro.spacing_mm = opt.spacing;
  return ro;
}

int run(const Options& opt) {
  Scene scene = load_scene(opt.scene);
  const ReconstructOptions ro = options_of(opt, scene);
  validate_scene(scene);
  // Files go to a staging folder inside --out and are moved into place at the end: a failed or interrupted run
  // leaves nothing behind, and a second run on the same --out stops at once (output_staging.hpp).
  OutputStaging staging(opt.out, /*lock=*/true);

  spdlog::info("{}: {} articulators, grid {}, {} mm spacing, method {}, loft {}", opt.scene, scene.articulators.size(),
               grid_kind_name(ro.grid), ro.spacing_mm, boundary_method_name(ro.method), loft_method_name(ro.loft));
  const auto t0 = std::chrono::steady_clock::now();
  EmbreeScene bvh = build_scene_bvh(scene);
  const double bvh_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ProgressBar bar("reconstruct");
  FrameResult r = reconstruct_frame(scene, bvh, ro, [&](double f) { bar.update(f); });
  bar.finish();
  r.times.bvh = bvh_seconds;

  std::vector<std::string> names;
  for (const Articulator& a : scene.articulators) names.push_back(a.name);
  const fs::path out = staging.dir();
  write_frame_tables(r, names, out);

  // The frame's report (cavity/frame_outputs.hpp, shared with the Python package); each output step adds its part.
  nlohmann::json report = frame_report_json(r, ro);
  report["scene"] = opt.scene;
  const FrameTruth truth = compare_frame_with_truth(r, ro, opt.scene, opt.truth, report);
  if (truth.sections) print_sections_vs_truth(*truth.sections);
  int exit_code = write_surface(r, truth, opt, out, report);
  // Stretches (runs of reconstructed planes lofted on their own): the certified ones, also as one mesh (shown).
  const FrameStretchFiles stretches = write_frame_stretches(r, truth, ro.window_radius_mm, out, report);
  print_stretches(r, stretches);
  if (opt.render) {
    report["pictures"] = nlohmann::json::array();
    for (const fs::path& f :
         write_frame_pictures(scene, r, truth.sections ? &*truth.sections : nullptr, stretches.all, out))
      report["pictures"].push_back(f.filename().string());
  }
  if (opt.acoustics) report["acoustics"] = acoustics::write_frame_acoustics(out);
  write_file_atomic(out / "report.json", [&](std::ostream& o) { o << report.dump(1) << '\n'; });
  for (const std::string& w : r.warnings) spdlog::warn("{}", w);
  if (opt.json) std::cout << report.dump(1) << '\n';
  staging.commit();
  spdlog::info("{} planes, {} leaked, {:.3f} s; results in {}", r.sections.size(), r.leaked_planes.size(),
               r.times.total + r.times.bvh, fs::absolute(opt.out).string());
  // A plane the method could not close (a passage wider than seal.max_bridge_mm, or no region): the outputs are
  // written, each leak is in report.json "leaks" with where and how wide, and the run is not a success.
  if (!r.leaked_planes.empty()) {
    const Section& s = r.sections[r.leaked_planes.front()];
    spdlog::error("{} plane(s) leaked; first: plane {} (s = {:.1f} mm), passage {:.1f} mm wide: {}",
                  r.leaked_planes.size(), s.index, s.s, s.diagnostics.leak_width, s.diagnostics.message);
    exit_code = 1;
  }
  return exit_code;
}

}  // namespace

void register_reconstruct(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "reconstruct",
      "Reconstruct the vocal tract of a scene: slicing planes, the boundary of the air on each plane, a lofted "
      "watertight labelled surface, checked. Writes sections.json, area_function.csv, cavity.ply, cavity.stl, "
      "cavity.vtp, cavity.obj and report.json into --out.");
  auto opt = std::make_shared<Options>();
  cmd->add_option("scene", opt->scene, "Scene file (JSON, see docs/scene.md)")->required();
  cmd->add_option("-o,--out", opt->out, "Output folder (created)")->required();
  cmd->add_option("--method", opt->method, "Boundary detection: GC, LoS, CF, GB (default: the scene's, else GC)")
      ->transform(CLI::IsMember({"GC", "LoS", "CF", "GB"}, CLI::ignore_case));
  cmd->add_option("--loft", opt->loft, "Surface: branching, tube, none (default: the scene's, else branching)")
      ->transform(CLI::IsMember({"tube", "branching", "none"}, CLI::ignore_case));
  cmd->add_option("--grid", opt->grid, "Slicing grid: midline (needs landmarks.midline), auto_midline, semi_polar")
      ->transform(CLI::IsMember({"midline", "auto_midline", "semi_polar"}, CLI::ignore_case));
  cmd->add_option("--spacing", opt->spacing, "Distance between slicing planes, mm")->check(CLI::PositiveNumber);
  cmd->add_option("--truth", opt->truth, "Ground-truth cavity mesh: adds the surface comparison to report.json");
  cmd->add_flag("--json", opt->json, "Also print report.json to stdout");
  cmd->add_flag("--volume", opt->volume,
                "Also mesh the certified surface with tetrahedra (CGAL Mesh_3): cavity.msh (Gmsh 4.1, physical groups "
                "inlet/outlet/wall_k/bridge) and its quality in report.json");
  cmd->add_option("--remesh", opt->remesh,
                  "Isotropic remeshing of the certified surface to this edge length (mm) before --volume; writes "
                  "cavity_remeshed.ply")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--formats", opt->formats, "With --volume, more formats: msh22, vtu, mesh (MEDIT), tetgen")
      ->check(CLI::IsMember({"msh22", "vtu", "mesh", "tetgen"}))
      ->delimiter(',');
  cmd->add_flag("--acoustics", opt->acoustics,
                "Also run the 1D acoustic model on the area function: transfer_function.csv, formants.json, "
                "vowel.wav, spectrum.png");
  cmd->add_flag("--render", opt->render,
                "Also write pictures: lateral.png, frontal.png, cavity_lateral.png, cavity_oblique.png, sections.png "
                "(contact sheet), area_function.png");
  cmd->footer(
      "Examples:\n  vtrecon reconstruct meshes/phantom_default/scene.json --out results/default\n  vtrecon reconstruct "
      "meshes/phantom_default/scene.json --out results/gc --method gc --loft branching");
  cmd->callback([opt, &action] { action = [opt] { return run(*opt); }; });
}

}  // namespace vtrecon::tool
