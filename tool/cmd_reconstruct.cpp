// vtrecon reconstruct SCENE --out DIR: the whole pipeline for one frame.
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "output_staging.hpp"
#include "progress.hpp"
#include <vtrecon/acoustics/analyse_tract.hpp>
#include <vtrecon/cavity/compare_sections.hpp>
#include <vtrecon/cavity/compare_stretch_volume.hpp>
#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/find_stretches.hpp>
#include <vtrecon/cavity/frame_outputs.hpp>
#include <vtrecon/cavity/load_ground_truth.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/cavity/remesh_surface.hpp>
#include <vtrecon/cavity/sections_file_json.hpp>
#include <vtrecon/cavity/stretch_report.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/append_meshes.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/is_closed_manifold.hpp>
#include <vtrecon/mesh/mesh_volume.hpp>
#include <vtrecon/mesh/scene_io.hpp>
#include <vtrecon/mesh/tet_quality.hpp>
#include <vtrecon/mesh/validate_scene.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>
#include <vtrecon/mesh/write_tet_mesh_files.hpp>
#include <vtrecon/viewer_offscreen/frame_section_plots.hpp>
#include <vtrecon/viewer_offscreen/write_standard_pictures.hpp>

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

// The ground truth and the sections compared with it, when there is one.
struct Truth {
  std::optional<TriMesh> mesh;
  std::optional<SectionsComparison> sections;
};

// --truth MESH, or the scene's reconstruction.ground_truth (a phantom's ground_truth.json).
Truth compare_with_truth(const Options& opt, const ReconstructOptions& ro, const FrameResult& r,
                         nlohmann::json& report) {
  Truth truth;
  if (!opt.truth.empty())
    truth.mesh = load_mesh(opt.truth);
  else if (!ro.ground_truth.empty())
    truth.mesh = load_ground_truth_cavity(fs::path(opt.scene).parent_path() / ro.ground_truth,
                                          opt.scene + ": /reconstruction/ground_truth");
  if (!truth.mesh) return truth;
  CompareSectionsOptions co;
  co.window_radius = ro.window_radius;
  truth.sections = compare_sections(r.sections, *truth.mesh, co);
  const SectionsComparison& sc = *truth.sections;
  report["sections_vs_truth"] = to_json(sc);
  spdlog::info("sections vs truth: {} compared, |area error| median {:.3f}%, p95 {:.3f}%, max {:.3f}%; polygon "
               "counts equal in {:.1f}%",
               sc.compared, 100 * sc.median_abs_error, 100 * sc.p95_abs_error, 100 * sc.max_abs_error,
               100 * sc.polygon_count_agreement);
  return truth;
}

// Isotropic remeshing keeps the labels and the rims between them and is certified again.
void remesh_certified(FrameResult& r, double edge_mm, const fs::path& out, nlohmann::json& report) {
  RemeshOptions rm;
  rm.target_edge_mm = edge_mm;
  RemeshResult rr = remesh_surface(r.surface, rm);
  report["remesh"] = {{"target_edge_mm", edge_mm}, {"faces", rr.mesh.num_faces()}, {"diagnostics", to_json(rr.diagnostics)}};
  r.surface = std::move(rr.mesh);
  save_mesh(r.surface, out / "cavity_remeshed.ply");
}

// Tetrahedral mesh of the certified surface, boundary labels carried to the boundary faces.
void write_volume_mesh(const TriMesh& surface, const std::vector<std::string>& formats, const fs::path& out,
                       nlohmann::json& report) {
  ProgressBar vbar("volume mesh");
  const VolumeMeshOptions vo;
  const auto tv = std::chrono::steady_clock::now();
  const VolumeMeshResult vm = mesh_volume(surface, vo, [&](double f) { vbar.update(f); });
  vbar.finish();
  const double volume_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count();
  const nlohmann::json written = write_tet_mesh_files(vm.mesh, out, "cavity", formats);
  const TetQuality q = tet_quality(vm.mesh);
  report["volume_mesh"] = {{"files", written}, {"quality", to_json(q)}, {"options", to_json(vo)},
                           {"diagnostics", to_json(vm.diagnostics)}, {"seconds", volume_seconds}};
  spdlog::info("volume mesh: {} tetrahedra in {:.1f} s", vm.mesh.T.rows(), volume_seconds);
}

// The certified surface in every format a reader might want (docs/outputs.md: labels in PLY, VTP and OBJ groups),
// compared with the truth, remeshed and meshed with tetrahedra on request. Returns the exit code so far.
int write_surface(FrameResult& r, const Truth& truth, const Options& opt, const fs::path& out,
                  nlohmann::json& report) {
  int exit_code = 0;
  if (!r.loft_error.empty()) {
    spdlog::error("{}; no surface written, see report.json", r.loft_error);
    exit_code = 1;
  }
  if (!r.certification) return exit_code;
  if (!r.certification->certified()) {
    std::string problems;
    for (const std::string& p : r.certification->problems) problems += (problems.empty() ? "" : "; ") + p;
    spdlog::error("the surface failed certification ({}); cavity.ply/stl not written, see report.json", problems);
    return 1;
  }
  for (const char* f : {"cavity.ply", "cavity.stl", "cavity.vtp", "cavity.obj"}) save_mesh(r.surface, out / f);
  if (truth.mesh) {
    const SurfaceComparison cmp = compare_surfaces(r.surface, *truth.mesh);
    report["surface_vs_truth"] = to_json(cmp);
    spdlog::info("surface vs truth: mean {:.4f} mm, p95 {:.4f} mm, max {:.4f} mm, volume error {:.3f}%", cmp.mean,
                 cmp.p95, cmp.max, 100 * cmp.volume_error);
  }
  if (opt.remesh > 0) remesh_certified(r, opt.remesh, out, report);
  if (opt.volume) write_volume_mesh(r.surface, opt.formats, out, report);
  return exit_code;
}

// One certified stretch: its file, and its comparisons with the truth (surface distances; volumes by sections when
// the truth is a closed lumen, an open reference tube having no area in its planes).
void write_stretch(const FrameResult& r, size_t k, const ReconstructOptions& ro, const Truth& truth,
                   bool truth_closed, const fs::path& out, nlohmann::json& j) {
  const Stretch& st = r.stretches[k];
  const PlaneRun run{st.first_plane, st.last_plane};
  const std::string file = "cavity_stretch_" + std::to_string(k) + ".ply";
  save_mesh(st.surface, out / file);
  j["file"] = file;
  if (truth.mesh) {
    const StretchComparison c = compare_stretch(st.surface, *truth.mesh, r.sections, run, ro.window_radius);
    j["vs_truth"] = to_json(c);
    spdlog::info("stretch {} (planes {}..{}, s {:.1f}..{:.1f} mm) vs truth: stretch -> truth mean {:.3f} p95 "
                 "{:.3f} mm; truth in range -> stretch mean {:.3f} p95 {:.3f} mm",
                 k, st.first_plane, st.last_plane, st.s_begin, st.s_end, c.stretch_to_reference.mean,
                 c.stretch_to_reference.p95, c.reference_to_stretch.mean, c.reference_to_stretch.p95);
  }
  if (!truth_closed || !truth.sections) return;
  const auto v = compare_stretch_volume(r.sections, *truth.sections, run, st.certification->check.volume);
  if (!v) return;
  j["volume"] = to_json(*v);
  spdlog::info("stretch {}: volume by sections {:.0f} mm3, truth by the same planes {:.0f} mm3 ({:+.1f}%), "
               "surface {:.0f} mm3",
               k, v->sections_mm3, v->truth_sections_mm3, 100 * v->error, v->surface_mm3);
}

// Stretches (runs of reconstructed planes lofted on their own, reconstruct_frame.hpp): each certified one is
// written as cavity_stretch_<k>.ply and all certified ones together as cavity_stretches.ply (one multi-component
// mesh, returned: the pictures show it); a stretch that failed certification is reported with its reason and never
// written.
TriMesh write_stretches(const FrameResult& r, const ReconstructOptions& ro, const Truth& truth, const fs::path& out,
                        nlohmann::json& report) {
  const bool truth_closed = truth.mesh && is_closed_manifold(*truth.mesh);
  nlohmann::json stretches = nlohmann::json::array();
  std::vector<const TriMesh*> certified;
  for (size_t k = 0; k < r.stretches.size(); ++k) {
    const Stretch& st = r.stretches[k];
    nlohmann::json j = stretch_report_json(st, k, static_cast<int>(k) == r.longest_stretch);
    if (st.certified()) {
      write_stretch(r, k, ro, truth, truth_closed, out, j);
      certified.push_back(&st.surface);
    }
    stretches.push_back(j);
  }
  TriMesh all = append_meshes(certified, "cavity_stretches");
  if (all.num_faces() > 0) save_mesh(all, out / "cavity_stretches.ply");
  report["stretches"] = stretches;
  return all;
}

// lateral.png, frontal.png, cavity pictures, the contact sheet of sections (each articulator's cut with the
// detected region) and the area function (against the truth's when there is one).
void write_pictures(const Scene& scene, const FrameResult& r, const Truth& truth, const TriMesh& stretch_union,
                    const fs::path& out, nlohmann::json& report) {
  const std::vector<SectionPlot> plots = frame_section_plots(r, scene);
  StandardPicturesOptions po;
  AreaCurve reference;
  if (truth.sections) {
    reference.label = "ground truth (same planes)";
    for (const SectionTruth& t : truth.sections->sections) {
      reference.s_mm.push_back(t.s);
      reference.area_mm2.push_back(t.truth_area);
    }
    po.reference = &reference;
  }
  const bool good = r.certification && r.certification->certified();
  const TriMesh* shown = stretch_union.num_faces() > 0 ? &stretch_union : good ? &r.surface : nullptr;
  const auto files = write_standard_pictures(scene, shown, plots, out, po);
  report["pictures"] = nlohmann::json::array();
  for (const auto& f : files) report["pictures"].push_back(f.filename().string());
}

// The 1D client reads the area function just written, exactly as `vtrecon acoustics DIR` would.
void run_acoustics(const fs::path& out, nlohmann::json& report) {
  const acoustics::AcousticsOptions ao;
  acoustics::AreaFunction af = acoustics::load_area_function(out);
  // formants.json names its input relative to the output directory, where it sits next to it: `out` is the
  // temporary staging directory (its name has the process id), renamed when the run ends.
  af.source = "area_function.csv";
  const acoustics::AcousticsResult ar = acoustics::analyse_tract(af, ao);
  acoustics::write_acoustics_outputs(ar, ao, out);
  report["acoustics"] = acoustics::formants_to_json(ar, ao);
}

ReconstructOptions options_of(const Options& opt, const Scene& scene) {
  ReconstructOptions ro = reconstruct_options_from_json(scene.reconstruction, opt.scene);
  if (!opt.method.empty()) set_reconstruct_option(ro, "method", opt.method);
  if (!opt.loft.empty()) set_reconstruct_option(ro, "loft", opt.loft);
  if (!opt.grid.empty()) set_reconstruct_option(ro, "grid", opt.grid);
  if (opt.spacing > 0) ro.spacing = opt.spacing;
  return ro;
}

int run(const Options& opt) {
  Scene scene = load_scene(opt.scene);
  const ReconstructOptions ro = options_of(opt, scene);
  validate_scene(scene);
  // Files go to a staging folder inside --out and are moved into place at the end: a failed or interrupted run
  // leaves nothing behind, and a second run on the same --out stops at once (output_staging.hpp).
  OutputStaging staging(opt.out, /*lock=*/true);

  spdlog::info("{}: {} articulators, grid {}, {} mm spacing, method {}, loft {}", opt.scene,
               scene.articulators.size(), grid_kind_name(ro.grid), ro.spacing, boundary_method_name(ro.method),
               loft_method_name(ro.loft));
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
  write_file_atomic(out / "sections.json",
                    [&](std::ostream& o) { o << sections_file_json(r.sections, names).dump(1) << '\n'; });
  write_file_atomic(out / "area_function.csv",
                    [&](std::ostream& o) { o << area_function_csv(area_function_rows(r.sections)); });

  // The frame's report (cavity/frame_outputs.hpp, shared with the Python package); the tool adds the rest.
  nlohmann::json report = frame_report_json(r, ro);
  report["scene"] = opt.scene;
  const Truth truth = compare_with_truth(opt, ro, r, report);
  int exit_code = write_surface(r, truth, opt, out, report);
  const TriMesh stretch_union = write_stretches(r, ro, truth, out, report);
  if (opt.render) write_pictures(scene, r, truth, stretch_union, out, report);
  if (opt.acoustics) run_acoustics(out, report);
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
  cmd->footer("Examples:\n  vtrecon reconstruct meshes/phantom_default/scene.json --out results/default\n  vtrecon reconstruct meshes/phantom_default/scene.json --out results/gc --method gc --loft branching");
  cmd->callback([opt, &action] { action = [opt] { return run(*opt); }; });
}

}  // namespace vtrecon::tool
