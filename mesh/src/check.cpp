#include <vtrecon/mesh/check.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/self_intersections.hpp>
#include <vtrecon/mesh/signed_volume.hpp>

namespace vtrecon {

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

QualityStats stats_of(std::vector<double> v) {
  QualityStats s;
  if (v.empty()) return s;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  s.median = *mid;
  if (v.size() % 2 == 0) s.median = 0.5 * (s.median + *std::max_element(v.begin(), mid));
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

struct HalfEdge {
  int lo, hi, face;
  bool forward;  // traversed lo -> hi by its face
};

void check_indices(const TriMesh& mesh) {
  const int nv = mesh.num_vertices();
  for (int i = 0; i < static_cast<int>(mesh.F.size()); ++i)
    if (mesh.F.data()[i] < 0 || mesh.F.data()[i] >= nv)
      throw InputError("mesh \"" + mesh.name + "\": face " + std::to_string(i / 3) + " refers to vertex " +
                       std::to_string(mesh.F.data()[i]) + " of " + std::to_string(nv));
}

// Components through shared vertices; unreferenced vertices.
void count_components(const TriMesh& mesh, MeshCheck& r) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<char> referenced(static_cast<size_t>(nv), 0);
  UnionFind comp(static_cast<size_t>(nv));
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) referenced[mesh.F(f, k)] = 1;
    comp.unite(mesh.F(f, 0), mesh.F(f, 1));
    comp.unite(mesh.F(f, 1), mesh.F(f, 2));
  }
  for (int v = 0; v < nv; ++v) {
    if (!referenced[v])
      ++r.unreferenced_vertices;
    else if (comp.find(v) == v)
      ++r.components;
  }
}

// The half-edges of all faces ordered by (lo, hi, face): bucketed by lo in face order (a counting sort), then each
// vertex's few half-edges sorted stably by hi. The same order as one comparison sort of all of them, in linear time.
std::vector<HalfEdge> sorted_half_edges(const TriMesh& mesh) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<HalfEdge> he;
  he.reserve(static_cast<size_t>(nf) * 3);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      if (a == b) continue;  // a collapsed corner has no edge; the face is counted as degenerate
      he.push_back({std::min(a, b), std::max(a, b), f, a < b});
    }
  std::vector<int> start(static_cast<size_t>(nv) + 1, 0);
  for (const HalfEdge& h : he) ++start[static_cast<size_t>(h.lo) + 1];
  for (int v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<HalfEdge> sorted(he.size());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (const HalfEdge& h : he) sorted[static_cast<size_t>(fill[h.lo]++)] = h;
  for (int v = 0; v < nv; ++v)
    std::stable_sort(sorted.begin() + start[v], sorted.begin() + start[v + 1],
                     [](const HalfEdge& x, const HalfEdge& y) { return x.hi < y.hi; });
  return sorted;
}

// Each group of half-edges on one undirected edge: boundary (and its loops), non-manifold, inconsistent. Corners
// c = 3 f + k of one vertex joined across shared edges form its fans, returned for count_pinch_vertices.
UnionFind classify_edges(const TriMesh& mesh, const std::vector<HalfEdge>& he, MeshCheck& r) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  UnionFind fans(static_cast<size_t>(nf) * 3);
  auto corner = [&](int f, int v) {
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) == v) return 3 * f + k;
    return -1;
  };
  UnionFind loops(static_cast<size_t>(nv));
  std::vector<char> on_boundary(static_cast<size_t>(nv), 0);
  for (size_t i = 0; i < he.size();) {
    size_t j = i;
    while (j < he.size() && he[j].lo == he[i].lo && he[j].hi == he[i].hi) ++j;
    const size_t n = j - i;
    const int a = he[i].lo, b = he[i].hi;
    if (n == 1) {
      ++r.boundary_edges;
      loops.unite(a, b);
      on_boundary[a] = on_boundary[b] = 1;
    } else {
      if (n > 2) ++r.non_manifold_edges;
      if (n == 2 && he[i].forward == he[i + 1].forward) ++r.inconsistent_edges;
      // Faces around one edge are connected at both ends, even around a non-manifold edge, so that
      // non_manifold_vertices counts only pinch points and not the ends of non-manifold edges.
      for (size_t k = i + 1; k < j; ++k) {
        fans.unite(corner(he[i].face, a), corner(he[k].face, a));
        fans.unite(corner(he[i].face, b), corner(he[k].face, b));
      }
    }
    i = j;
  }
  for (int v = 0; v < nv; ++v)
    if (on_boundary[v] && loops.find(v) == v) ++r.boundary_loops;
  return fans;
}

// A vertex whose corners form more than one fan is a pinch point (non-manifold vertex).
void count_pinch_vertices(const TriMesh& mesh, UnionFind& fans, MeshCheck& r) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<int> first_fan(static_cast<size_t>(nv), -1);
  std::vector<char> counted(static_cast<size_t>(nv), 0);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k), root = fans.find(3 * f + k);
      if (k > 0 && mesh.F(f, k - 1) == v) continue;
      if (first_fan[v] < 0)
        first_fan[v] = root;
      else if (first_fan[v] != root && !counted[v]) {
        counted[v] = 1;
        ++r.non_manifold_vertices;
      }
    }
}

// Area, degenerate faces and face quality (smallest angle, aspect ratio), coordinates taken about `o`. Returns the
// degenerate faces (the self-intersection test skips them).
std::vector<char> measure_faces(const TriMesh& mesh, const Eigen::Vector3d& o, const CheckOptions& options,
                                MeshCheck& r) {
  const int nf = mesh.num_faces();
  std::vector<double> min_angles, aspects;
  min_angles.reserve(static_cast<size_t>(nf));
  aspects.reserve(static_cast<size_t>(nf));
  std::vector<char> degenerate(static_cast<size_t>(nf), 0);
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose() - o, b = mesh.V.row(mesh.F(f, 1)).transpose() - o,
                          c = mesh.V.row(mesh.F(f, 2)).transpose() - o;
    const Eigen::Vector3d e[3] = {b - a, c - b, a - c};
    const double l[3] = {e[0].norm(), e[1].norm(), e[2].norm()};
    const double cross = e[0].cross(-e[2]).norm();  // twice the area
    r.area += 0.5 * cross;
    const double lmax = std::max({l[0], l[1], l[2]});
    const bool same_index =
        mesh.F(f, 0) == mesh.F(f, 1) || mesh.F(f, 1) == mesh.F(f, 2) || mesh.F(f, 0) == mesh.F(f, 2);
    if (same_index || lmax == 0 || cross <= options.degenerate_tolerance * lmax * lmax) {
      degenerate[f] = 1;
      ++r.degenerate_faces;
      continue;
    }
    // The smallest angle lies opposite the shortest edge (law of sines): one atan2 per face, not three. Edge e[s]
    // is opposite corner (s + 2) % 3, whose two edges are e[k] and -e[(k + 2) % 3].
    const int s = l[0] <= l[1] ? (l[0] <= l[2] ? 0 : 2) : (l[1] <= l[2] ? 1 : 2);
    const int k = (s + 2) % 3;
    const Eigen::Vector3d u = e[k], w = -e[(k + 2) % 3];
    min_angles.push_back(std::atan2(u.cross(w).norm(), u.dot(w)) * 180.0 / M_PI);
    aspects.push_back(lmax * (l[0] + l[1] + l[2]) / (2.0 * std::sqrt(3.0) * cross));
  }
  r.min_angle_deg = stats_of(std::move(min_angles));
  r.aspect_ratio = stats_of(std::move(aspects));
  return degenerate;
}

}  // namespace

bool MeshCheck::certified() const { return problems().empty(); }

std::vector<std::string> MeshCheck::problems() const {
  std::vector<std::string> p;
  if (faces == 0) p.push_back("empty (no faces)");
  if (boundary_edges > 0)
    p.push_back("open (" + std::to_string(boundary_edges) + " boundary edges in " + std::to_string(boundary_loops) +
                " loops)");
  if (non_manifold_edges > 0) p.push_back(std::to_string(non_manifold_edges) + " non-manifold edges");
  if (non_manifold_vertices > 0) p.push_back(std::to_string(non_manifold_vertices) + " non-manifold vertices");
  if (inconsistent_edges > 0) p.push_back("inconsistent orientation (" + std::to_string(inconsistent_edges) + " edges)");
  if (closed && oriented && !outward) p.push_back("inward orientation (negative volume)");
  if (self_intersections < 0) p.push_back("self-intersections not checked");
  if (self_intersections > 0) p.push_back(std::to_string(self_intersections) + " self-intersecting face pairs");
  if (degenerate_faces > 0) p.push_back(std::to_string(degenerate_faces) + " degenerate faces");
  return p;
}

MeshCheck check_mesh(const TriMesh& mesh, const CheckOptions& options) {
  MeshCheck r;
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  r.vertices = nv;
  r.faces = nf;
  check_indices(mesh);
  if (nv > 0) {
    r.bbox_min = mesh.V.colwise().minCoeff().transpose();
    r.bbox_max = mesh.V.colwise().maxCoeff().transpose();
  }
  count_components(mesh, r);
  // Edges: sort the half-edges of all faces by undirected key, then classify each group.
  UnionFind fans = classify_edges(mesh, sorted_half_edges(mesh), r);
  count_pinch_vertices(mesh, fans, r);
  r.closed = nf > 0 && r.boundary_edges == 0;
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0;
  r.oriented = r.inconsistent_edges == 0;

  // Geometry: volume about the bounding-box centre (less cancellation far from the origin), area, quality.
  const Eigen::Vector3d o = 0.5 * (r.bbox_min + r.bbox_max);
  const std::vector<char> degenerate = measure_faces(mesh, o, options, r);
  r.volume = signed_volume(mesh, o);
  r.outward = r.closed && r.oriented && r.volume > 0;
  if (options.self_intersections) {
    const auto pairs = find_self_intersections(mesh, &degenerate);
    r.self_intersections = static_cast<int>(pairs.size());
  }
  return r;
}

nlohmann::json to_json(const MeshCheck& c) {
  auto q = [](const QualityStats& s) { return nlohmann::json{{"min", s.min}, {"median", s.median}, {"max", s.max}}; };
  return {
      {"vertices", c.vertices},
      {"faces", c.faces},
      {"unreferenced_vertices", c.unreferenced_vertices},
      {"components", c.components},
      {"boundary_edges", c.boundary_edges},
      {"boundary_loops", c.boundary_loops},
      {"non_manifold_edges", c.non_manifold_edges},
      {"non_manifold_vertices", c.non_manifold_vertices},
      {"inconsistent_edges", c.inconsistent_edges},
      {"closed", c.closed},
      {"manifold", c.manifold},
      {"oriented", c.oriented},
      {"outward", c.outward},
      {"self_intersections", c.self_intersections},
      {"degenerate_faces", c.degenerate_faces},
      {"volume_mm3", c.volume},
      {"area_mm2", c.area},
      {"min_angle_deg", q(c.min_angle_deg)},
      {"aspect_ratio", q(c.aspect_ratio)},
      {"bbox_min_mm", {c.bbox_min.x(), c.bbox_min.y(), c.bbox_min.z()}},
      {"bbox_max_mm", {c.bbox_max.x(), c.bbox_max.y(), c.bbox_max.z()}},
      {"certified", c.certified()},
      {"problems", c.problems()},
  };
}

}  // namespace vtrecon
