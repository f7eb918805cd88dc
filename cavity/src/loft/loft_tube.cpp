#include <vtrecon/cavity/loft_tube.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <vtrecon/cavity/certify_surface.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>

#include "loft/loft_cgal2d.hpp"
#include "loft/loft_common.hpp"

namespace vtrecon {

namespace {

// A closed contour parametrised by arc length.
struct ArcRing {
  detail::CleanRing ring;
  std::vector<double> cum;  // cum[i] = arc length at vertex i; cum[n] = total length
  double length = 0.0;

  explicit ArcRing(detail::CleanRing r) : ring(std::move(r)) {
    const size_t n = ring.pts.size();
    cum.resize(n + 1, 0.0);
    for (size_t i = 0; i < n; ++i) cum[i + 1] = cum[i] + (ring.pts[(i + 1) % n] - ring.pts[i]).norm();
    length = cum[n];
  }
  double wrap(double t) const {
    t = std::fmod(t, length);
    return t < 0 ? t + length : t;
  }
  size_t edge_at(double t) const {
    t = wrap(t);
    size_t e = static_cast<size_t>(std::upper_bound(cum.begin(), cum.end(), t) - cum.begin());
    e = e == 0 ? 0 : e - 1;
    return std::min(e, ring.pts.size() - 1);
  }
  Point2 at(double t) const {
    t = wrap(t);
    const size_t e = edge_at(t);
    const size_t n = ring.pts.size();
    const double len = cum[e + 1] - cum[e];
    const double f = len > 0 ? (t - cum[e]) / len : 0.0;
    return (1 - f) * ring.pts[e] + f * ring.pts[(e + 1) % n];
  }
  int label_at(double t) const { return ring.labels[edge_at(t)]; }
  // Arc length of the point of the contour closest to q.
  double closest(const Point2& q) const {
    double best = std::numeric_limits<double>::infinity(), bt = 0.0;
    const size_t n = ring.pts.size();
    for (size_t i = 0; i < n; ++i) {
      const Point2& a = ring.pts[i];
      const Point2 d = ring.pts[(i + 1) % n] - a;
      const double l2 = d.squaredNorm();
      const double f = l2 > 0 ? std::clamp((q - a).dot(d) / l2, 0.0, 1.0) : 0.0;
      const double dist = (a + f * d - q).squaredNorm();
      if (dist < best) {
        best = dist;
        bt = cum[i] + f * (cum[i + 1] - cum[i]);
      }
    }
    return bt;
  }
};

// A fixed zig-zag triangulation of an N-gon: (0,1,N-1), (1,2,N-1), (2,N-2,N-1), ... Valid for the convex-ish
// glottis and lip contours; its pattern depends only on N, which is what keeps the connectivity frame-invariant.
std::vector<std::array<int, 3>> strip_cap(int n) {
  std::vector<std::array<int, 3>> t;
  int lo = 1, hi = n - 1;
  t.push_back({0, 1, n - 1});
  bool advance_lo = true;
  while (hi - lo > 1) {
    if (advance_lo) {
      t.push_back({lo, lo + 1, hi});
      ++lo;
    } else {
      t.push_back({lo, hi - 1, hi});
      --hi;
    }
    advance_lo = !advance_lo;
  }
  return t;
}

bool cap_valid(const std::vector<std::array<int, 3>>& tris, const std::vector<Point2>& p) {
  for (const auto& t : tris) {
    const Point2 a = p[t[0]], b = p[t[1]], c = p[t[2]];
    const double cross = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    const double l2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (cross <= 1e-6 * l2) return false;  // inverted or a sliver a later check would call degenerate
  }
  // Positive orientation of every triangle does not exclude overlaps for non-convex rings: the areas must add up.
  double sum = 0.0;
  for (const auto& t : tris) {
    const Point2 a = p[t[0]], b = p[t[1]], c = p[t[2]];
    sum += 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
  }
  return std::abs(sum - signed_area(p)) <= 1e-9 * std::abs(signed_area(p));
}

// The contours the tube runs through: per section the outer contour of its largest polygon, cleaned and CCW, its
// plane and its area centroid in 3D.
struct TubeContours {
  std::vector<ArcRing> rings;
  std::vector<Plane> planes;
  std::vector<Eigen::Vector3d> centroids;
};

// Index of the polygon with the largest outer contour (the first of equals).
size_t largest_polygon(const Section& s) {
  size_t best = 0;
  double best_area = -1.0;
  for (size_t k = 0; k < s.polygons.size(); ++k) {
    const double a = std::abs(signed_area(s.polygons[k].shape.outer));
    if (a > best_area) best_area = a, best = k;
  }
  return best;
}

// Area centroid of a ring, in 3D.
Eigen::Vector3d ring_centroid(const Plane& plane, const Ring2& r) {
  Point2 c2 = Point2::Zero();
  double a = 0.0;
  for (size_t k = 0; k < r.size(); ++k) {
    const double w = r[k].x() * r[(k + 1) % r.size()].y() - r[(k + 1) % r.size()].x() * r[k].y();
    a += w;
    c2 += (r[k] + r[(k + 1) % r.size()]) * w;
  }
  return plane.to_3d(c2 / (3.0 * a));
}

TubeContours tube_contours(std::span<const Section> sections, TubeLoftDiagnostics& diag) {
  const int S = static_cast<int>(sections.size());
  TubeContours c;
  c.rings.reserve(S);
  for (int i = 0; i < S; ++i) {
    const Section& s = sections[i];
    const std::string ctx = "section " + std::to_string(i);
    if (s.polygons.empty()) throw InputError(ctx + ": no polygon; expected one contour per section for a tube");
    const size_t best = largest_polygon(s);
    diag.dropped_polygons += static_cast<int>(s.polygons.size()) - 1;
    const PolygonWithHoles2& shape = s.polygons[best].shape;
    diag.dropped_holes += static_cast<int>(shape.holes.size());
    c.rings.emplace_back(detail::clean_ring(shape.outer, shape.outer_labels, true,
                                            ctx + " polygon " + std::to_string(best) + " outer contour"));
    c.planes.push_back(s.plane);
    c.centroids.push_back(ring_centroid(s.plane, c.rings.back().ring.pts));
  }
  if (diag.dropped_polygons > 0)
    diag.warnings.push_back(std::to_string(diag.dropped_polygons) +
                            " polygons besides the largest of their section were left out (use the branching loft "
                            "for side branches)");
  if (diag.dropped_holes > 0)
    diag.warnings.push_back(std::to_string(diag.dropped_holes) + " holes were filled (a tube has none)");
  return c;
}

// Start on the contour nearest to where start_line crosses the plane.
double start_on_line(const ArcRing& ar, const Plane& pl, const std::pair<Eigen::Vector3d, Eigen::Vector3d>& line,
                     const std::string& ctx) {
  const auto& [p, d] = line;
  const double den = pl.normal.dot(d);
  if (std::abs(den) < 1e-9 * std::max(1.0, d.norm()))
    throw InputError(ctx + ": start_line is parallel to the section plane; expected a line crossing every plane");
  const Eigen::Vector3d q = p + d * (pl.normal.dot(pl.origin - p) / den);
  return ar.closest(pl.to_2d(q));
}

// Start where the contour crosses start_plane: on the first contour the crossing farthest along start_side, on the
// others the one nearest to the previous contour's start `prev0`.
double start_on_plane(const ArcRing& ar, const Plane& pl, int i, const Eigen::Vector3d& prev0,
                      const TubeLoftOptions& options, const std::string& ctx) {
  const Plane& sp = *options.start_plane;
  const size_t n = ar.ring.pts.size();
  double best = std::numeric_limits<double>::infinity();
  double t0 = 0.0;
  bool found = false;
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d a = pl.to_3d(ar.ring.pts[k]), b = pl.to_3d(ar.ring.pts[(k + 1) % n]);
    const double da = sp.signed_distance(a), db = sp.signed_distance(b);
    if ((da < 0) == (db < 0) && da != 0) continue;
    if (da == db) continue;
    const double f = std::clamp(da / (da - db), 0.0, 1.0);
    const Eigen::Vector3d x = (1 - f) * a + f * b;
    const double score = i == 0 ? -options.start_side.dot(x) : (x - prev0).norm();
    if (score < best) {
      best = score;
      t0 = ar.cum[k] + f * (ar.cum[k + 1] - ar.cum[k]);
      found = true;
    }
  }
  if (!found)
    throw InputError(ctx +
                     ": the contour does not cross start_plane; expected every contour to cross it "
                     "(e.g. the mid-sagittal plane)");
  return t0;
}

// First contour: the point farthest along the plane's u axis, a frame-stable choice.
double start_farthest_along_u(const ArcRing& ar) {
  double best = -std::numeric_limits<double>::infinity();
  double t0 = 0.0;
  for (size_t k = 0; k < ar.ring.pts.size(); ++k)
    if (ar.ring.pts[k].x() > best) best = ar.ring.pts[k].x(), t0 = ar.cum[k];
  return t0;
}

// Minimal twist: the start offset (at 1/8 of the sample spacing) minimising the squared distances between
// corresponding centroid-relative vertices of this contour (i) and the previous one, whose samples are in V.
double start_min_twist(const ArcRing& ar, const Plane& pl, int i, int N, const MatrixX3d& V,
                       const std::vector<Eigen::Vector3d>& centroids) {
  const int sub = 8;
  const double step = ar.length / (N * sub);
  double best = std::numeric_limits<double>::infinity();
  double t0 = 0.0;
  std::vector<Eigen::Vector3d> dense(N * sub);
  for (int k = 0; k < N * sub; ++k) dense[k] = pl.to_3d(ar.at(k * step)) - centroids[i];
  for (int sft = 0; sft < N * sub; ++sft) {
    double cost = 0.0;
    for (int j = 0; j < N && cost < best; ++j)
      cost += (dense[(sft + j * sub) % (N * sub)] - (Eigen::Vector3d(V.row((i - 1) * N + j)) - centroids[i - 1]))
                  .squaredNorm();
    if (cost < best) best = cost, t0 = sft * step;
  }
  return t0;
}

// Start arc length of contour i, by the first rule the options select.
double start_arc_length(const TubeContours& c, int i, int N, const MatrixX3d& V, const TubeLoftOptions& options) {
  const ArcRing& ar = c.rings[i];
  const Plane& pl = c.planes[i];
  const std::string ctx = "section " + std::to_string(i);
  const Eigen::Vector3d prev0 = i > 0 ? Eigen::Vector3d(V.row((i - 1) * N)) : Eigen::Vector3d::Zero();
  if (options.start_line) return start_on_line(ar, pl, *options.start_line, ctx);
  if (options.start_plane) return start_on_plane(ar, pl, i, prev0, options, ctx);
  if (i == 0) return start_farthest_along_u(ar);
  return start_min_twist(ar, pl, i, N, V, c.centroids);
}

// Angle between the start vectors (from the centroids) of contours i - 1 and i; none when one is degenerate.
std::optional<double> start_twist_deg(const TubeContours& c, int i, int N, const MatrixX3d& V) {
  const Eigen::Vector3d a = Eigen::Vector3d(V.row(i * N)) - c.centroids[i];
  const Eigen::Vector3d b = Eigen::Vector3d(V.row((i - 1) * N)) - c.centroids[i - 1];
  const double d = a.norm() * b.norm();
  if (!(d > 0)) return std::nullopt;
  return std::acos(std::clamp(a.dot(b) / d, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// N samples per contour, equally spaced in arc length from its start, as the rows of V; edge_label[v] = the label of
// the contour edge in the middle of the sample interval that starts at v.
void sample_contours(const TubeContours& c, int N, const TubeLoftOptions& options, MatrixX3d& V,
                     std::vector<int>& edge_label, TubeLoftDiagnostics& diag) {
  const int S = static_cast<int>(c.rings.size());
  for (int i = 0; i < S; ++i) {
    const ArcRing& ar = c.rings[i];
    const double t0 = start_arc_length(c, i, N, V, options);
    for (int j = 0; j < N; ++j) {
      const double t = t0 + j * ar.length / N;
      V.row(i * N + j) = c.planes[i].to_3d(ar.at(t)).transpose();
      edge_label[i * N + j] = ar.label_at(t + 0.5 * ar.length / N);
    }
    if (i == 0) continue;
    if (const auto twist = start_twist_deg(c, i, N, V)) diag.max_twist_deg = std::max(diag.max_twist_deg, *twist);
  }
}

// The tube's triangles with their surface labels.
struct FaceList {
  std::vector<std::array<int, 3>> faces;
  std::vector<int> labels;
  void add(int a, int b, int c, int label, bool flip) {
    if (flip) std::swap(b, c);
    faces.push_back({a, b, c});
    labels.push_back(label);
  }
};

// Two triangles between each pair of consecutive samples of consecutive contours.
void add_side_faces(int S, int N, int dir, const std::vector<int>& edge_label, FaceList& out) {
  for (int i = 0; i + 1 < S; ++i) {
    for (int j = 0; j < N; ++j) {
      const int a = i * N + j, a1 = i * N + (j + 1) % N, b = (i + 1) * N + j, b1 = (i + 1) * N + (j + 1) % N;
      // (a, a1, b): contour tangent x sequence direction = outward for a CCW contour.
      out.add(a, a1, b, detail::surface_label_of_edge(edge_label[a]), dir < 0);
      out.add(a1, b1, b, detail::surface_label_of_edge(edge_label[b]), dir < 0);
    }
  }
}

// The inlet (end 0, first contour) and outlet (end 1, last contour) caps: the fixed strip pattern, or a constrained
// Delaunay triangulation where that pattern is invalid.
void add_cap_faces(int end, const TubeContours& c, int N, int dir, const MatrixX3d& V, FaceList& out,
                   TubeLoftDiagnostics& diag) {
  const int S = static_cast<int>(c.rings.size());
  const int i = end == 0 ? 0 : S - 1;
  std::vector<Point2> p2(N);
  for (int j = 0; j < N; ++j) p2[j] = c.planes[i].to_2d(Eigen::Vector3d(V.row(i * N + j)));
  std::vector<std::array<int, 3>> tris = strip_cap(N);
  if (!cap_valid(tris, p2)) {
    tris = detail::triangulate_rings({p2}, "section " + std::to_string(i) + " cap");
    diag.fixed_caps = false;
    diag.warnings.push_back("section " + std::to_string(i) +
                            ": the contour is too far from convex for the fixed cap pattern; the cap was "
                            "triangulated by constrained Delaunay, so its connectivity follows the geometry");
  }
  // CCW in plane coordinates means normal +n; the inlet faces against the sequence, the outlet along it.
  const bool flip = end == 0 ? dir > 0 : dir < 0;
  const int label = end == 0 ? surface_label::inlet : surface_label::outlet;
  for (const auto& t : tris) out.add(i * N + t[0], i * N + t[1], i * N + t[2], label, flip);
}

TriMesh tube_mesh(MatrixX3d V, const FaceList& fl) {
  TriMesh m;
  m.name = "cavity_tube";
  m.V = std::move(V);
  m.F.resize(static_cast<Eigen::Index>(fl.faces.size()), 3);
  m.labels.resize(static_cast<Eigen::Index>(fl.faces.size()));
  for (size_t f = 0; f < fl.faces.size(); ++f) {
    m.F.row(f) << fl.faces[f][0], fl.faces[f][1], fl.faces[f][2];
    m.labels[f] = fl.labels[f];
  }
  return m;
}

}  // namespace

TubeLoftResult loft_tube(std::span<const Section> sections, const TubeLoftOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  TubeLoftResult result;
  TubeLoftDiagnostics& diag = result.diagnostics;
  const int N = options.samples;
  if (N < 8) throw InputError("loft_tube: samples = " + std::to_string(N) + "; expected at least 8");
  if (sections.size() < 2)
    throw InputError("loft_tube: " + std::to_string(sections.size()) + " sections; expected at least 2");
  const int S = static_cast<int>(sections.size());
  diag.sections = S;
  diag.samples = N;

  const TubeContours contours = tube_contours(sections, diag);
  const int dir = detail::sequence_direction(contours.centroids, contours.planes);
  MatrixX3d V(S * N, 3);
  std::vector<int> edge_label(S * N);
  sample_contours(contours, N, options, V, edge_label, diag);

  FaceList faces;
  add_side_faces(S, N, dir, edge_label, faces);
  for (int end = 0; end < 2; ++end) add_cap_faces(end, contours, N, dir, V, faces, diag);

  result.mesh = tube_mesh(std::move(V), faces);
  if (options.certify) result.check = certify_surface(result.mesh, "tube loft");
  diag.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

nlohmann::json to_json(const TubeLoftDiagnostics& d) {
  return {{"sections", d.sections},          {"samples", d.samples},
          {"dropped_polygons", d.dropped_polygons}, {"dropped_holes", d.dropped_holes},
          {"fixed_caps", d.fixed_caps},      {"max_twist_deg", d.max_twist_deg},
          {"warnings", d.warnings},          {"seconds", d.seconds}};
}

}  // namespace vtrecon
