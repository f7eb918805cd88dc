// vtrecon volume: tetrahedral mesh of a closed, labelled surface file, written in the formats solvers read.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output_staging.hpp"
#include "progress.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/tet_quality.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>
#include <vtrecon/mesh/write_tet_mesh.hpp>

namespace vtrecon::tool {

namespace {

struct VolumeArgs {
  std::string surface;
  std::vector<std::string> outputs;
  std::string format;
  std::string report;
  bool json = false;
  std::string domain = "implicit";
  VolumeMeshOptions options;
};

int run_volume(VolumeArgs a) {
  a.options.domain = a.domain == "polyhedral" ? VolumeDomain::polyhedral : VolumeDomain::implicit;
  const TriMesh surface = load_mesh(a.surface);
  if (!surface.has_labels())
    spdlog::warn("{}: no face labels (PLY face property \"label\"): every boundary triangle gets label 'unknown'",
                 a.surface);
  ProgressBar bar("volume mesh");
  VolumeMeshResult r = tetrahedralize(surface, a.options, [&bar](double f) { bar.update(f); });
  bar.finish();
  WriteTetMeshOptions w;
  if (!a.format.empty()) w.format = tet_mesh_format_from_name(a.format);
  // Each output is written into a staging folder beside it and moved into place once all are written, so an
  // interrupted export (SIGINT) or a failed one leaves no file behind (output_staging.hpp).
  std::map<std::string, std::unique_ptr<OutputStaging>> staging;
  for (const auto& out : a.outputs) {
    const std::string folder = std::filesystem::path(out).parent_path().string();
    auto& st = staging[folder];
    if (!st) st = std::make_unique<OutputStaging>(folder, /*lock=*/false);
    write_tet_mesh(r.mesh, st->dir() / std::filesystem::path(out).filename(), w);
  }
  for (auto& [folder, st] : staging) st->commit();
  for (const auto& out : a.outputs) spdlog::info("wrote {}", out);
  const TetQuality q = tet_quality(r.mesh);
  nlohmann::json j = {{"surface", a.surface},
                      {"outputs", a.outputs},
                      {"options", to_json(a.options)},
                      {"diagnostics", to_json(r.diagnostics)},
                      {"quality", to_json(q)}};
  if (!a.report.empty()) {
    write_file_atomic(a.report, [&](std::ostream& f) { f << j.dump(2) << "\n"; });
  }
  if (a.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%d nodes, %d tetrahedra, %d boundary triangles, volume %.3f mm^3 (surface %.3f mm^3)\n", q.nodes,
                q.tets, q.boundary_faces, q.volume_mm3,
                r.diagnostics.input_check.value("volume_mm3", r.diagnostics.input_check.value("volume", 0.0)));
    std::printf("min dihedral %.2f deg, max radius-edge %.3f, slivers (< 10 deg) %d, inverted %d, meshed in %.2f s\n",
                q.min_dihedral_min_deg, q.radius_edge_max, q.slivers, q.inverted,
                r.diagnostics.seconds_refine + r.diagnostics.seconds_optimise);
  }
  return 0;
}

}  // namespace

void register_volume(CLI::App& app, Action& action) {
  auto args = std::make_shared<VolumeArgs>();
  auto& o = args->options;
  CLI::App* sub = app.add_subcommand(
      "volume",
      "Tetrahedral mesh (CGAL Mesh_3) of a closed, labelled surface (PLY with face property \"label\", or any mesh "
      "format: then unlabelled). The surface must pass `vtrecon check` certification. Writes .msh (Gmsh 4.1, or "
      "--format msh22), .vtu, .mesh (MEDIT), .node (TetGen .node/.ele/.face) or the boundary as .stl/.obj/.ply. "
      "Exit 0 on success, 1 when meshing fails, 2 on bad input (including an uncertified surface).");
  sub->add_option("surface", args->surface, "Closed surface mesh file, mm")->required();
  sub->add_option("-o,--output", args->outputs, "Output file(s); the extension chooses the format")->required();
  sub->add_option("--format", args->format, "Force a format: msh41, msh22, vtu, vtu-ascii, medit, tetgen, surface");
  sub->add_option("--report", args->report, "Write options, diagnostics and quality as JSON to this file");
  sub->add_flag("--json", args->json, "Print options, diagnostics and quality as JSON on stdout");
  sub->add_option("--facet-angle", o.facet_angle_deg, "Lower bound on boundary facet angles, degrees (<= 30)")->capture_default_str();
  sub->add_option("--facet-size", o.facet_size_mm, "Upper bound on boundary facet size, mm")->capture_default_str();
  sub->add_option("--facet-distance", o.facet_distance_mm, "Upper bound on facet-to-surface distance, mm")->capture_default_str();
  sub->add_option("--edge-size", o.edge_size_mm, "Upper bound on edge length along label borders, mm")->capture_default_str();
  sub->add_option("--radius-edge", o.cell_radius_edge_ratio, "Upper bound on tetrahedron radius-edge ratio (>= 2)")->capture_default_str();
  sub->add_option("--cell-size", o.cell_size_mm, "Upper bound on tetrahedron circumradius, mm")->capture_default_str();
  sub->add_option("--max-vertices", o.max_vertices,
                  "Budget: refinement vertices before Mesh_3 is stopped (RunError); 0 = automatic (10x expected)")
      ->capture_default_str();
  sub->add_option("--max-feature-edges", o.max_feature_edges,
                  "Budget: input edges on protected feature curves before protection is refused (RunError)")
      ->capture_default_str();
  sub->add_option("--label-border-angle", o.label_border_angle_deg,
                  "Protect the inlet/outlet cap rims where the surface bends by more than this many degrees; 0 "
                  "protects them everywhere")
      ->capture_default_str();
  sub->add_option("--domain", args->domain, "How Mesh_3 sees the surface: implicit (inside test, robust) or polyhedral")
      ->check(CLI::IsMember({"implicit", "polyhedral"}))
      ->capture_default_str();
  sub->add_flag("--protect-all-label-borders", o.protect_all_label_borders,
                "Protect every border between two labels (wall/bridge seams too), not only the cap rims");
  sub->add_option("--feature-angle", o.feature_angle_deg,
                  "Also protect any edge bending by more than this many degrees (0: none)")
      ->capture_default_str();
  sub->add_flag("--odt", o.odt, "Run ODT smoothing (iteration limited)");
  sub->add_option("--odt-iterations", o.odt_max_iterations, "ODT iteration limit")->capture_default_str();
  sub->add_flag("--lloyd", o.lloyd, "Run Lloyd smoothing (iteration limited)");
  sub->add_option("--lloyd-iterations", o.lloyd_max_iterations, "Lloyd iteration limit")->capture_default_str();
  sub->add_flag("!--no-perturb", o.perturb, "Skip sliver perturbation");
  sub->add_flag("!--no-exude", o.exude, "Skip sliver exudation");
  sub->add_option("--sliver-bound", o.sliver_bound_deg, "Exudation target dihedral angle, degrees")->capture_default_str();
  sub->add_option("--perturb-bound", o.perturb_bound_deg, "Perturbation target dihedral angle, degrees")->capture_default_str();
  sub->add_option("--perturb-max-radius-edge", o.perturb_max_radius_edge, "Perturbation also repairs (and never makes) elements above this radius-edge ratio; 0: off")->capture_default_str();
  sub->add_flag("--exude-first", o.exude_before_perturb, "Also exude before perturbing (perturbation sees fewer slivers)");
  sub->add_option("--boundary-relative-error", o.boundary_relative_error,
                  "Implicit domain: bisection accuracy relative to the domain's diameter")->capture_default_str();
  sub->add_option("--seed", o.seed, "Seed of every random choice (same input and seed: same mesh)")->capture_default_str();
  sub->footer("Example:\n  vtrecon volume results/default/cavity.ply -o results/default/cavity.msh");
  sub->callback([args, &action] { action = [args] { return run_volume(*args); }; });
}

}  // namespace vtrecon::tool
