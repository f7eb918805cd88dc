#include "phantom_boolean.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include <vtrecon/error.hpp>

namespace vtrecon::detail {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

SM to_sm(const TriMesh& m) {
  SM sm;
  std::vector<SM::Vertex_index> vs(m.V.rows());
  for (int i = 0; i < m.V.rows(); ++i) vs[i] = sm.add_vertex(K::Point_3(m.V(i, 0), m.V(i, 1), m.V(i, 2)));
  for (int f = 0; f < m.F.rows(); ++f) sm.add_face(vs[m.F(f, 0)], vs[m.F(f, 1)], vs[m.F(f, 2)]);
  return sm;
}

TriMesh from_sm(const SM& sm, const std::string& name) {
  TriMesh m;
  m.name = name;
  std::vector<int> index(sm.number_of_vertices() + sm.number_of_removed_vertices(), -1);
  m.V.resize(sm.number_of_vertices(), 3);
  int n = 0;
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    m.V.row(n) << p.x(), p.y(), p.z();
    index[v.idx()] = n++;
  }
  m.F.resize(sm.number_of_faces(), 3);
  int f = 0;
  for (auto fc : sm.faces()) {
    int c = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(fc), sm)) m.F(f, c++) = index[v.idx()];
    ++f;
  }
  return m;
}
}  // namespace

TriMesh mesh_boolean(const TriMesh& a, const TriMesh& b, BooleanOp op, const char* what) {
  SM sa = to_sm(a), sb = to_sm(b), out;
  bool ok = false;
  try {
    if (op == BooleanOp::union_) ok = PMP::corefine_and_compute_union(sa, sb, out);
    else if (op == BooleanOp::difference) ok = PMP::corefine_and_compute_difference(sa, sb, out);
    else ok = PMP::corefine_and_compute_intersection(sa, sb, out);
  } catch (const std::exception& e) {
    throw RunError(std::string("phantom: boolean operation failed for ") + what + ": " + e.what());
  }
  // Intersection points are rounded to doubles: a few near-collinear triangles can become exactly degenerate.
  if (ok) {
    PMP::remove_degenerate_faces(out);
    out.collect_garbage();
  }
  if (!ok || !CGAL::is_closed(out)) {
    throw RunError(std::string("phantom: boolean operation gave no closed result for ") + what);
  }
  return from_sm(out, a.name);
}

}  // namespace vtrecon::detail
