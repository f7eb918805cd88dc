// Baseline (not library API): the cavity as CGAL 3D alpha wrapping seeded inside it. The wrap is grown from seeds
// on the scene's midline instead of from infinity, so the surface it stops at is the inner wrap of the union of all
// articulator triangles: the cavity. Open ends would let the carving escape to the outside, so the ends are closed
// the way a user would: a square cap normal to the midline at the glottis and at the lips.
//
// CGAL 5.5 pitfall: `seed_points` is read from the OUTPUT named-parameter pack; passed in the input pack it is
// silently ignored and the result is the outer wrap.
//
//   alpha_wrap_cavity SCENE --alpha 1 --offset 0.05 --out cavity.ply
// prints one JSON line: time, peak memory, faces, volume.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <array>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/scene_io.hpp>

#include "baseline_cli.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;

// Two triangles spanning a square of half-size `half` centred at `c`, normal to `n`.
void add_cap(const Eigen::Vector3d& c, const Eigen::Vector3d& n, double half, std::vector<Point>& pts,
             std::vector<std::array<std::size_t, 3>>& faces) {
  const Eigen::Vector3d t = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = n.cross(t).normalized(), v = n.cross(u).normalized();
  const std::size_t b = pts.size();
  for (const auto& [a, bb] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
    const Eigen::Vector3d p = c + half * (a * u + bb * v);
    pts.emplace_back(p.x(), p.y(), p.z());
  }
  faces.push_back({b, b + 1, b + 2});
  faces.push_back({b, b + 2, b + 3});
}

int run(const std::string& scene_file, double alpha, double offset, double cap_half, const std::string& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const vtrecon::Scene scene = vtrecon::load_scene(scene_file);
  const auto& mid = scene.landmarks.midline;
  if (mid.size() < 3)
    throw vtrecon::InputError(scene_file + ": /landmarks/midline: expected at least 3 points (the seeds)");

  std::vector<Point> pts;
  std::vector<std::array<std::size_t, 3>> faces;
  for (const vtrecon::Articulator& a : scene.articulators) {
    const std::size_t b = pts.size();
    for (int i = 0; i < a.mesh.num_vertices(); ++i) pts.emplace_back(a.mesh.V(i, 0), a.mesh.V(i, 1), a.mesh.V(i, 2));
    for (int f = 0; f < a.mesh.num_faces(); ++f)
      faces.push_back({b + static_cast<std::size_t>(a.mesh.F(f, 0)), b + static_cast<std::size_t>(a.mesh.F(f, 1)),
                       b + static_cast<std::size_t>(a.mesh.F(f, 2))});
  }
  add_cap(mid.front(), (mid[1] - mid[0]).normalized(), cap_half, pts, faces);
  add_cap(mid.back(), (mid[mid.size() - 1] - mid[mid.size() - 2]).normalized(), cap_half, pts, faces);

  // Interior midline points only: the end points lie on the caps, inside the offset, and CGAL would drop them.
  std::vector<Point> seeds;
  for (std::size_t i = 1; i + 1 < mid.size(); ++i) seeds.emplace_back(mid[i].x(), mid[i].y(), mid[i].z());

  Mesh wrap;
  const auto t1 = std::chrono::steady_clock::now();
  CGAL::alpha_wrap_3(pts, faces, alpha, offset, wrap, CGAL::parameters::default_values(),
                     CGAL::parameters::seed_points(seeds));
  const double wrap_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  if (wrap.number_of_faces() == 0) throw vtrecon::RunError("alpha wrap produced no surface (seeds rejected?)");

  // The carved region is the wrap's "outside": its faces point into the cavity. Report the cavity outward.
  double volume = CGAL::Polygon_mesh_processing::volume(wrap);
  if (volume < 0) {
    CGAL::Polygon_mesh_processing::reverse_face_orientations(wrap);
    volume = -volume;
  }
  vtrecon::TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(wrap.number_of_vertices()), 3);
  m.F.resize(static_cast<Eigen::Index>(wrap.number_of_faces()), 3);
  for (auto v : wrap.vertices()) {
    const Point& p = wrap.point(v);
    m.V.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  Eigen::Index r = 0;
  for (auto f : wrap.faces()) {
    int c = 0;
    for (auto v : CGAL::vertices_around_face(wrap.halfedge(f), wrap)) m.F(r, c++) = static_cast<int>(v.idx());
    ++r;
  }
  vtrecon::save_mesh(m, out);
  const double total_s = vtrecon::baseline::seconds_since(t0);
  return vtrecon::baseline::report({{"tool", "alpha_wrap_cavity"}, {"alpha_mm", alpha}, {"offset_mm", offset},
                                    {"seeds", seeds.size()}, {"input_triangles", faces.size()}, {"wrap_time_s", wrap_s},
                                    {"total_time_s", total_s}, {"faces", m.num_faces()}, {"volume_mm3", volume},
                                    {"out", out}});
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Baseline: the vocal-tract cavity by CGAL 3D alpha wrapping seeded on the scene's midline"};
  std::string scene, out;
  double alpha = 1.0, offset = 0.05, cap = 40.0;
  app.add_option("scene", scene, "Scene file (JSON)")->required();
  app.add_option("--alpha", alpha, "Alpha (mm): gaps narrower than about this are not entered")
      ->check(CLI::PositiveNumber);
  app.add_option("--offset", offset, "Offset (mm): the wrap lies this far from the input")->check(CLI::PositiveNumber);
  app.add_option("--cap", cap, "Half-size (mm) of the square caps closing the glottis and lip ends")
      ->check(CLI::PositiveNumber);
  app.add_option("-o,--out", out, "Output cavity mesh (.ply/.obj/.stl)")->required();
  return vtrecon::baseline::run_main(app, argc, argv, "alpha_wrap_cavity", scene,
                                     [&] { return run(scene, alpha, offset, cap, out); });
}
