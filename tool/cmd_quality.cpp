// vtrecon quality: element quality of a tetrahedral mesh file (Gmsh MSH 4.1 or 2.2).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/read_tet_mesh.hpp>
#include <vtrecon/mesh/tet_quality.hpp>

namespace vtrecon::tool {

namespace {

struct QualityArgs {
  std::string file;
  bool json = false;
  double sliver_angle = 10.0;
  double require_min_dihedral = -1;
  double require_max_radius_edge = -1;
};

int run_quality(const QualityArgs& a) {
  const TetMesh mesh = read_tet_mesh(a.file);
  TetQualityOptions options;
  options.sliver_angle_deg = a.sliver_angle;
  const TetQuality q = tet_quality(mesh, options);
  if (a.json) {
    nlohmann::json j = to_json(q);
    j["file"] = a.file;
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s\n", a.file.c_str());
    std::printf("  nodes %d, tetrahedra %d, boundary triangles %d, volume %.3f mm^3\n", q.nodes, q.tets,
                q.boundary_faces, q.volume_mm3);
    std::printf("  radius-edge ratio     median %.3f  p99 %.3f  max %.3f\n", q.radius_edge_median, q.radius_edge_p99,
                q.radius_edge_max);
    std::printf("  min dihedral (deg)    min %.2f  p1 %.2f  median %.2f\n", q.min_dihedral_min_deg,
                q.min_dihedral_p1_deg, q.min_dihedral_median_deg);
    std::printf("  max dihedral (deg)    median %.2f  p99 %.2f  max %.2f\n", q.max_dihedral_median_deg,
                q.max_dihedral_p99_deg, q.max_dihedral_max_deg);
    std::printf("  aspect ratio          median %.3f  p99 %.3f  max %.3f\n", q.aspect_ratio_median, q.aspect_ratio_p99,
                q.aspect_ratio_max);
    std::printf("  slivers (< %.1f deg) %d, inverted %d\n", q.sliver_angle_deg, q.slivers, q.inverted);
    for (const auto& [label, count] : q.boundary_faces_per_label)
      std::printf("  boundary %-10s (label %3d): %7d triangles, %.2f mm^2\n", surface_label_name(label).c_str(),
                  label, count, q.boundary_area_per_label.at(label));
  }
  bool ok = true;
  if (a.require_min_dihedral >= 0 && !(q.min_dihedral_min_deg >= a.require_min_dihedral)) {
    std::fprintf(stderr, "quality: minimum dihedral angle %.3f deg is below the required %.3f deg\n",
                 q.min_dihedral_min_deg, a.require_min_dihedral);
    ok = false;
  }
  if (a.require_max_radius_edge >= 0 && !(q.radius_edge_max <= a.require_max_radius_edge)) {
    std::fprintf(stderr, "quality: maximum radius-edge ratio %.3f exceeds the required %.3f\n", q.radius_edge_max,
                 a.require_max_radius_edge);
    ok = false;
  }
  if (q.inverted > 0 && (a.require_min_dihedral >= 0 || a.require_max_radius_edge >= 0)) {
    std::fprintf(stderr, "quality: %d inverted tetrahedra\n", q.inverted);
    ok = false;
  }
  return ok ? 0 : 1;
}

}  // namespace

void register_quality(CLI::App& app, Action& action) {
  auto args = std::make_shared<QualityArgs>();
  CLI::App* sub = app.add_subcommand(
      "quality",
      "Quality of a tetrahedral mesh (Gmsh MSH 4.1 or 2.2, ASCII): element counts, volume, radius-edge ratio, "
      "minimum and maximum dihedral angles (min, 1st/99th percentile, median), aspect ratio, slivers, inverted "
      "elements and boundary triangles per label. Exit 0 on success, 1 when a --require-* bound fails, 2 on bad "
      "input.");
  sub->add_option("mesh", args->file, "Tetrahedral mesh file (.msh)")->required();
  sub->add_flag("--json", args->json, "Print the report as JSON on stdout instead of text");
  sub->add_option("--sliver-angle", args->sliver_angle,
                  "A tetrahedron whose smallest dihedral angle is below this many degrees counts as a sliver")
      ->check(CLI::Range(0.0, 70.5));
  sub->add_option("--require-min-dihedral", args->require_min_dihedral,
                  "Exit 1 when the smallest dihedral angle is below this many degrees (or any element is inverted)")
      ->check(CLI::Range(0.0, 70.5));
  sub->add_option("--require-max-radius-edge", args->require_max_radius_edge,
                  "Exit 1 when the largest radius-edge ratio exceeds this (or any element is inverted)")
      ->check(CLI::PositiveNumber);
  sub->footer("Example:\n  vtrecon quality results/default/cavity.msh --require-min-dihedral 10");
  sub->callback([args, &action] { action = [args] { return run_quality(*args); }; });
}

}  // namespace vtrecon::tool
