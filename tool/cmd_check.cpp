// vtrecon check: certify meshes (single files, FEM models or every articulator of a scene).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/fem_io.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/scene_io.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::tool {

namespace fs = std::filesystem;

namespace {

struct CheckArgs {
  std::vector<std::string> files;
  bool json = false;
  bool require_closed = false;
  bool require_certified = false;
  bool no_self_intersections = false;
  double weld_tolerance = 0;
  std::string units = "mm";
  std::string output;
};

struct Checked {
  std::string source;   // file given on the command line
  std::string kind;     // mesh, fem or scene
  std::string name;     // mesh or articulator name
  std::string role;     // articulator role (scenes only)
  std::string file;     // the mesh file
  MeshCheck check;
};

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

Units parse_units(const std::string& u) {
  if (u == "cm") return Units::cm;
  if (u == "m") return Units::m;
  return Units::mm;
}

std::string yes(bool b) { return b ? "yes" : "NO"; }

std::string fmt3(const QualityStats& s, int precision) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.*f/%.*f/%.*f", precision, s.min, precision, s.median, precision, s.max);
  return buf;
}

void print_table(const std::vector<Checked>& rows) {
  std::printf("%-22s %-10s %8s %8s %5s %9s %6s %6s %6s %6s %6s %6s %6s %12s %11s %17s %20s\n", "mesh", "role",
              "vertices", "faces", "comp", "bnd e/l", "nm e", "nm v", "orient", "closed", "outwd", "selfx", "degen",
              "volume_mm3", "area_mm2", "min angle deg", "aspect ratio");
  for (const Checked& r : rows) {
    const MeshCheck& c = r.check;
    char bnd[32];
    std::snprintf(bnd, sizeof bnd, "%d/%d", c.boundary_edges, c.boundary_loops);
    std::printf("%-22s %-10s %8d %8d %5d %9s %6d %6d %6s %6s %6s %6s %6d %12.1f %11.1f %17s %20s\n",
                r.name.substr(0, 22).c_str(), r.role.empty() ? "-" : r.role.c_str(), c.vertices, c.faces,
                c.components, bnd, c.non_manifold_edges, c.non_manifold_vertices, yes(c.oriented).c_str(),
                yes(c.closed).c_str(), yes(c.outward).c_str(),
                c.self_intersections < 0 ? "-" : std::to_string(c.self_intersections).c_str(), c.degenerate_faces,
                c.volume, c.area, fmt3(c.min_angle_deg, 1).c_str(), fmt3(c.aspect_ratio, 2).c_str());
  }
  for (const Checked& r : rows) {
    const auto p = r.check.problems();
    std::string line;
    for (const auto& s : p) line += (line.empty() ? "" : "; ") + s;
    std::printf("%s: %s\n", r.name.c_str(), p.empty() ? "certified" : line.c_str());
  }
}

int run_check(const CheckArgs& a) {
  CheckOptions co;
  co.self_intersections = !a.no_self_intersections;
  LoadOptions lo;
  lo.units = parse_units(a.units);
  lo.weld_tolerance_mm = a.weld_tolerance;

  // Load everything first: bad input fails before any report is written.
  struct Item {
    std::string source, kind, name, role, file;
    TriMesh mesh;
  };
  std::vector<Item> items;
  for (const std::string& f : a.files) {
    const fs::path p = f;
    const std::string ext = lower_ext(p);
    if (ext == ".json") {
      Scene s = load_scene(p);
      spdlog::debug("{}: scene with {} articulators", f, s.articulators.size());
      for (Articulator& art : s.articulators)
        items.push_back({f, "scene", art.name, role_name(art.role), art.file.string(), std::move(art.mesh)});
    } else if (ext == ".node" || ext == ".elem" || ext == ".ele") {
      fs::path node = p;
      node.replace_extension(".node");
      TriMesh m = load_fem_surface(node, lo);
      spdlog::debug("{}: FEM outer surface with {} vertices, {} faces", f, m.num_vertices(), m.num_faces());
      items.push_back({f, "fem", node.stem().string(), "", node.string(), std::move(m)});
    } else {
      TriMesh m = load_mesh(p, lo);
      spdlog::debug("{}: {} vertices, {} faces", f, m.num_vertices(), m.num_faces());
      items.push_back({f, "mesh", m.name, "", f, std::move(m)});
    }
  }

  std::vector<Checked> rows;
  ProgressBar bar("check");
  for (size_t i = 0; i < items.size(); ++i) {
    bar.update(static_cast<double>(i) / static_cast<double>(items.size()));
    Item& it = items[i];
    spdlog::debug("checking {}", it.name);
    rows.push_back({it.source, it.kind, it.name, it.role, it.file, check_mesh(it.mesh, co)});
  }
  bar.update(1.0);
  bar.finish();

  int failed = 0;
  for (const Checked& r : rows) {
    const bool bad = (a.require_closed && !r.check.closed) || (a.require_certified && !r.check.certified());
    if (bad) ++failed;
  }

  nlohmann::json report;
  report["meshes"] = nlohmann::json::array();
  for (const Checked& r : rows) {
    nlohmann::json j{{"source", r.source}, {"kind", r.kind}, {"name", r.name}, {"file", r.file}};
    if (!r.role.empty()) j["role"] = r.role;
    j["check"] = to_json(r.check);
    report["meshes"].push_back(j);
  }
  report["require_closed"] = a.require_closed;
  report["require_certified"] = a.require_certified;
  report["failed"] = failed;

  if (!a.output.empty()) {
    write_file_atomic(a.output, [&](std::ostream& o) { o << report.dump(2) << "\n"; });
    spdlog::debug("report written to {}", a.output);
  }
  if (a.json) std::cout << report.dump(2) << std::endl;
  else print_table(rows);

  if (failed > 0) {
    spdlog::error("{} of {} meshes failed {}", failed, rows.size(),
                  a.require_certified ? "certification (--require-certified)" : "the closedness test (--require-closed)");
    return 1;
  }
  return 0;
}

}  // namespace

void register_check(CLI::App& app, Action& action) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* sub = app.add_subcommand(
      "check",
      "Check meshes: counts, components, boundary edges/loops, non-manifold edges/vertices, orientation, closed, "
      "outward, self-intersections, degenerate faces, volume, area, min angle, aspect ratio. Takes mesh files "
      "(any format assimp reads; PLY with labels), FEM models (.node with .elem/.ele) or scene files (.json: every "
      "articulator). Exit 0 when every file was read and checked (open meshes are reported, not failed, unless "
      "--require-closed or --require-certified), 1 when a --require-* test fails, 2 on bad input.");
  sub->add_option("files", args->files, "Mesh files, FEM .node files or scene .json files")
      ->required();
  sub->add_flag("--json", args->json, "Print the report as JSON on stdout instead of a table");
  sub->add_option("-o,--output", args->output, "Also write the JSON report to this file (atomically)");
  sub->add_flag("--require-closed", args->require_closed, "Exit 1 when any mesh is open (has boundary edges)");
  sub->add_flag("--require-certified", args->require_certified,
                "Exit 1 when any mesh is not certified (closed, manifold, oriented, outward, no self-intersections, "
                "no degenerate faces)");
  sub->add_flag("--no-self-intersections", args->no_self_intersections,
                "Skip the self-intersection test (the slowest one); such meshes cannot be certified");
  sub->add_option("--weld-tolerance", args->weld_tolerance,
                  "Merge vertices closer than this many mm when loading mesh files (default 0: identical positions)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--units", args->units, "Units of mesh and FEM files given directly (scenes name their own)")
      ->check(CLI::IsMember({"mm", "cm", "m"}));
  sub->footer("Examples:\n  vtrecon check meshes/artisynth_badin/scene.json\n  vtrecon check surface.ply --require-certified\n  vtrecon check a.stl b.ply -o report.json");
  sub->callback([args, &action] { action = [args] { return run_check(*args); }; });
}

}  // namespace vtrecon::tool
