#include <vtrecon/mesh/map_boundary_nodes.hpp>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>

#include <vtrecon/error.hpp>

namespace vtrecon {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

// Barycentric coordinates of p (a point on or near triangle abc, the nearest point found by the tree), clamped to
// the triangle and renormalised.
Eigen::Vector3d barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
  const Eigen::Vector3d v0 = b - a, v1 = c - a, v2 = p - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0)) return {1.0 / 3, 1.0 / 3, 1.0 / 3};  // degenerate triangle: its centroid
  const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  Eigen::Vector3d bc(1 - v - w, v, w);
  bc = bc.cwiseMax(0.0);
  return bc / bc.sum();
}

std::vector<int> boundary_nodes(const TetMesh& mesh) {
  std::vector<int> n(mesh.B.data(), mesh.B.data() + mesh.B.size());
  std::sort(n.begin(), n.end());
  n.erase(std::unique(n.begin(), n.end()), n.end());
  return n;
}

}  // namespace

BoundaryNodeMap map_boundary_nodes(const TetMesh& mesh, const TriMesh& surface) {
  if (mesh.num_boundary_faces() == 0) throw InputError("map_boundary_nodes: the tet mesh has no boundary triangles");
  if (surface.num_faces() == 0) throw InputError("map_boundary_nodes: the surface has no faces");
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vi;
  for (int i = 0; i < surface.num_vertices(); ++i)
    vi.push_back(sm.add_vertex(Point(surface.V(i, 0), surface.V(i, 1), surface.V(i, 2))));
  std::vector<int> face_of_index;  // Surface_mesh face index -> input face (faces it refuses are skipped)
  for (int f = 0; f < surface.num_faces(); ++f) {
    const auto fi = sm.add_face(vi[surface.F(f, 0)], vi[surface.F(f, 1)], vi[surface.F(f, 2)]);
    if (fi != SurfaceMesh::null_face()) face_of_index.push_back(f);
  }
  if (face_of_index.size() != static_cast<size_t>(surface.num_faces()))
    throw InputError("map_boundary_nodes: the surface is not an oriented 2-manifold (" +
                     std::to_string(surface.num_faces() - face_of_index.size()) + " faces rejected)");
  Tree tree(faces(sm).first, faces(sm).second, sm);
  tree.accelerate_distance_queries();
  BoundaryNodeMap map;
  map.nodes = boundary_nodes(mesh);
  map.faces.resize(map.nodes.size());
  map.barycentric.resize(static_cast<Eigen::Index>(map.nodes.size()), 3);
  double sum = 0;
  for (size_t k = 0; k < map.nodes.size(); ++k) {
    const Eigen::Vector3d p = mesh.V.row(map.nodes[k]).transpose();
    const auto [q, prim] = tree.closest_point_and_primitive(Point(p.x(), p.y(), p.z()));
    const int f = face_of_index[static_cast<size_t>(prim.idx())];
    map.faces[k] = f;
    const Eigen::Vector3d b = barycentric(Eigen::Vector3d(q.x(), q.y(), q.z()), surface.V.row(surface.F(f, 0)),
                                          surface.V.row(surface.F(f, 1)), surface.V.row(surface.F(f, 2)));
    map.barycentric.row(static_cast<Eigen::Index>(k)) = b.transpose();
    const double d = std::sqrt(CGAL::to_double(CGAL::squared_distance(q, Point(p.x(), p.y(), p.z()))));
    map.max_distance_mm = std::max(map.max_distance_mm, d);
    sum += d;
  }
  map.mean_distance_mm = map.nodes.empty() ? 0.0 : sum / static_cast<double>(map.nodes.size());
  return map;
}

MatrixX3d mapped_positions(const BoundaryNodeMap& map, const TriMesh& surface) {
  MatrixX3d P(static_cast<Eigen::Index>(map.nodes.size()), 3);
  for (size_t k = 0; k < map.nodes.size(); ++k) {
    const int f = map.faces[k];
    if (f < 0 || f >= surface.num_faces())
      throw InputError("mapped_positions: the surface has " + std::to_string(surface.num_faces()) +
                       " faces, the map refers to face " + std::to_string(f) + " (not the same connectivity)");
    const Eigen::Index r = static_cast<Eigen::Index>(k);
    P.row(r) = map.barycentric(r, 0) * surface.V.row(surface.F(f, 0)) +
               map.barycentric(r, 1) * surface.V.row(surface.F(f, 1)) +
               map.barycentric(r, 2) * surface.V.row(surface.F(f, 2));
  }
  return P;
}

}  // namespace vtrecon
