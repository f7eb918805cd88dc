#include <vtrecon/mesh/untangle_tet_mesh.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>

namespace vtrecon {
namespace {

using Vec3 = Eigen::Vector3d;

// Smallest dihedral angle in degrees for a positive element (or less, for a large radius-edge ratio); an inverted or flat one ranks below every positive one,
// the more inverted the lower (signed volume over the cube of its longest edge, minus 1).
double element_quality(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) {
  const double six_v = (p1 - p0).cross(p2 - p0).dot(p3 - p0);
  if (!(six_v > 0)) {
    const double l = std::max({(p1 - p0).norm(), (p2 - p0).norm(), (p3 - p0).norm(), (p2 - p1).norm(),
                               (p3 - p1).norm(), (p3 - p2).norm(), 1e-300});
    return -1.0 + six_v / (l * l * l);
  }
  // Outward normals of the faces opposite each vertex; the interior angle at the edge shared by faces i and j is
  // pi minus the angle between their outward normals.
  const std::array<Vec3, 4> p{p0, p1, p2, p3};
  std::array<Vec3, 4> n;
  for (int i = 0; i < 4; ++i) {
    const Vec3& a = p[(i + 1) % 4];
    const Vec3& b = p[(i + 2) % 4];
    const Vec3& c = p[(i + 3) % 4];
    Vec3 m = (b - a).cross(c - a);
    if (m.dot(p[i] - a) > 0) m = -m;
    n[i] = m.normalized();
  }
  double cmax = -1;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) cmax = std::max(cmax, -n[i].dot(n[j]));
  const double dihedral = std::acos(std::clamp(cmax, -1.0, 1.0)) * 180.0 / M_PI;
  // The radius-edge ratio on the same scale (the regular element's 0.612 maps to its 70.53 degrees), so that a cap
  // with one short edge and fair angles is bad too: the remesh bound checks both.
  const Vec3 a = p1 - p0, b = p2 - p0, c = p3 - p0;
  const Vec3 cc = (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) + c.squaredNorm() * a.cross(b)) /
                  (2.0 * six_v);
  const double lmin = std::min({a.norm(), b.norm(), c.norm(), (p2 - p1).norm(), (p3 - p1).norm(), (p3 - p2).norm()});
  const double radius_edge = cc.norm() / lmin;
  return std::min(dihedral, 70.5288 * (std::sqrt(6.0) / 4.0) / radius_edge);
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

class Untangler {
 public:
  Untangler(TetMesh& mesh, const TriMesh& surface, const BoundaryNodeMap& map, const UntangleOptions& o)
      : m_(mesh), s_(surface), o_(o) {
    index_stars();
    index_surface(map);
    find_creases();
  }

  UntangleResult run();

 private:
  TetMesh& m_;
  const TriMesh& s_;
  const UntangleOptions& o_;
  std::vector<int> star_begin_, star_;           // node -> elements (CSR)
  std::vector<std::vector<int>> vertex_faces_;   // surface vertex -> faces
  std::vector<int> node_face_;                   // boundary node -> its surface face, -1 for interior nodes
  std::vector<char> crease_;                     // per face edge 3 f + k (F(f,k) -> F(f,k+1)): a crease
  std::vector<int> crease_degree_;               // surface vertex -> crease edges at it

  void index_stars();
  void index_surface(const BoundaryNodeMap& map);
  double quality(int t) const;
  double star_quality(int v) const;
  int count_bad(int* inverted) const;
  std::vector<int> movable_nodes() const;
  void find_creases();
  bool same_class(int f, int g) const;
  std::vector<int> around(int face) const;
  bool project(int v, const Vec3& target, Vec3& on_surface, int& face) const;
  bool improve(int v);
};

void Untangler::index_stars() {
  const int n = m_.num_nodes();
  star_begin_.assign(static_cast<size_t>(n) + 1, 0);
  for (int t = 0; t < m_.num_tets(); ++t)
    for (int k = 0; k < 4; ++k) ++star_begin_[static_cast<size_t>(m_.T(t, k)) + 1];
  for (int v = 0; v < n; ++v) star_begin_[static_cast<size_t>(v) + 1] += star_begin_[static_cast<size_t>(v)];
  star_.resize(static_cast<size_t>(star_begin_.back()));
  std::vector<int> fill(star_begin_.begin(), star_begin_.end() - 1);
  for (int t = 0; t < m_.num_tets(); ++t)
    for (int k = 0; k < 4; ++k) star_[static_cast<size_t>(fill[static_cast<size_t>(m_.T(t, k))]++)] = t;
}

void Untangler::index_surface(const BoundaryNodeMap& map) {
  vertex_faces_.assign(static_cast<size_t>(s_.num_vertices()), {});
  for (int f = 0; f < s_.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) vertex_faces_[static_cast<size_t>(s_.F(f, k))].push_back(f);
  node_face_.assign(static_cast<size_t>(m_.num_nodes()), -1);
  for (size_t k = 0; k < map.nodes.size(); ++k) {
    if (map.faces[k] < 0 || map.faces[k] >= s_.num_faces())
      throw InputError("untangle_tet_mesh: boundary node " + std::to_string(map.nodes[k]) + " maps to face " +
                       std::to_string(map.faces[k]) + ", expected an index in [0, " +
                       std::to_string(s_.num_faces()) + ")");
    node_face_[static_cast<size_t>(map.nodes[k])] = map.faces[k];
  }
}

double Untangler::quality(int t) const {
  return element_quality(m_.V.row(m_.T(t, 0)).transpose(), m_.V.row(m_.T(t, 1)).transpose(),
                         m_.V.row(m_.T(t, 2)).transpose(), m_.V.row(m_.T(t, 3)).transpose());
}

double Untangler::star_quality(int v) const {
  double q = INFINITY;
  for (int i = star_begin_[static_cast<size_t>(v)]; i < star_begin_[static_cast<size_t>(v) + 1]; ++i)
    q = std::min(q, quality(star_[static_cast<size_t>(i)]));
  return q;
}

int Untangler::count_bad(int* inverted) const {
  int bad = 0;
  *inverted = 0;
  for (int t = 0; t < m_.num_tets(); ++t) {
    const double q = quality(t);
    if (q < o_.bad_dihedral_deg) ++bad;
    if (q < 0) ++*inverted;
  }
  return bad;
}

// Nodes of bad elements, grown by `rings` element rings, in ascending order (the sweep order).
std::vector<int> Untangler::movable_nodes() const {
  std::vector<char> in(static_cast<size_t>(m_.num_nodes()), 0);
  for (int t = 0; t < m_.num_tets(); ++t)
    if (quality(t) < o_.bad_dihedral_deg)
      for (int k = 0; k < 4; ++k) in[static_cast<size_t>(m_.T(t, k))] = 1;
  for (int r = 0; r < o_.rings; ++r) {
    std::vector<char> next = in;
    for (int v = 0; v < m_.num_nodes(); ++v)
      if (in[static_cast<size_t>(v)])
        for (int i = star_begin_[static_cast<size_t>(v)]; i < star_begin_[static_cast<size_t>(v) + 1]; ++i)
          for (int k = 0; k < 4; ++k) next[static_cast<size_t>(m_.T(star_[static_cast<size_t>(i)], k))] = 1;
    in.swap(next);
  }
  std::vector<int> nodes;
  for (int v = 0; v < m_.num_nodes(); ++v)
    if (in[static_cast<size_t>(v)]) nodes.push_back(v);
  return nodes;
}

// Surfaces are split into classes a node may slide across: walls and bridges (two articulators, or a wall and a
// bridge: their rim then moves by at most the node's slide, a fraction of an element), and each opening label
// (inlet, outlet, cap) on its own, so the planar ends where solvers put boundary conditions keep their rims.
bool Untangler::same_class(int f, int g) const {
  if (!s_.has_labels()) return true;
  const auto cls = [](int l) { return surface_label::is_wall(l) || l == surface_label::bridge ? -1 : l; };
  return cls(s_.labels[f]) == cls(s_.labels[g]);
}

// Creases: edges whose faces turn by more than the feature angle, border different classes, or have no second face.
void Untangler::find_creases() {
  std::vector<std::array<int, 3>> edges;  // (min vertex, max vertex, face edge)
  for (int f = 0; f < s_.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = s_.F(f, k), b = s_.F(f, (k + 1) % 3);
      edges.push_back({std::min(a, b), std::max(a, b), 3 * f + k});
    }
  std::sort(edges.begin(), edges.end());
  const auto normal = [&](int f) {
    const Vec3 a = s_.V.row(s_.F(f, 0)).transpose(), b = s_.V.row(s_.F(f, 1)).transpose(),
               c = s_.V.row(s_.F(f, 2)).transpose();
    return (b - a).cross(c - a).normalized();
  };
  const double cos_feature = std::cos(o_.feature_angle_deg * M_PI / 180.0);
  crease_.assign(edges.size(), 1);
  crease_degree_.assign(static_cast<size_t>(s_.num_vertices()), 0);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j][0] == edges[i][0] && edges[j][1] == edges[i][1]) ++j;
    bool crease = j - i != 2;
    if (!crease) {
      const int f = edges[i][2] / 3, g = edges[i + 1][2] / 3;
      crease = !same_class(f, g) || !(normal(f).dot(normal(g)) >= cos_feature);
    }
    for (size_t k = i; k < j; ++k) crease_[static_cast<size_t>(edges[k][2])] = crease;
    if (crease) ++crease_degree_[static_cast<size_t>(edges[i][0])], ++crease_degree_[static_cast<size_t>(edges[i][1])];
    i = j;
  }
}

// The faces sharing a vertex with `face`.
std::vector<int> Untangler::around(int face) const {
  std::vector<int> faces;
  for (int k = 0; k < 3; ++k)
    for (int f : vertex_faces_[static_cast<size_t>(s_.F(face, k))]) faces.push_back(f);
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

// Where `target` lands when node v slides: a node on a crease stays on the crease (the closest point of the crease
// edges around it), a node at a corner (a vertex where other than two creases meet) stays put, any other node lands
// on the faces around it that lie on its side of every crease (its class, turning by at most the feature angle from
// its own face). Returns false when the node cannot move.
bool Untangler::project(int v, const Vec3& target, Vec3& on_surface, int& face) const {
  const int f0 = node_face_[static_cast<size_t>(v)];
  const Vec3 p = m_.V.row(v).transpose();
  const Vec3 c[3] = {s_.V.row(s_.F(f0, 0)).transpose(), s_.V.row(s_.F(f0, 1)).transpose(),
                     s_.V.row(s_.F(f0, 2)).transpose()};
  const double tol = 1e-7 * std::max({(c[1] - c[0]).norm(), (c[2] - c[1]).norm(), (c[0] - c[2]).norm()});
  bool on_crease = false;
  for (int k = 0; k < 3; ++k) {
    if ((p - c[k]).norm() <= tol && crease_degree_[static_cast<size_t>(s_.F(f0, k))] > 0) {
      if (crease_degree_[static_cast<size_t>(s_.F(f0, k))] != 2) return false;
      on_crease = true;
    }
    if (crease_[static_cast<size_t>(3 * f0 + k)]) {
      const Vec3 e = c[(k + 1) % 3] - c[k];
      const double t = std::clamp((p - c[k]).dot(e) / e.squaredNorm(), 0.0, 1.0);
      if ((c[k] + t * e - p).norm() <= tol) on_crease = true;
    }
  }
  const std::vector<int> faces = around(f0);
  double best = INFINITY;
  if (on_crease) {
    for (int f : faces)
      for (int k = 0; k < 3; ++k) {
        if (!crease_[static_cast<size_t>(3 * f + k)]) continue;
        const Vec3 a = s_.V.row(s_.F(f, k)).transpose(), e = s_.V.row(s_.F(f, (k + 1) % 3)).transpose() - a;
        const Vec3 q = a + std::clamp((target - a).dot(e) / e.squaredNorm(), 0.0, 1.0) * e;
        if ((q - target).squaredNorm() < best) best = (q - target).squaredNorm(), on_surface = q, face = f;
      }
    return best < INFINITY;
  }
  const auto normal = [&](int f) {
    const Vec3 a = s_.V.row(s_.F(f, 0)).transpose(), b = s_.V.row(s_.F(f, 1)).transpose(),
               cc = s_.V.row(s_.F(f, 2)).transpose();
    return (b - a).cross(cc - a).normalized();
  };
  const Vec3 n0 = normal(f0);
  const double cos_feature = std::cos(o_.feature_angle_deg * M_PI / 180.0);
  for (int f : faces) {
    if (!same_class(f, f0) || !(normal(f).dot(n0) >= cos_feature)) continue;
    const Vec3 q = closest_on_triangle(target, s_.V.row(s_.F(f, 0)).transpose(), s_.V.row(s_.F(f, 1)).transpose(),
                                       s_.V.row(s_.F(f, 2)).transpose());
    if ((q - target).squaredNorm() < best) best = (q - target).squaredNorm(), on_surface = q, face = f;
  }
  return best < INFINITY;
}

// Tries the neighbours' mean (relaxed) and steps up the volume gradient of the worst element of the star; keeps the
// candidate that raises the star's worst quality most. Returns whether the node moved.
bool Untangler::improve(int v) {
  const bool boundary = node_face_[static_cast<size_t>(v)] >= 0;
  const Vec3 p = m_.V.row(v).transpose();
  Vec3 mean = Vec3::Zero();
  double h = 0;
  int worst = -1, count = 0;
  double qworst = INFINITY;
  for (int i = star_begin_[static_cast<size_t>(v)]; i < star_begin_[static_cast<size_t>(v) + 1]; ++i) {
    const int t = star_[static_cast<size_t>(i)];
    for (int k = 0; k < 4; ++k)
      if (m_.T(t, k) != v) mean += m_.V.row(m_.T(t, k)).transpose(), h += (m_.V.row(m_.T(t, k)).transpose() - p).norm(), ++count;
    const double q = quality(t);
    if (q < qworst) qworst = q, worst = t;
  }
  if (count == 0) return false;
  mean /= count;
  h /= count;
  std::vector<Vec3> candidates;
  for (double w : {1.0, 0.5, 0.25}) candidates.push_back(p + w * (mean - p));
  // d(6V)/dp for the worst element: the normal of the face opposite v, pointing to v's side.
  int k = 0;
  while (m_.T(worst, k) != v) ++k;
  const Vec3 a = m_.V.row(m_.T(worst, (k + 1) % 4)).transpose(), b = m_.V.row(m_.T(worst, (k + 2) % 4)).transpose(),
             c = m_.V.row(m_.T(worst, (k + 3) % 4)).transpose();
  Vec3 g = (b - a).cross(c - a);
  if (g.squaredNorm() > 0) {
    // Orientation: which sign raises the volume follows from the element's vertex order.
    Eigen::Matrix<double, 4, 3> P;
    for (int j = 0; j < 4; ++j) P.row(j) = m_.V.row(m_.T(worst, j));
    const auto six_v = [&](const Eigen::Matrix<double, 4, 3>& Q) {
      return (Q.row(1) - Q.row(0)).cross(Q.row(2) - Q.row(0)).dot(Q.row(3) - Q.row(0));
    };
    Eigen::Matrix<double, 4, 3> Q = P;
    Q.row(k) += g.normalized().transpose() * (1e-3 * h);
    if (six_v(Q) < six_v(P)) g = -g;
    g.normalize();
    for (double w : {0.5, 0.25, 0.1, 0.05}) candidates.push_back(p + w * h * g);
  }
  double best = star_quality(v);
  Vec3 best_p = p;
  int best_face = node_face_[static_cast<size_t>(v)];
  for (const Vec3& cand : candidates) {
    Vec3 x = cand;
    int face = best_face;
    if (boundary && !project(v, cand, x, face)) return false;
    m_.V.row(v) = x.transpose();
    const double q = star_quality(v);
    if (q > best + 1e-9) best = q, best_p = x, best_face = face;
  }
  m_.V.row(v) = best_p.transpose();
  node_face_[static_cast<size_t>(v)] = best_face;
  return best_p != p;
}

UntangleResult Untangler::run() {
  UntangleResult r;
  r.bad_before = count_bad(&r.inverted_before);
  const MatrixX3d start = m_.V;
  int bad = r.bad_before, inverted = r.inverted_before;
  for (r.sweeps = 0; r.sweeps < o_.max_sweeps && bad > 0; ++r.sweeps) {
    bool moved = false;
    for (int v : movable_nodes()) moved = improve(v) || moved;
    bad = count_bad(&inverted);
    if (!moved) break;
  }
  r.bad_after = bad;
  for (int v = 0; v < m_.num_nodes(); ++v)
    if (m_.V.row(v) != start.row(v)) {
      ++r.moved_nodes;
      if (node_face_[static_cast<size_t>(v)] >= 0) ++r.slid_boundary_nodes;
    }
  return r;
}

}  // namespace

UntangleResult untangle_tet_mesh(TetMesh& mesh, const TriMesh& surface, const BoundaryNodeMap& map,
                                 const UntangleOptions& options) {
  if (options.max_sweeps < 0 || options.rings < 0 || !(options.bad_dihedral_deg >= 0 && options.bad_dihedral_deg < 70) ||
      !(options.feature_angle_deg >= 0 && options.feature_angle_deg <= 90))
    throw InputError("untangle_tet_mesh: options out of range (max_sweeps >= 0, rings >= 0, bad_dihedral_deg 0..70, feature_angle_deg 0..90)");
  if (map.faces.size() != map.nodes.size())
    throw InputError("untangle_tet_mesh: the boundary map has " + std::to_string(map.faces.size()) + " faces for " +
                     std::to_string(map.nodes.size()) + " nodes");
  return Untangler(mesh, surface, map, options).run();
}

}  // namespace vtrecon
