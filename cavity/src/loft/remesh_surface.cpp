#include <vtrecon/cavity/remesh_surface.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <chrono>

#include <vtrecon/cavity/certify_surface.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/self_intersections.hpp>

namespace vtrecon {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;

namespace {

// One isotropic remeshing of `in`, leaving the input faces flagged in `keep` as they are (their borders with the
// remeshed part are constrained by CGAL, so the surface stays conforming).
TriMesh remesh_once(const TriMesh& in, const RemeshOptions& o, const std::vector<char>& keep, int& constrained_edges) {
  SM sm;
  std::vector<SM::Vertex_index> vh;
  vh.reserve(in.V.rows());
  for (int i = 0; i < in.V.rows(); ++i) vh.push_back(sm.add_vertex(K::Point_3(in.V(i, 0), in.V(i, 1), in.V(i, 2))));
  auto patch = sm.add_property_map<SM::Face_index, int>("f:patch", 0).first;
  std::vector<SM::Face_index> selected;
  for (int f = 0; f < in.F.rows(); ++f) {
    if (in.F.row(f).minCoeff() < 0 || in.F.row(f).maxCoeff() >= in.V.rows())
      throw InputError("remesh: face " + std::to_string(f) + " has an index out of range");
    SM::Face_index fi = sm.add_face(vh[in.F(f, 0)], vh[in.F(f, 1)], vh[in.F(f, 2)]);
    if (fi == SM::null_face())
      throw InputError("remesh: face " + std::to_string(f) +
                       " breaks 2-manifoldness or orientation; expected a certified closed surface");
    patch[fi] = in.labels[f];
    if (!keep[static_cast<size_t>(f)]) selected.push_back(fi);
  }
  for (SM::Halfedge_index h : sm.halfedges())
    if (sm.is_border(h)) throw InputError("remesh: the surface is open; expected a certified closed surface");
  auto constrained = sm.add_property_map<SM::Edge_index, bool>("e:constrained", false).first;
  if (o.feature_angle_deg > 0) PMP::detect_sharp_edges(sm, o.feature_angle_deg, constrained);
  constrained_edges = 0;
  for (SM::Edge_index e : sm.edges()) {
    const SM::Halfedge_index h = sm.halfedge(e);
    if (patch[sm.face(h)] != patch[sm.face(sm.opposite(h))]) constrained[e] = true;
    if (constrained[e]) ++constrained_edges;
  }
  PMP::isotropic_remeshing(selected, o.target_edge_mm, sm,
                           CGAL::parameters::number_of_iterations(o.iterations)
                               .face_patch_map(patch)
                               .edge_is_constrained_map(constrained)
                               .protect_constraints(false)
                               .relax_constraints(true));
  sm.collect_garbage();
  TriMesh m;
  m.name = in.name;
  m.V.resize(sm.number_of_vertices(), 3);
  for (SM::Vertex_index v : sm.vertices()) {
    const K::Point_3& p = sm.point(v);
    m.V.row(v.idx()) << p.x(), p.y(), p.z();
  }
  m.F.resize(sm.number_of_faces(), 3);
  m.labels.resize(sm.number_of_faces());
  int k = 0;
  for (SM::Face_index f : sm.faces()) {
    int c = 0;
    for (SM::Vertex_index v : vertices_around_face(sm.halfedge(f), sm)) m.F(k, c++) = static_cast<int>(v.idx());
    m.labels[k++] = patch[f];
  }
  return m;
}

Eigen::Vector3d centroid(const TriMesh& m, int f) {
  return (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0;
}

}  // namespace

RemeshResult remesh_surface(const TriMesh& in, const RemeshOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(o.target_edge_mm > 0) || o.iterations < 1 || !(o.feature_angle_deg >= 0 && o.feature_angle_deg < 180) ||
      o.max_retries < 0)
    throw InputError("remesh: target_edge_mm must be > 0, iterations >= 1, feature_angle_deg in [0, 180), "
                     "max_retries >= 0");
  if (!in.has_labels())
    throw InputError("remesh: the surface has " + std::to_string(in.labels.size()) + " labels for " +
                     std::to_string(in.num_faces()) + " faces; expected one label per face");
  RemeshResult r;
  r.diagnostics.faces_before = in.num_faces();
  r.diagnostics.vertices_before = in.num_vertices();
  // Relaxation can push a vertex through a nearby sheet where two walls nearly touch (the knife-edge fins of a
  // branching loft, bridge strips). Where the result self-intersects, the input is kept as it was within a few
  // target lengths of the crossings and the rest is remeshed again: the trouble spots stay as lofted (certified)
  // rather than the whole surface being refused.
  std::vector<char> keep(static_cast<size_t>(in.num_faces()), 0);
  std::vector<Eigen::Vector3d> trouble;
  for (int attempt = 0;; ++attempt) {
    r.mesh = remesh_once(in, o, keep, r.diagnostics.constrained_edges);
    const auto pairs = find_self_intersections(r.mesh);
    if (pairs.empty() || attempt == o.max_retries) break;
    for (const auto& [f, g] : pairs) {
      trouble.push_back(centroid(r.mesh, f));
      trouble.push_back(centroid(r.mesh, g));
    }
    const double radius = (2.0 + attempt) * o.target_edge_mm;
    for (int f = 0; f < in.num_faces(); ++f) {
      if (keep[static_cast<size_t>(f)]) continue;
      const Eigen::Vector3d c = centroid(in, f);
      for (const Eigen::Vector3d& t : trouble)
        if ((c - t).norm() <= radius) {
          keep[static_cast<size_t>(f)] = 1;
          break;
        }
    }
    ++r.diagnostics.retries;
  }
  r.diagnostics.kept_faces = static_cast<int>(std::count(keep.begin(), keep.end(), char(1)));
  r.diagnostics.faces_after = r.mesh.num_faces();
  r.diagnostics.vertices_after = r.mesh.num_vertices();
  if (o.certify) r.check = certify_surface(r.mesh, "remeshed surface");
  r.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

nlohmann::json to_json(const RemeshDiagnostics& d) {
  return {{"faces_before", d.faces_before},       {"faces_after", d.faces_after},
          {"vertices_before", d.vertices_before}, {"vertices_after", d.vertices_after},
          {"constrained_edges", d.constrained_edges}, {"retries", d.retries},
          {"kept_faces", d.kept_faces},           {"seconds", d.seconds}};
}

}  // namespace vtrecon
