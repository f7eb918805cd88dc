// Baseline (not library API): the tetrahedral mesh of a closed labelled surface made by Gmsh instead of CGAL Mesh_3,
// so that both meshers can be measured by the same code (`vtrecon quality FILE --json`).
//
//  * --mode keep (default): the input triangles are the boundary. One discrete surface per label, one discrete
//    volume bounded by them, 3D Delaunay (or HXT) inside. Labels are carried exactly; nothing on the boundary moves,
//    so the boundary quality is the input's.
//  * --mode remesh: classifySurfaces(--angle) + createGeometry, then the surface is remeshed at --size and the
//    volume meshed. Gmsh's classification knows only angles, so each new surface gets the label most of its
//    triangles lie nearest to (reported as label_agreement: 1 means every sampled triangle agreed).
//
// Single thread by default (General.NumThreads = 1) for a fair figure against sequential Mesh_3.
//
//   gmsh_volume SURFACE.ply -o out.msh [--mode keep|remesh] [--size 2.5] [--algorithm delaunay|hxt]
// prints one JSON object: seconds per stage, peak memory, tets, surface volume.

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <gmsh.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/write_tet_mesh.hpp>

#include "baseline_cli.hpp"

namespace {

using vtrecon::baseline::seconds_since;

double signed_volume(const vtrecon::TriMesh& m) {
  double v = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

// Same physical tags as write_tet_mesh, so read_tet_mesh maps them back to the same labels.
int physical_tag(int label) { return label > 0 ? label : vtrecon::kUnknownPhysicalTag; }

struct Args {
  std::string surface, out, mode = "keep", algorithm = "delaunay";
  double size = 2.5, angle_deg = 40.0;
  int threads = 1, optimize_netgen = 0;  // Debian's libgmsh 4.8 is built without Netgen
  bool verbose = false;
};

// Input faces grouped by label, the way Gmsh wants them: one discrete surface entity per label.
std::map<int, std::vector<Eigen::Index>> faces_by_label(const vtrecon::TriMesh& m) {
  std::map<int, std::vector<Eigen::Index>> by;
  const bool labelled = m.labels.size() == m.F.rows();
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) by[labelled ? m.labels(f) : vtrecon::surface_label::unknown].push_back(f);
  return by;
}

// The label of each remeshed surface: majority vote of the input labels nearest to up to 32 of its triangle
// centroids (brute force over the input face centroids: a few surfaces times 32 samples stays well under a second).
nlohmann::json label_remeshed_surfaces(const vtrecon::TriMesh& input, std::map<int, std::vector<int>>& groups) {
  const bool labelled = input.labels.size() == input.F.rows();
  Eigen::MatrixX3d centroid(input.F.rows(), 3);
  for (Eigen::Index f = 0; f < input.F.rows(); ++f)
    centroid.row(f) = (input.V.row(input.F(f, 0)) + input.V.row(input.F(f, 1)) + input.V.row(input.F(f, 2))) / 3.0;
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  int samples = 0, agreeing = 0;
  for (const auto& [dim, tag] : surfaces) {
    std::vector<std::size_t> elements, nodes;
    gmsh::model::mesh::getElementsByType(2, elements, nodes, tag);
    const std::size_t n = elements.size();
    std::map<int, int> votes;
    const std::size_t step = std::max<std::size_t>(1, n / 32);
    for (std::size_t e = 0; e < n; e += step) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        std::vector<double> coord, param;
        gmsh::model::mesh::getNode(nodes[3 * e + k], coord, param);
        c += Eigen::Vector3d(coord[0], coord[1], coord[2]) / 3.0;
      }
      Eigen::Index best = 0;
      (centroid.rowwise() - c.transpose()).rowwise().squaredNorm().minCoeff(&best);
      ++votes[labelled ? input.labels(best) : vtrecon::surface_label::unknown];
    }
    if (votes.empty()) continue;
    const auto top = std::max_element(votes.begin(), votes.end(),
                                      [](const auto& a, const auto& b) { return a.second < b.second; });
    groups[top->first].push_back(tag);
    for (const auto& [label, count] : votes) {
      samples += count;
      if (label == top->first) agreeing += count;
    }
  }
  return {{"surfaces", surfaces.size()}, {"label_agreement", samples ? double(agreeing) / samples : 0.0}};
}

int run(const Args& a) {
  const auto t_all = std::chrono::steady_clock::now();
  const vtrecon::TriMesh input = vtrecon::load_mesh(a.surface);
  const double surface_volume = signed_volume(input);
  const double seconds_load = seconds_since(t_all);

  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", a.verbose ? 1 : 0);
  gmsh::option::setNumber("General.NumThreads", a.threads);
  gmsh::option::setNumber("Mesh.MeshSizeMax", a.size);
  gmsh::option::setNumber("Mesh.Algorithm3D", a.algorithm == "hxt" ? 10 : 1);
  gmsh::option::setNumber("Mesh.Optimize", 1);
  gmsh::option::setNumber("Mesh.OptimizeNetgen", a.optimize_netgen);
  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::option::setNumber("Mesh.Binary", 0);
  gmsh::model::add("cavity");

  // Gmsh node tags start at 1; every node goes on the first surface, the other surfaces' triangles refer to them.
  const auto by_label = faces_by_label(input);
  std::vector<int> surface_tags;
  std::map<int, std::vector<int>> groups;  // label -> surface entities
  int next = 1;
  for (const auto& [label, faces] : by_label) {
    surface_tags.push_back(gmsh::model::addDiscreteEntity(2, next));
    groups[label].push_back(next);
    ++next;
  }
  {
    std::vector<std::size_t> tags(input.V.rows());
    std::vector<double> coord(3 * input.V.rows());
    for (Eigen::Index v = 0; v < input.V.rows(); ++v) {
      tags[v] = static_cast<std::size_t>(v) + 1;
      for (int k = 0; k < 3; ++k) coord[3 * v + k] = input.V(v, k);
    }
    gmsh::model::mesh::addNodes(2, surface_tags.front(), tags, coord);
  }
  std::size_t element = 1;
  int s = 0;
  for (const auto& [label, faces] : by_label) {
    std::vector<std::size_t> etags, enodes;
    for (Eigen::Index f : faces) {
      etags.push_back(element++);
      for (int k = 0; k < 3; ++k) enodes.push_back(static_cast<std::size_t>(input.F(f, k)) + 1);
    }
    gmsh::model::mesh::addElementsByType(surface_tags[s++], 2, etags, enodes);
  }

  nlohmann::json labelling;
  double seconds_surface = 0;
  const auto t_surface = std::chrono::steady_clock::now();
  if (a.mode == "remesh") {
    gmsh::model::mesh::classifySurfaces(a.angle_deg * M_PI / 180.0, true, true, M_PI);
    gmsh::model::mesh::createGeometry();
    gmsh::vectorpair surfaces;
    gmsh::model::getEntities(surfaces, 2);
    surface_tags.clear();
    for (const auto& st : surfaces) surface_tags.push_back(st.second);
    const int loop = gmsh::model::geo::addSurfaceLoop(surface_tags);
    gmsh::model::geo::addVolume({loop}, 1);
    gmsh::model::geo::synchronize();
    gmsh::model::mesh::generate(2);
    seconds_surface = seconds_since(t_surface);
    groups.clear();
    labelling = label_remeshed_surfaces(input, groups);
  } else {
    // A discrete volume (addDiscreteEntity(3)) is never meshed by Gmsh 4.8 ("No elements in volume"): the volume
    // must be a built-in-kernel volume bounded by the discrete surfaces.
    const int loop = gmsh::model::geo::addSurfaceLoop(surface_tags);
    gmsh::model::geo::addVolume({loop}, 1);
    gmsh::model::geo::synchronize();
  }

  const auto t_volume = std::chrono::steady_clock::now();
  gmsh::model::mesh::generate(3);
  const double seconds_volume = seconds_since(t_volume);

  for (const auto& [label, tags] : groups) {
    const int pt = physical_tag(label);
    gmsh::model::addPhysicalGroup(2, tags, pt);
    gmsh::model::setPhysicalName(2, pt, vtrecon::surface_label_name(label));
  }
  gmsh::model::addPhysicalGroup(3, {1}, 1);
  gmsh::model::setPhysicalName(3, 1, "cavity");

  std::vector<std::size_t> tets, tet_nodes;
  gmsh::model::mesh::getElementsByType(4, tets, tet_nodes);
  if (tets.empty()) {
    gmsh::finalize();
    throw vtrecon::RunError("gmsh_volume: Gmsh produced no tetrahedra for " + a.surface +
                            " (is the surface closed and free of self-intersections?)");
  }
  const std::filesystem::path out(a.out), tmp(a.out + ".tmp.msh");
  gmsh::write(tmp.string());
  gmsh::finalize();
  std::filesystem::rename(tmp, out);

  nlohmann::json j = {{"surface", a.surface},
                      {"out", a.out},
                      {"mode", a.mode},
                      {"algorithm", a.algorithm},
                      {"size_mm", a.size},
                      {"threads", a.threads},
                      {"input_faces", input.F.rows()},
                      {"labels", by_label.size()},
                      {"surface_volume_mm3", surface_volume},
                      {"tets", tets.size()},
                      {"seconds_load", seconds_load},
                      {"seconds_surface", seconds_surface},
                      {"seconds_volume", seconds_volume},
                      {"seconds_total", seconds_since(t_all)}};
  if (!labelling.is_null()) j["labelling"] = labelling;
  return vtrecon::baseline::report(std::move(j));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Tetrahedral mesh of a closed labelled surface with Gmsh (baseline beside vtrecon volume)"};
  Args a;
  app.add_option("surface", a.surface, "closed surface (PLY keeps labels; anything load_mesh reads)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-o,--out", a.out, "output .msh (Gmsh MSH 4.1 ASCII)")->required();
  app.add_option("--mode", a.mode, "keep: input triangles are the boundary; remesh: classify + remesh at --size")
      ->check(CLI::IsMember({"keep", "remesh"}));
  app.add_option("--algorithm", a.algorithm, "3D algorithm: delaunay (Mesh.Algorithm3D 1) or hxt (10)")
      ->check(CLI::IsMember({"delaunay", "hxt"}));
  app.add_option("--size", a.size, "largest element size, mm (Mesh.MeshSizeMax)")->check(CLI::PositiveNumber);
  app.add_option("--angle", a.angle_deg, "remesh: classifySurfaces feature angle, degrees")->check(CLI::Range(1.0, 180.0));
  app.add_option("--threads", a.threads, "General.NumThreads")->check(CLI::Range(1, 256));
  app.add_option("--netgen", a.optimize_netgen, "Mesh.OptimizeNetgen (0 or 1; needs a Gmsh built with Netgen, Debian's is not)")->check(CLI::Range(0, 1));
  app.add_flag("-v,--verbose", a.verbose, "Gmsh's own log on the terminal");
  return vtrecon::baseline::run_main(app, argc, argv, "gmsh_volume", a.surface, [&] { return run(a); });
}
