// The only translation unit that instantiates CGAL Mesh_3 (its compile costs minutes and gigabytes).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_domain_with_polyline_features_3.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Random.h>
#include <CGAL/exceptions.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/Mesh_3/sliver_criteria.h>
#include <CGAL/property_map.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>
#include <utility>
#include <array>
#include <cstddef>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>

#include "point_in_surface.hpp"

namespace vtrecon {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using PolyDomain = CGAL::Polyhedral_mesh_domain_with_features_3<K, SurfaceMesh>;
using ImplicitDomain = CGAL::Mesh_domain_with_polyline_features_3<CGAL::Labeled_mesh_domain_3<K>>;
// Sequential on purpose: the parallel refinement's result depends on thread scheduling.
template <class D>
using TrOf = typename CGAL::Mesh_triangulation_3<D, CGAL::Default, CGAL::Sequential_tag>::type;
template <class D>
using C3t3Of = CGAL::Mesh_complex_3_in_triangulation_3<TrOf<D>, typename D::Corner_index, typename D::Curve_index>;
using Polyline = std::vector<Point>;
using FeatureCurve = std::pair<Polyline, std::vector<int>>;  // polyline and its incident surface patches

std::string code_name(CGAL::Mesh_optimization_return_code c) {
  switch (c) {
    case CGAL::BOUND_REACHED: return "bound_reached";
    case CGAL::TIME_LIMIT_REACHED: return "time_limit_reached";
    case CGAL::CANT_IMPROVE_ANYMORE: return "cant_improve_anymore";
    case CGAL::CONVERGENCE_REACHED: return "convergence_reached";
    case CGAL::MAX_ITERATION_NUMBER_REACHED: return "max_iteration_number_reached";
    case CGAL::ALL_VERTICES_FROZEN: return "all_vertices_frozen";
    default: return "unknown";
  }
}

void require(bool ok, const std::string& field, const std::string& expected, double value) {
  if (!ok) {
    std::ostringstream s;
    s << "tetrahedralize: option " << field << " = " << value << ", expected " << expected;
    throw InputError(s.str());
  }
}

void validate(const VolumeMeshOptions& o) {
  auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  require(pos(o.facet_angle_deg) && o.facet_angle_deg <= 30, "facet_angle_deg", "in (0, 30]", o.facet_angle_deg);
  require(pos(o.facet_size_mm), "facet_size_mm", "> 0", o.facet_size_mm);
  require(pos(o.facet_distance_mm), "facet_distance_mm", "> 0", o.facet_distance_mm);
  require(pos(o.edge_size_mm), "edge_size_mm", "> 0", o.edge_size_mm);
  // Below 2 Mesh_3's Delaunay refinement is not guaranteed to terminate.
  require(std::isfinite(o.cell_radius_edge_ratio) && o.cell_radius_edge_ratio >= 2, "cell_radius_edge_ratio",
          ">= 2", o.cell_radius_edge_ratio);
  require(pos(o.cell_size_mm), "cell_size_mm", "> 0", o.cell_size_mm);
  require(std::isfinite(o.label_border_angle_deg) && o.label_border_angle_deg >= 0 && o.label_border_angle_deg < 180,
          "label_border_angle_deg", "in [0, 180)", o.label_border_angle_deg);
  require(std::isfinite(o.feature_angle_deg) && o.feature_angle_deg >= 0 && o.feature_angle_deg < 180,
          "feature_angle_deg", "in [0, 180)", o.feature_angle_deg);
  require(o.odt_max_iterations >= 1 && o.odt_max_iterations <= 1000, "odt_max_iterations", "in [1, 1000]",
          o.odt_max_iterations);
  require(o.lloyd_max_iterations >= 1 && o.lloyd_max_iterations <= 1000, "lloyd_max_iterations", "in [1, 1000]",
          o.lloyd_max_iterations);
  require(std::isfinite(o.sliver_bound_deg) && o.sliver_bound_deg > 0 && o.sliver_bound_deg < 60,
          "sliver_bound_deg", "in (0, 60)", o.sliver_bound_deg);
  require(std::isfinite(o.perturb_bound_deg) && o.perturb_bound_deg > 0 && o.perturb_bound_deg < 60,
          "perturb_bound_deg", "in (0, 60)", o.perturb_bound_deg);
  require(std::isfinite(o.perturb_max_radius_edge) &&
              (o.perturb_max_radius_edge == 0 || o.perturb_max_radius_edge >= 1),
          "perturb_max_radius_edge", "0 (off) or >= 1", o.perturb_max_radius_edge);
  require(std::isfinite(o.boundary_relative_error) && o.boundary_relative_error >= 1e-10 &&
              o.boundary_relative_error <= 1e-3,
          "boundary_relative_error", "in [1e-10, 1e-3]", o.boundary_relative_error);
  require(o.max_feature_edges >= 0, "max_feature_edges", ">= 0", o.max_feature_edges);
}

// Protects Mesh_3 (and the caller's memory) from options that would ask for an absurd number of elements.
// Returns the vertex budget of the refinement: generous (a multiple of the expected count), so it only stops
// refinements that cannot terminate (acute unprotected creases, nearly touching sheets, features closer than
// their protecting balls), which would otherwise run until memory is exhausted.
std::size_t check_budget(const TriMesh& s, const VolumeMeshOptions& o, double volume, double area) {
  constexpr double kMaxElements = 2e7;
  // Mesh_3 tetrahedra average roughly 0.1 R^3 for circumradius bound R; boundary facets ~0.5 s^2.
  const double h = std::min(o.cell_size_mm, o.facet_size_mm);
  const double tets = std::abs(volume) / (0.1 * h * h * h);
  const double facets = area / (0.5 * o.facet_size_mm * o.facet_size_mm);
  if (tets > kMaxElements || facets > kMaxElements) {
    std::ostringstream m;
    m << "tetrahedralize: surface '" << s.name << "' (volume " << volume << " mm^3, area " << area
      << " mm^2) with cell_size_mm = " << o.cell_size_mm << " and facet_size_mm = " << o.facet_size_mm
      << " would need about " << std::max(tets, facets) << " elements (limit " << kMaxElements
      << "); expected sizes that fit the surface (check its units)";
    throw InputError(m.str());
  }
  constexpr double kBudgetFactor = 10, kMinBudget = 2e5;
  return static_cast<std::size_t>(std::max(kMinBudget, kBudgetFactor * (0.2 * tets + 0.5 * facets)));
}

struct EdgeFaces {
  int f0 = -1, f1 = -1;
};

// Feature curves: chains of input edges between faces of different labels (plus sharp edges on request), split
// where the chain branches or the pair of incident patches changes, so polylines meet only at their endpoints.
std::vector<FeatureCurve> feature_curves(const TriMesh& s, const std::vector<int>& patch,
                                         const VolumeMeshOptions& o, int& feature_edges) {
  const double label_border_angle_deg = o.label_border_angle_deg, feature_angle_deg = o.feature_angle_deg;
  auto rim = [&](int f) {
    return !s.has_labels() || s.labels[f] == surface_label::inlet || s.labels[f] == surface_label::outlet;
  };
  std::map<std::pair<int, int>, EdgeFaces> edges;
  for (int f = 0; f < s.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      int a = s.F(f, k), b = s.F(f, (k + 1) % 3);
      auto& e = edges[{std::min(a, b), std::max(a, b)}];
      (e.f0 < 0 ? e.f0 : e.f1) = f;
    }
  auto normal = [&](int f) {
    Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    return (b - a).cross(c - a).normalized().eval();
  };
  const double cos_limit = std::cos(feature_angle_deg * M_PI / 180.0);
  const double cos_border = std::cos(label_border_angle_deg * M_PI / 180.0);
  struct FE {
    int a, b;
    std::pair<int, int> patches;
  };
  std::vector<FE> fe;
  for (const auto& [key, e] : edges) {
    if (e.f1 < 0) continue;
    int p0 = patch[e.f0], p1 = patch[e.f1];
    const double cos_bend = normal(e.f0).dot(normal(e.f1));
    bool feature = p0 != p1 && (o.protect_all_label_borders || rim(e.f0) || rim(e.f1)) &&
                   (label_border_angle_deg <= 0 || cos_bend < cos_border);
    if (!feature && feature_angle_deg > 0) feature = cos_bend < cos_limit;
    if (feature) fe.push_back({key.first, key.second, {std::min(p0, p1), std::max(p0, p1)}});
  }
  feature_edges = static_cast<int>(fe.size());
  std::unordered_map<int, std::vector<int>> incident;  // vertex -> feature edges
  for (int i = 0; i < static_cast<int>(fe.size()); ++i) {
    incident[fe[i].a].push_back(i);
    incident[fe[i].b].push_back(i);
  }
  auto is_end = [&](int v) {
    const auto& inc = incident.at(v);
    return inc.size() != 2 || fe[inc[0]].patches != fe[inc[1]].patches;
  };
  std::vector<char> used(fe.size(), 0);
  std::vector<FeatureCurve> curves;
  auto point = [&](int v) { return Point(s.V(v, 0), s.V(v, 1), s.V(v, 2)); };
  auto walk = [&](int start_vertex, int start_edge) {
    FeatureCurve c;
    const auto pp = fe[start_edge].patches;
    c.second = pp.first == pp.second ? std::vector<int>{pp.first} : std::vector<int>{pp.first, pp.second};
    c.first.push_back(point(start_vertex));
    int v = start_vertex, e = start_edge;
    while (true) {
      used[e] = 1;
      v = fe[e].a == v ? fe[e].b : fe[e].a;
      c.first.push_back(point(v));
      if (v == start_vertex || is_end(v)) break;
      const auto& inc = incident.at(v);
      e = inc[0] == e ? inc[1] : inc[0];
      if (used[e]) break;
    }
    curves.push_back(std::move(c));
  };
  // Deterministic order: std::map above gives edges sorted by vertex pair.
  std::vector<int> verts;
  for (const auto& [v, inc] : incident) verts.push_back(v);
  std::sort(verts.begin(), verts.end());
  for (int v : verts)
    if (is_end(v))
      for (int e : incident.at(v))
        if (!used[e]) walk(v, e);
  for (int e = 0; e < static_cast<int>(fe.size()); ++e)
    if (!used[e]) walk(fe[e].a, e);  // closed loops: the walk returns to its start, first point == last point
  return curves;
}

// Surface label of the boundary facet of a c3t3 (the patch it lies on, or the nearest input face's label).
using LabelOfFacet = std::function<int(int patch, const Eigen::Vector3d& centroid)>;

template <class D>
void refine_and_optimise(const D& domain, const VolumeMeshOptions& options, std::size_t max_vertices,
                         const std::string& name, VolumeMeshDiagnostics& diag,
                         const std::function<void(double)>& report, C3t3Of<D>& c3t3);
template <class C3t3, class PatchIndex>
void extract(const C3t3& c3t3, PatchIndex patch_index, const LabelOfFacet& label_of, const std::string& name,
             TetMesh& out);

void validate_surface(const TriMesh& surface, const std::string& name) {
  if (surface.num_faces() < 4 || surface.num_vertices() < 4)
    throw InputError("tetrahedralize: surface '" + name + "' has " + std::to_string(surface.num_faces()) +
                     " faces, expected a closed surface (at least 4 faces)");
  if (surface.labels.size() != 0 && surface.labels.size() != surface.F.rows())
    throw InputError("tetrahedralize: surface '" + name + "' has " + std::to_string(surface.labels.size()) +
                     " labels for " + std::to_string(surface.num_faces()) + " faces, expected one per face");
}

struct SurfaceMeasures {
  double volume = 0, area = 0;  // mm^3, mm^2
};

// With options.check_input the surface must pass check_mesh (its report goes to diag.input_check); else volume and
// area are summed directly.
SurfaceMeasures measure_input(const TriMesh& surface, const VolumeMeshOptions& options, const std::string& name,
                              VolumeMeshDiagnostics& diag) {
  SurfaceMeasures m;
  if (options.check_input) {
    const MeshCheck check = check_mesh(surface);
    diag.input_check = to_json(check);
    if (!check.certified()) {
      std::string why;
      for (const auto& p : check.problems()) why += (why.empty() ? "" : "; ") + p;
      throw InputError("tetrahedralize: surface '" + name + "' is not certified (" + why +
                       "), refusing to mesh it; check report: " + diag.input_check.dump());
    }
    m.volume = check.volume;
    m.area = check.area;
  } else {
    for (int f = 0; f < surface.num_faces(); ++f) {
      Eigen::Vector3d a = surface.V.row(surface.F(f, 0)), b = surface.V.row(surface.F(f, 1)),
                      c = surface.V.row(surface.F(f, 2));
      m.volume += a.dot(b.cross(c)) / 6.0;
      m.area += 0.5 * (b - a).cross(c - a).norm();
    }
  }
  return m;
}

// Mesh_3 surface patches are numbered 1..K (0 means "no patch" inside CGAL), one per distinct label (diag.labels,
// ascending).
std::vector<int> face_patches(const TriMesh& surface, VolumeMeshDiagnostics& diag) {
  std::vector<int> face_patch(surface.num_faces(), 1);
  if (surface.has_labels()) {
    std::set<int> distinct(surface.labels.data(), surface.labels.data() + surface.labels.size());
    diag.labels.assign(distinct.begin(), distinct.end());
    for (int f = 0; f < surface.num_faces(); ++f)
      face_patch[f] = 1 + static_cast<int>(std::lower_bound(diag.labels.begin(), diag.labels.end(), surface.labels[f]) -
                                           diag.labels.begin());
  } else {
    diag.labels = {surface_label::unknown};
  }
  return face_patch;
}

// The surface as a CGAL halfedge mesh with each face's patch in "f:patch_id".
SurfaceMesh to_surface_mesh(const TriMesh& surface, const std::vector<int>& face_patch, const std::string& name) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vh(surface.num_vertices());
  for (int v = 0; v < surface.num_vertices(); ++v)
    vh[v] = sm.add_vertex(Point(surface.V(v, 0), surface.V(v, 1), surface.V(v, 2)));
  auto pid = sm.add_property_map<SurfaceMesh::Face_index, int>("f:patch_id", 1).first;
  for (int f = 0; f < surface.num_faces(); ++f) {
    auto fh = sm.add_face(vh[surface.F(f, 0)], vh[surface.F(f, 1)], vh[surface.F(f, 2)]);
    if (fh == SurfaceMesh::null_face())
      throw InputError("tetrahedralize: surface '" + name + "': face " + std::to_string(f) +
                       " cannot be added to a 2-manifold halfedge mesh, expected a closed 2-manifold surface");
    put(pid, fh, face_patch[f]);
  }
  return sm;
}

// The curves to protect (feature_curves), refused past options.max_feature_edges input edges.
std::vector<FeatureCurve> protected_curves(const TriMesh& surface, const std::vector<int>& face_patch,
                                           const VolumeMeshOptions& options, const std::string& name,
                                           VolumeMeshDiagnostics& diag) {
  auto curves = feature_curves(surface, face_patch, options, diag.feature_edges);
  if (diag.feature_edges > options.max_feature_edges)
    throw RunError(
        "tetrahedralize: surface '" + name +
        "': protection stopped before it began: " + std::to_string(diag.feature_edges) +
        " input edges on feature curves, more than max_feature_edges = " + std::to_string(options.max_feature_edges) +
        "; raise label_border_angle_deg / feature_angle_deg or remesh the surface");
  diag.feature_curves = static_cast<int>(curves.size());
  return curves;
}

const char* const kCgalHint =
    "); try a larger edge_size_mm / facet_size_mm or a larger label_border_angle_deg, or remesh the surface";

// What tetrahedralize meshes and with what: shared by both domains.
struct MeshJob {
  const TriMesh& surface;
  const SurfaceMesh& sm;
  const std::vector<FeatureCurve>& curves;
  const VolumeMeshOptions& options;
  std::size_t max_vertices;
  const std::string& name;
  const std::function<void(double)>& report;
};

// Polyhedral domain: Mesh_3 intersects segments with the input triangles; facets carry their patch's label.
void mesh_polyhedral(const MeshJob& job, CGAL::Random& domain_rng, VolumeMeshDiagnostics& diag, TetMesh& out) {
  PolyDomain domain(job.sm, &domain_rng);
  if (!job.curves.empty())
    domain.add_features_and_incidences(job.curves.begin(), job.curves.end(),
                                       CGAL::First_of_pair_property_map<FeatureCurve>(),
                                       CGAL::Second_of_pair_property_map<FeatureCurve>());
  C3t3Of<PolyDomain> c3t3;
  try {
    refine_and_optimise(domain, job.options, job.max_vertices, job.name, diag, job.report, c3t3);
  } catch (const CGAL::Failure_exception& e) {
    throw RunError("tetrahedralize: CGAL Mesh_3 (polyhedral domain) failed on surface '" + job.name + "' (" +
                   e.message() + kCgalHint + ", or use the implicit domain");
  }
  const LabelOfFacet label_of = [&](int patch, const Eigen::Vector3d&) {
    return patch >= 1 && patch <= static_cast<int>(diag.labels.size()) ? diag.labels[patch - 1]
                                                                       : surface_label::unknown;
  };
  extract(
      c3t3, [](int patch) { return patch; }, label_of, job.name, out);
}

// The domain is the inside of the surface, asked point by point (ray parity on an AABB tree); Mesh_3 finds the
// boundary by bisection between inside and outside points. Unlike the polyhedral domain it never intersects
// segments with input triangles, so slivers, near-duplicate vertices and knife-edge folds of a lofted surface
// cannot stall or break it: what it cannot resolve at the requested accuracy it leaves out.
void mesh_implicit(const MeshJob& job, CGAL::Random& domain_rng, VolumeMeshDiagnostics& diag, TetMesh& out) {
  const SurfaceMesh& sm = job.sm;
  const TriMesh& surface = job.surface;
  const VolumeMeshOptions& options = job.options;
  const CGAL::Bbox_3 box = CGAL::Polygon_mesh_processing::bbox(sm);
  // Rays along the surface's thinnest extent (left-right for a vocal tract) cross it the fewest times.
  int thin = 0;
  for (int k = 1; k < 3; ++k)
    if (box.max(k) - box.min(k) < box.max(thin) - box.min(thin)) thin = k;
  std::vector<std::array<Point, 3>> triangles;
  triangles.reserve(static_cast<size_t>(surface.num_faces()));
  for (auto f : sm.faces()) {
    auto h = sm.halfedge(f);
    triangles.push_back({sm.point(sm.source(h)), sm.point(sm.target(h)), sm.point(sm.target(sm.next(h)))});
  }
  const CGAL::Side_of_triangle_mesh<SurfaceMesh, K> cgal_inside(sm);
  const detail::PointInSurface<K> inside(
      triangles, thin, [&cgal_inside](const Point& q) { return cgal_inside(q) != CGAL::ON_UNBOUNDED_SIDE; });
  const std::function<double(const Point&)> level = [&inside](const Point& q) { return inside(q) ? -1.0 : 1.0; };
  const Point centre((box.xmin() + box.xmax()) / 2, (box.ymin() + box.ymax()) / 2, (box.zmin() + box.zmax()) / 2);
  const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                    CGAL::square(box.zmax() - box.zmin()));
  const double radius = 0.5 * diagonal + std::max(options.facet_size_mm, 1e-3 * diagonal);
  // The bisection stops at relative_error * (bounding sphere diameter): 1e-7 of ~200 mm is 0.02 um, far below
  // facet_distance_mm, so boundary vertices lie on the input surface.
  ImplicitDomain domain = ImplicitDomain::create_implicit_mesh_domain(
      level, K::Sphere_3(centre, radius * radius),
      CGAL::parameters::relative_error_bound = options.boundary_relative_error, CGAL::parameters::p_rng = &domain_rng);
  std::vector<Polyline> polylines;
  for (const FeatureCurve& c : job.curves) polylines.push_back(c.first);
  if (!polylines.empty()) domain.add_features(polylines.begin(), polylines.end());
  C3t3Of<ImplicitDomain> c3t3;
  try {
    refine_and_optimise(domain, options, job.max_vertices, job.name, diag, job.report, c3t3);
  } catch (const CGAL::Failure_exception& e) {
    throw RunError("tetrahedralize: CGAL Mesh_3 (implicit domain) failed on surface '" + job.name + "' (" +
                   e.message() + kCgalHint);
  }
  // Boundary facets take the label of the nearest input face to their centroid.
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>> tree(faces(sm).first, faces(sm).second, sm);
  tree.accelerate_distance_queries();
  const LabelOfFacet label_of = [&](int, const Eigen::Vector3d& c) {
    if (!surface.has_labels()) return surface_label::unknown;
    const auto hit = tree.closest_point_and_primitive(Point(c.x(), c.y(), c.z()));
    return static_cast<int>(surface.labels[static_cast<Eigen::Index>(hit.second.idx())]);
  };
  extract(
      c3t3, [](const auto&) { return 0; }, label_of, job.name, out);
}

}  // namespace

VolumeMeshResult tetrahedralize(const TriMesh& surface, const VolumeMeshOptions& options,
                                const std::function<void(double)>& progress) {
  validate(options);
  const std::function<void(double)> report = [&](double f) {
    if (progress) progress(f);
  };
  const std::string name = surface.name.empty() ? std::string("<unnamed>") : surface.name;
  validate_surface(surface, name);
  VolumeMeshResult result;
  auto& diag = result.diagnostics;
  const SurfaceMeasures measures = measure_input(surface, options, name, diag);
  // The element-count check refuses absurd sizes whatever the vertex budget; an explicit max_vertices replaces
  // only the automatic budget.
  const std::size_t automatic_max_vertices = check_budget(surface, options, measures.volume, measures.area);
  const std::size_t max_vertices = options.max_vertices > 0 ? options.max_vertices : automatic_max_vertices;

  const std::vector<int> face_patch = face_patches(surface, diag);
  const SurfaceMesh sm = to_surface_mesh(surface, face_patch, name);
  const std::vector<FeatureCurve> curves = protected_curves(surface, face_patch, options, name, diag);
  report(0.05);

  // Every random choice (initial points, perturbation directions) is drawn from generators seeded here.
  CGAL::get_default_random() = CGAL::Random(options.seed);
  CGAL::Random domain_rng(options.seed);
  const MeshJob job{surface, sm, curves, options, max_vertices, name, report};
  if (options.domain == VolumeDomain::polyhedral)
    mesh_polyhedral(job, domain_rng, diag, result.mesh);
  else
    mesh_implicit(job, domain_rng, diag, result.mesh);
  result.mesh.name = surface.name;
  report(1.0);
  return result;
}

namespace {

// Where a runaway refinement piles its vertices up, and on what (corners/curves: feature protection; surface:
// facet refinement), so the error names the defect of the input surface.
template <class C3t3>
std::string describe_runaway(const C3t3& c3t3) {
  std::array<long, 4> by_dimension{0, 0, 0, 0};
  std::map<std::array<int, 3>, int> cells;  // 2 mm grid cells
  const auto& tr = c3t3.triangulation();
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v) {
    const int d = c3t3.in_dimension(v);
    if (d >= 0 && d <= 3) ++by_dimension[static_cast<size_t>(d)];
    const auto& q = v->point().point();
    ++cells[{static_cast<int>(std::floor(q.x() / 2)), static_cast<int>(std::floor(q.y() / 2)),
             static_cast<int>(std::floor(q.z() / 2))}];
  }
  auto densest = std::max_element(cells.begin(), cells.end(),
                                  [](const auto& a, const auto& b) { return a.second < b.second; });
  std::ostringstream m;
  m << by_dimension[0] << " corner, " << by_dimension[1] << " feature-curve, " << by_dimension[2] << " surface and "
    << by_dimension[3] << " volume vertices";
  if (densest != cells.end())
    m << "; " << densest->second << " of them in the 2 mm cell at (" << 2 * densest->first[0] << ", "
      << 2 * densest->first[1] << ", " << 2 * densest->first[2] << ") mm";
  return m.str();
}

// Perturbation's criterion: CGAL's smallest dihedral angle, or, where a tetrahedron's radius-edge ratio exceeds
// max_radius_edge, at most the sliver bound scaled by max_radius_edge / ratio. Perturbation moves a vertex only when the worst value
// around it improves, so with the plain angle it happily trades a sliver for a needle or cap (the reconstructed
// phantom: radius-edge 6.28 after perturbation, 2.92 before); with the guard such elements count as bad too and are
// improved instead of made. before_move/valid_move are CGAL's, restated because CGAL's copy the criterion by its
// own type (slicing off this override).
template <class Tr>
class DihedralWithRadiusEdgeGuard : public CGAL::Mesh_3::Min_dihedral_angle_criterion<Tr> {
  using Base = CGAL::Mesh_3::Min_dihedral_angle_criterion<Tr>;
  using Tetrahedron_3 = typename Base::Tetrahedron_3;
  using Cell_vector = typename Base::Cell_vector;

 public:
  DihedralWithRadiusEdgeGuard(double bound, const Tr& tr, double max_radius_edge)
      : Base(bound, tr), max_radius_edge_(max_radius_edge) {}
  using Base::operator();
  double operator()(const Tetrahedron_3& t) const override {
    const double dihedral = Base::operator()(t);
    const auto& gt = this->tr_.geom_traits();
    const double r2 = CGAL::to_double(gt.compute_squared_radius_3_object()(t[0], t[1], t[2], t[3]));
    double e2 = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        e2 = std::min(e2, CGAL::to_double(gt.compute_squared_distance_3_object()(t[i], t[j])));
    const double ratio = e2 > 0 ? std::sqrt(r2 / e2) : std::numeric_limits<double>::infinity();
    // Above the bound the value falls below the sliver bound, in proportion, so perturbation works on it.
    return ratio <= max_radius_edge_ ? dihedral
                                     : std::min(dihedral, this->sliver_bound_ * max_radius_edge_ / ratio);
  }
  void before_move(const Cell_vector& cells) const override { before_ = worst(cells); }
  bool valid_move(const Cell_vector& cells, const bool soft = false) const override {
    const double now = worst(cells);
    return now > before_ || (soft && now > this->sliver_bound_);
  }

 private:
  double worst(const Cell_vector& cells) const {
    double m = this->get_max_value();
    for (const auto& c : cells) m = std::min(m, (*this)(c));
    return m;
  }
  double max_radius_edge_;
  mutable double before_ = 0;
};

template <class D>
void refine_and_optimise(const D& domain, const VolumeMeshOptions& options, std::size_t max_vertices,
                         const std::string& name, VolumeMeshDiagnostics& diag,
                         const std::function<void(double)>& report, C3t3Of<D>& c3t3) {
  using clock = std::chrono::steady_clock;
  using Criteria = CGAL::Mesh_criteria_3<TrOf<D>>;
  namespace p = CGAL::parameters;
  Criteria criteria(p::edge_size = options.edge_size_mm, p::facet_angle = options.facet_angle_deg,
                    p::facet_size = options.facet_size_mm, p::facet_distance = options.facet_distance_mm,
                    p::cell_radius_edge_ratio = options.cell_radius_edge_ratio, p::cell_size = options.cell_size_mm);
  auto t0 = clock::now();
  CGAL::Mesh_error_code error = CGAL::CGAL_MESH_3_NO_ERROR;
  c3t3 = CGAL::make_mesh_3<C3t3Of<D>>(
      domain, criteria, p::features(domain), p::no_perturb(), p::no_exude(), p::no_odt(), p::no_lloyd(),
      p::manifold(),
      p::mesh_3_options(p::maximal_number_of_vertices = max_vertices, p::pointer_to_error_code = &error));
  if (error != CGAL::CGAL_MESH_3_NO_ERROR)
    throw RunError("tetrahedralize: Mesh_3 refinement of surface '" + name + "' did not converge: it reached " +
                   std::to_string(max_vertices) + " vertices (" + describe_runaway(c3t3) +
                   "); expected a surface without acute creases or nearly touching sheets there (try "
                   "--feature-angle to protect creases, or smooth/remesh the surface)");
  auto t1 = clock::now();
  diag.seconds_refine = std::chrono::duration<double>(t1 - t0).count();
  diag.refine_vertices = static_cast<int>(c3t3.triangulation().number_of_vertices());
  report(0.6);
  // time_limit = 0 means none; ODT/Lloyd stop at the iteration limit or convergence, perturbation and exudation
  // when no sliver below the bound can be improved any more.
  if (options.odt)
    diag.odt_result = code_name(CGAL::odt_optimize_mesh_3(c3t3, domain, p::time_limit = 0,
                                                          p::max_iteration_number = options.odt_max_iterations));
  if (options.lloyd)
    diag.lloyd_result = code_name(CGAL::lloyd_optimize_mesh_3(
        c3t3, domain, p::time_limit = 0, p::max_iteration_number = options.lloyd_max_iterations));
  report(0.75);
  if (options.exude && options.exude_before_perturb)
    diag.exude_result =
        code_name(CGAL::exude_mesh_3(c3t3, p::time_limit = 0, p::sliver_bound = options.sliver_bound_deg));
  if (options.perturb) {
    if (options.perturb_max_radius_edge > 0) {
      const DihedralWithRadiusEdgeGuard<TrOf<D>> criterion(options.perturb_bound_deg, c3t3.triangulation(),
                                                           options.perturb_max_radius_edge);
      diag.perturb_result = code_name(CGAL::perturb_mesh_3(c3t3, domain, p::time_limit = 0,
                                                           p::sliver_bound = options.perturb_bound_deg,
                                                           p::sliver_criterion = criterion));
    } else {
      diag.perturb_result = code_name(
          CGAL::perturb_mesh_3(c3t3, domain, p::time_limit = 0, p::sliver_bound = options.perturb_bound_deg));
    }
  }
  report(0.9);
  if (options.exude)
    diag.exude_result =
        code_name(CGAL::exude_mesh_3(c3t3, p::time_limit = 0, p::sliver_bound = options.sliver_bound_deg));
  diag.seconds_optimise = std::chrono::duration<double>(clock::now() - t1).count();
}

template <class C3t3, class PatchIndex>
void extract(const C3t3& c3t3, PatchIndex patch_index, const LabelOfFacet& label_of, const std::string& name,
             TetMesh& out) {
  using Tr = typename C3t3::Triangulation;
  // Only vertices of tetrahedra inside the domain are kept, renumbered in cell order (deterministic).
  std::unordered_map<typename Tr::Vertex_handle, int> index;
  std::vector<Eigen::Vector3d> nodes;
  auto node = [&](typename Tr::Vertex_handle v) {
    auto [it, inserted] = index.try_emplace(v, static_cast<int>(nodes.size()));
    if (inserted) {
      const auto& q = v->point().point();
      nodes.emplace_back(q.x(), q.y(), q.z());
    }
    return it->second;
  };
  std::vector<std::array<int, 4>> tets;
  std::vector<int> sub;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    std::array<int, 4> t{node(c->vertex(0)), node(c->vertex(1)), node(c->vertex(2)), node(c->vertex(3))};
    const Eigen::Vector3d &a = nodes[t[0]], &b = nodes[t[1]], &cc = nodes[t[2]], &d = nodes[t[3]];
    if ((b - a).cross(cc - a).dot(d - a) < 0) std::swap(t[2], t[3]);
    tets.push_back(t);
    sub.push_back(static_cast<int>(c3t3.subdomain_index(c)));
  }
  if (tets.empty())
    throw RunError("tetrahedralize: Mesh_3 produced no tetrahedra inside surface '" + name +
                   "' (is the surface much smaller than cell_size_mm / facet_size_mm?)");
  std::vector<std::array<int, 3>> tris;
  std::vector<int> tri_label;
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    typename Tr::Facet facet = *f;
    if (!c3t3.is_in_complex(facet.first)) facet = c3t3.triangulation().mirror_facet(facet);
    if (!c3t3.is_in_complex(facet.first)) continue;  // a facet between two outside cells bounds no tetrahedron
    const auto cell = facet.first;
    const int i = facet.second;
    std::array<int, 3> t{};
    for (int k = 0, j = 0; k < 4; ++k)
      if (k != i) t[j++] = node(cell->vertex(k));
    const int opposite = node(cell->vertex(i));
    const Eigen::Vector3d &a = nodes[t[0]], &b = nodes[t[1]], &cc = nodes[t[2]];
    if ((b - a).cross(cc - a).dot(nodes[opposite] - a) > 0) std::swap(t[1], t[2]);  // normal away from the cell
    tris.push_back(t);
    tri_label.push_back(label_of(static_cast<int>(patch_index(c3t3.surface_patch_index(*f))), (a + b + cc) / 3.0));
  }
  out.V.resize(static_cast<Eigen::Index>(nodes.size()), 3);
  for (size_t v = 0; v < nodes.size(); ++v) out.V.row(static_cast<Eigen::Index>(v)) = nodes[v];
  out.T.resize(static_cast<Eigen::Index>(tets.size()), 4);
  out.subdomains.resize(static_cast<Eigen::Index>(tets.size()));
  for (size_t t = 0; t < tets.size(); ++t) {
    for (int k = 0; k < 4; ++k) out.T(static_cast<Eigen::Index>(t), k) = tets[t][k];
    out.subdomains[static_cast<Eigen::Index>(t)] = sub[t];
  }
  out.B.resize(static_cast<Eigen::Index>(tris.size()), 3);
  out.boundary_labels.resize(static_cast<Eigen::Index>(tris.size()));
  for (size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k) out.B(static_cast<Eigen::Index>(t), k) = tris[t][k];
    out.boundary_labels[static_cast<Eigen::Index>(t)] = tri_label[t];
  }
}

}  // namespace

nlohmann::json to_json(const VolumeMeshOptions& o) {
  return {{"facet_angle_deg", o.facet_angle_deg},
          {"facet_size_mm", o.facet_size_mm},
          {"facet_distance_mm", o.facet_distance_mm},
          {"edge_size_mm", o.edge_size_mm},
          {"cell_radius_edge_ratio", o.cell_radius_edge_ratio},
          {"cell_size_mm", o.cell_size_mm},
          {"label_border_angle_deg", o.label_border_angle_deg},
          {"feature_angle_deg", o.feature_angle_deg},
          {"protect_all_label_borders", o.protect_all_label_borders},
          {"domain", o.domain == VolumeDomain::implicit ? "implicit" : "polyhedral"},
          {"odt", o.odt},
          {"odt_max_iterations", o.odt_max_iterations},
          {"lloyd", o.lloyd},
          {"lloyd_max_iterations", o.lloyd_max_iterations},
          {"perturb", o.perturb},
          {"exude", o.exude},
          {"sliver_bound_deg", o.sliver_bound_deg},
          {"perturb_bound_deg", o.perturb_bound_deg},
          {"perturb_max_radius_edge", o.perturb_max_radius_edge},
          {"exude_before_perturb", o.exude_before_perturb},
          {"boundary_relative_error", o.boundary_relative_error},
          {"seed", o.seed},
          {"max_vertices", o.max_vertices},
          {"max_feature_edges", o.max_feature_edges},
          {"check_input", o.check_input}};
}

nlohmann::json to_json(const VolumeMeshDiagnostics& d) {
  nlohmann::json j = {{"labels", d.labels},
                      {"feature_curves", d.feature_curves},
                      {"feature_edges", d.feature_edges},
                      {"refine_vertices", d.refine_vertices},
                      {"seconds_refine", d.seconds_refine},
                      {"seconds_optimise", d.seconds_optimise}};
  if (!d.odt_result.empty()) j["odt_result"] = d.odt_result;
  if (!d.lloyd_result.empty()) j["lloyd_result"] = d.lloyd_result;
  if (!d.perturb_result.empty()) j["perturb_result"] = d.perturb_result;
  if (!d.exude_result.empty()) j["exude_result"] = d.exude_result;
  if (!d.input_check.is_null()) j["input_check"] = d.input_check;
  return j;
}

}  // namespace vtrecon
