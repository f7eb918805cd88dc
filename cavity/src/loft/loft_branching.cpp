#include <vtrecon/cavity/loft_branching.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <cstdio>

#include <Eigen/Geometry>

#include <vtrecon/cavity/certify_surface.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>

#include <vtrecon/geom/intersection_area.hpp>

#include "loft/loft_cgal2d.hpp"
#include "loft/loft_common.hpp"

namespace vtrecon {

namespace {

// Edge label of a partition cut inside a polygon: not on any articulator, the faces rising from it take the
// label of the partner contour.
constexpr int kCutEdge = -1000;

struct IdRing {
  std::vector<int> ids;     // indices into the plane's vertex list
  std::vector<int> labels;  // edge ids[k] -> ids[k+1]
};

// A part of a polygon's outer region assigned to one partner polygon of the neighbouring section.
struct Piece {
  Ring2 pts;          // CCW, plane coordinates
  int partner = -1;   // polygon index in the neighbouring section, -1 for a part without partner (capped)
  IdRing ring;
};

// How the slab on one side of a plane uses a polygon.
struct SideUse {
  enum Kind { none, rings, pieces } kind = none;
  std::vector<char> kept_holes;  // rings: holes that continue into this slab (the others are filled there)
  std::vector<Piece> parts;      // pieces
  int partner = -1;              // rings: partner polygon in the neighbouring section
};

struct Poly {
  detail::CleanRing outer;
  std::vector<detail::CleanRing> holes;
  PolygonWithHoles2 shape;  // cleaned, for overlaps
  double area = 0.0;
  Point2 centroid = Point2::Zero();
  Eigen::AlignedBox2d box;
  IdRing outer_ids;
  std::vector<IdRing> hole_ids;
  SideUse side[2];  // 0: slab towards the previous section, 1: towards the next
  bool detached = false;  // part of a pocket connected to neither end section: left out
};

struct PlaneData {
  Plane plane;
  std::vector<Poly> polys;
  std::vector<Point2> verts;  // every vertex of this plane
  int base = 0;               // offset of verts in the mesh
  double eps = 1e-9;
};

// One tiling job: contour `ring_a` (plane i) to contour `ring_b` (plane i+1). A ring reference is
// (polygon, which): which = -1 outer, >= 0 hole, <= -2 piece (-2 - index) on the slab's side of that polygon.
struct RingRef {
  int poly = -1, which = -1;
};
struct Tile {
  int slab = 0;
  RingRef a, b;
};

PolygonWithHoles2 project(const Poly& p, const Plane& from, const Plane& to) {
  PolygonWithHoles2 out;
  auto map = [&](const Ring2& r) {
    Ring2 o;
    o.reserve(r.size());
    for (const Point2& q : r) o.push_back(to.to_2d(from.to_3d(q)));
    return o;
  };
  out.outer = map(p.shape.outer);
  for (const Ring2& h : p.shape.holes) out.holes.push_back(map(h));
  return out;
}

Eigen::AlignedBox2d box_of(const Ring2& r) {
  Eigen::AlignedBox2d b;
  for (const Point2& p : r) b.extend(p);
  return b;
}

bool inside(const PolygonWithHoles2& p, const Point2& q) { return contains(p, q); }

// Overlap of two polygons for correspondence. Consecutive sections of one tube overlap almost entirely; when each
// centroid lies inside the other polygon the smaller area stands in for the overlap (it only ranks links), which
// spares the overlap computation for most pairs. Partial overlaps (branch openings) are computed
// (intersection_area, to rounding).
double overlap_estimate(const PolygonWithHoles2& a, double area_a, const PolygonWithHoles2& b) {
  const double area_b = area(b);
  if (inside(b, vtrecon::centroid(a)) && inside(a, vtrecon::centroid(b))) return std::min(area_a, area_b);
  return intersection_area(a, b);
}

// Convex polygon `cell` clipped by the half-plane n.x <= c.
Ring2 clip_halfplane(const Ring2& cell, const Point2& n, double c) {
  Ring2 out;
  const size_t m = cell.size();
  for (size_t i = 0; i < m; ++i) {
    const Point2& p = cell[i];
    const Point2& q = cell[(i + 1) % m];
    const double dp = n.dot(p) - c, dq = n.dot(q) - c;
    if (dp <= 0) out.push_back(p);
    if ((dp < 0 && dq > 0) || (dp > 0 && dq < 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
  }
  return out;
}

// Power-diagram cells of the partner centroids (weights: partner area / pi, i.e. squared equivalent radii), so
// that a partition line between a wide and a narrow branch sits nearer the narrow one.
std::vector<Ring2> power_cells(const std::vector<Point2>& c, const std::vector<double>& w,
                               const Eigen::AlignedBox2d& box) {
  const Point2 lo = box.min(), hi = box.max();
  const Ring2 frame{lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  std::vector<Ring2> cells;
  for (size_t j = 0; j < c.size(); ++j) {
    Ring2 cell = frame;
    for (size_t k = 0; k < c.size() && cell.size() >= 3; ++k) {
      if (k == j) continue;
      const Point2 n = 2.0 * (c[k] - c[j]);
      const double rhs = c[k].squaredNorm() - c[j].squaredNorm() - w[k] + w[j];
      cell = clip_halfplane(cell, n, rhs);
    }
    cells.push_back(cell);
  }
  return cells;
}

double seg_distance(const Point2& p, const Point2& a, const Point2& b, double* param = nullptr) {
  const Point2 d = b - a;
  const double l2 = d.squaredNorm();
  const double f = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  if (param) *param = f;
  return (a + f * d - p).norm();
}

// Drops contour vertices that lie within `tol` of the chord joining their neighbours, the deviation measured over
// every input vertex the chord replaces, so the contour moves by at most `tol`, and the tips of micro-spikes
// (below). Detected contours carry notches of
// a few micrometres where a bridge meets a wall (an edge that runs backwards for 0.002 mm); the bands tiled onto
// two such notches on consecutive planes fold through each other. A merged edge keeps the label of the longer of
// its two edges.
constexpr double kSpikeFactor = 10.0;

void simplify_ring(detail::CleanRing& r, double tol) {
  const int n = static_cast<int>(r.pts.size());
  if (!(tol > 0) || n <= 3) return;
  std::vector<int> keep(n), labels = r.labels;  // labels[k]: edge keep[k] -> keep[k + 1]
  for (int k = 0; k < n; ++k) keep[k] = k;
  std::vector<char> noise(n, 0);
  const Ring2& P = r.pts;
  for (bool changed = true; changed && keep.size() > 3;) {
    changed = false;
    for (size_t k = 0; k < keep.size() && keep.size() > 3;) {
      const size_t m = keep.size(), kp = (k + m - 1) % m;
      const int ip = keep[kp], in = keep[(k + 1) % m];
      double dev = 0.0;
      for (int t = (ip + 1) % n; t != in && dev <= tol; t = (t + 1) % n)
        if (!noise[t]) dev = std::max(dev, seg_distance(P[t], P[ip], P[in]));
      // A micro-spike: the contour turns back by more than 120 degrees over an edge shorter than spike_factor * tol
      // (a bridge end snapped past its wall corner); far below any resolution of the detection, and it folds the
      // bands of a thin slab.
      const Point2 e0 = P[ip] - P[keep[k]], e1 = P[in] - P[keep[k]];
      const double shortest = std::min(e0.norm(), e1.norm());
      const bool spike = shortest < kSpikeFactor * tol && e0.dot(e1) > 0.5 * e0.norm() * e1.norm();
      if (dev > tol && !spike) {
        ++k;
        continue;
      }
      if (dev > tol) noise[keep[k]] = 1;  // a spike tip: later chords need not stay near it
      if ((P[keep[k]] - P[ip]).norm() < (P[in] - P[keep[k]]).norm()) labels[kp] = labels[k];
      keep.erase(keep.begin() + static_cast<std::ptrdiff_t>(k));
      labels.erase(labels.begin() + static_cast<std::ptrdiff_t>(k));
      changed = true;
    }
  }
  if (static_cast<int>(keep.size()) == n) return;
  detail::CleanRing out;
  for (int k : keep) out.pts.push_back(P[k]);
  out.labels = std::move(labels);
  // A contour that simplification would turn over or flatten stays as it was.
  if (std::abs(signed_area(out.pts)) < 0.5 * std::abs(signed_area(P)) ||
      (signed_area(out.pts) > 0) != (signed_area(P) > 0))
    return;
  r = std::move(out);
}

// True when two edges (p0, p1) and (q0, q1) intersect or touch (double-precision orientation tests; a near-touch
// counts, which only makes the check below more cautious).
bool edges_meet(const Point2& p0, const Point2& p1, const Point2& q0, const Point2& q1) {
  auto orient = [](const Point2& a, const Point2& b, const Point2& c) {
    const double d = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    return d > 0 ? 1 : (d < 0 ? -1 : 0);
  };
  const int o1 = orient(p0, p1, q0), o2 = orient(p0, p1, q1), o3 = orient(q0, q1, p0), o4 = orient(q0, q1, p1);
  if (o1 != o2 && o3 != o4) return true;
  auto on = [](const Point2& a, const Point2& b, const Point2& c) {  // c on segment ab, given collinear
    return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
           c.y() <= std::max(a.y(), b.y());
  };
  return (o1 == 0 && on(p0, p1, q0)) || (o2 == 0 && on(p0, p1, q1)) || (o3 == 0 && on(q0, q1, p0)) ||
         (o4 == 0 && on(q0, q1, p1));
}

// True when no two edges of the rings meet except consecutive edges of one ring at their shared vertex.
bool rings_are_simple(const std::vector<const Ring2*>& rings) {
  struct Edge {
    Point2 a, b;
    Eigen::AlignedBox2d box;
    int ring, index, size;
  };
  std::vector<Edge> edges;
  for (int r = 0; r < static_cast<int>(rings.size()); ++r) {
    const Ring2& R = *rings[r];
    const int n = static_cast<int>(R.size());
    for (int k = 0; k < n; ++k) {
      Eigen::AlignedBox2d b(R[k]);
      b.extend(R[(k + 1) % n]);
      edges.push_back({R[k], R[(k + 1) % n], b, r, k, n});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.box.min().x() < y.box.min().x(); });
  for (size_t i = 0; i < edges.size(); ++i)
    for (size_t j = i + 1; j < edges.size() && edges[j].box.min().x() <= edges[i].box.max().x(); ++j) {
      const Edge& e = edges[i];
      const Edge& f = edges[j];
      if (!e.box.intersects(f.box)) continue;
      if (e.ring == f.ring) {
        const int d = std::abs(e.index - f.index);
        if (d == 1 || d == e.size - 1) continue;  // consecutive: they share a vertex by construction
      }
      if (edges_meet(e.a, e.b, f.a, f.b)) return false;
    }
  return true;
}

// Cells separating the partners along the middle of the gap between them: for every pair, the half-plane
// bounded by the perpendicular bisector of their closest points. Unlike centroid bisectors this follows the
// tissue between a wide tract and a narrow side channel. Pairs that touch fall back to the power bisector.
std::vector<Ring2> gap_cells(const std::vector<PolygonWithHoles2>& partners, const Eigen::AlignedBox2d& box) {
  const size_t k = partners.size();
  std::vector<Point2> c(k);
  std::vector<double> w(k);
  for (size_t j = 0; j < k; ++j) c[j] = vtrecon::centroid(partners[j]), w[j] = area(partners[j]) / std::numbers::pi;
  const Point2 lo = box.min(), hi = box.max();
  const Ring2 frame{lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  std::vector<Ring2> cells(k, frame);
  for (size_t j = 0; j < k; ++j)
    for (size_t q = j + 1; q < k; ++q) {
      const Ring2& A = partners[j].outer;
      const Ring2& B = partners[q].outer;
      double best = std::numeric_limits<double>::infinity();
      Point2 pa = c[j], pb = c[q];
      auto scan = [&](const Ring2& P, const Ring2& Q, bool swap) {
        for (const Point2& p : P)
          for (size_t e = 0; e < Q.size(); ++e) {
            double f;
            const double d = seg_distance(p, Q[e], Q[(e + 1) % Q.size()], &f);
            if (d < best) {
              best = d;
              const Point2 x = Q[e] + f * (Q[(e + 1) % Q.size()] - Q[e]);
              if (swap) pa = x, pb = p;
              else pa = p, pb = x;
            }
          }
      };
      scan(A, B, false);
      scan(B, A, true);
      Point2 n;
      double rhs;
      if (best > 1e-6 && !inside(partners[q], pa) && !inside(partners[j], pb)) {
        n = pb - pa;
        rhs = n.dot(0.5 * (pa + pb));
      } else {
        n = 2.0 * (c[q] - c[j]);
        rhs = c[q].squaredNorm() - c[j].squaredNorm() - w[q] + w[j];
      }
      cells[j] = clip_halfplane(cells[j], n, rhs);
      cells[q] = clip_halfplane(cells[q], -n, -rhs);
    }
  return cells;
}

// Cells partitioning `ring` among the partners: gap cells when they cover the ring (always for two partners;
// pairwise gap bisectors of three or more can leave a cyclic region uncovered), power cells otherwise.
std::vector<Ring2> partition_cells(const std::vector<PolygonWithHoles2>& partners, const Eigen::AlignedBox2d& box,
                                   const Ring2& ring) {
  std::vector<Ring2> cells = gap_cells(partners, box);
  if (partners.size() <= 2) return cells;
  double covered = 0.0;
  for (const Ring2& c : cells)
    for (const Ring2& part : detail::clip_ring_to_convex(ring, c)) covered += std::abs(signed_area(part));
  if (std::abs(covered - std::abs(signed_area(ring))) <= 1e-9 * std::abs(signed_area(ring))) return cells;
  std::vector<Point2> c;
  std::vector<double> w;
  for (const PolygonWithHoles2& p : partners) c.push_back(vtrecon::centroid(p)), w.push_back(area(p) / std::numbers::pi);
  return power_cells(c, w, box);
}

// Minimal-area band of triangles between two closed contours on consecutive planes (dynamic programme over
// the m x n grid of vertex pairings, start pair by centroid-relative proximity).
void tile_rings(const IdRing& A, const IdRing& B, const MatrixX3d& V, int dir, std::vector<std::array<int, 3>>& F,
                std::vector<int>& L) {
  const int m = static_cast<int>(A.ids.size()), n = static_cast<int>(B.ids.size());
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (int id : A.ids) ca += V.row(id).transpose();
  for (int id : B.ids) cb += V.row(id).transpose();
  ca /= m;
  cb /= n;
  const Eigen::Vector3d a0 = V.row(A.ids[0]).transpose() - ca;
  int b0 = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const double d = (V.row(B.ids[k]).transpose() - cb - a0).squaredNorm();
    if (d < best) best = d, b0 = k;
  }
  std::vector<Eigen::Vector3d> PA(m + 1), PB(n + 1);
  for (int i = 0; i <= m; ++i) PA[i] = V.row(A.ids[i % m]).transpose();
  for (int j = 0; j <= n; ++j) PB[j] = V.row(B.ids[(j + b0) % n]).transpose();
  // Normalised arc length along each contour from the start pair: the optimal band stays near the diagonal
  // tA = tB, so the programme first searches a band around it and falls back to the full grid if the band
  // cannot reach the end (a contour with very uneven edge lengths).
  auto arc = [](const std::vector<Eigen::Vector3d>& P) {
    std::vector<double> t(P.size(), 0.0);
    for (size_t k = 1; k < P.size(); ++k) t[k] = t[k - 1] + (P[k] - P[k - 1]).norm();
    for (double& x : t) x /= std::max(t.back(), 1e-300);
    return t;
  };
  const std::vector<double> ta = arc(PA), tb = arc(PB);
  auto tri_area = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    return (b - a).cross(c - a).norm();  // twice the area: the factor does not change the optimum
  };
  const int W = n + 1;
  std::vector<double> cost(static_cast<size_t>(m + 1) * W);
  std::vector<char> from(static_cast<size_t>(m + 1) * W, 0);  // 1: came by advancing A, 2: by advancing B
  for (double band : {0.3, 2.0}) {
    std::fill(cost.begin(), cost.end(), std::numeric_limits<double>::infinity());
    cost[0] = 0.0;
    size_t jlo = 0;
    for (int i = 0; i <= m; ++i) {
      while (jlo < static_cast<size_t>(n) && tb[jlo] < ta[i] - band) ++jlo;
      for (int j = static_cast<int>(jlo); j <= n && tb[j] <= ta[i] + band; ++j) {
        const double c = cost[static_cast<size_t>(i) * W + j];
        if (!std::isfinite(c)) continue;
        if (i < m) {
          const double v = c + tri_area(PA[i], PA[i + 1], PB[j]);
          double& t = cost[static_cast<size_t>(i + 1) * W + j];
          if (v < t) t = v, from[static_cast<size_t>(i + 1) * W + j] = 1;
        }
        if (j < n) {
          const double v = c + tri_area(PA[i], PB[j + 1], PB[j]);
          double& t = cost[static_cast<size_t>(i) * W + j + 1];
          if (v < t) t = v, from[static_cast<size_t>(i) * W + j + 1] = 2;
        }
      }
    }
    if (!std::isfinite(cost[static_cast<size_t>(m) * W + n])) continue;
    if (band > 1.0) break;
    // The band's optimum is the global one unless the path runs along the band's edge.
    bool touches = false;
    for (int i = m, j = n; (i > 0 || j > 0) && !touches;) {
      if (std::abs(tb[j] - ta[i]) > 0.9 * band) touches = true;
      if (from[static_cast<size_t>(i) * W + j] == 1) --i;
      else --j;
    }
    if (!touches) break;
    std::fill(from.begin(), from.end(), 0);
  }
  int i = m, j = n;
  while (i > 0 || j > 0) {
    const char f = from[static_cast<size_t>(i) * W + j];
    std::array<int, 3> t;
    int label;
    if (f == 1) {
      --i;
      t = {A.ids[i % m], A.ids[(i + 1) % m], B.ids[(j + b0) % n]};
      label = A.labels[i % m];
      if (label == kCutEdge) label = B.labels[(j + b0) % n];
    } else {
      --j;
      t = {A.ids[i % m], B.ids[(j + 1 + b0) % n], B.ids[(j + b0) % n]};
      label = B.labels[(j + b0) % n];
      if (label == kCutEdge) label = A.labels[i % m];
    }
    if (dir < 0) std::swap(t[1], t[2]);
    F.push_back(t);
    L.push_back(detail::surface_label_of_edge(label));
  }
}

// A star of the correspondence forest: `centre` (a polygon of one plane) continues into several `partners` of the
// neighbouring plane across slab `slab`. `centre_side` is the centre's side facing them (1: a split towards the
// next plane, 0: a merge from the previous one). The centre's outer region is partitioned into one part per
// partner (projected into the centre's plane: `partners_here`); the largest part of each cell is tiled to its
// partner, the others are capped in the plane.
void partition_star(Poly& centre, int centre_side, std::vector<Poly>& neighbours, const std::vector<int>& partners,
                    const std::vector<PolygonWithHoles2>& partners_here, int slab, int centre_index,
                    std::vector<Tile>& tiles, int& correspondences) {
  std::vector<PolygonWithHoles2> shapes;
  Eigen::AlignedBox2d box = centre.box;
  for (int q : partners) {
    shapes.push_back(partners_here[q]);
    box.extend(box_of(partners_here[q].outer));
  }
  const Point2 pad = Point2::Constant(1.0 + 0.1 * box.diagonal().norm());
  box = Eigen::AlignedBox2d(box.min() - pad, box.max() + pad);
  const std::vector<Ring2> cells = partition_cells(shapes, box, centre.outer.pts);
  SideUse& use = centre.side[centre_side];
  use = {SideUse::pieces, {}, {}, -1};
  for (size_t k = 0; k < partners.size(); ++k) {
    std::vector<Ring2> parts = detail::clip_ring_to_convex(centre.outer.pts, cells[k]);
    size_t big = 0;
    for (size_t q = 1; q < parts.size(); ++q)
      if (std::abs(signed_area(parts[q])) > std::abs(signed_area(parts[big]))) big = q;
    Poly& partner = neighbours[partners[k]];
    if (parts.empty()) {
      partner.side[1 - centre_side] = {};
      continue;
    }
    for (size_t q = 0; q < parts.size(); ++q) {
      Piece piece;
      piece.pts = std::move(parts[q]);
      piece.partner = q == big ? partners[k] : -1;
      if (q == big) {
        const RingRef here{centre_index, -2 - static_cast<int>(use.parts.size())}, there{partners[k], -1};
        tiles.push_back(centre_side == 1 ? Tile{slab, here, there} : Tile{slab, there, here});
        ++correspondences;
      }
      use.parts.push_back(std::move(piece));
    }
    partner.side[1 - centre_side] = {SideUse::rings, std::vector<char>(partner.holes.size(), 0), {}, centre_index};
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Step 0: input. Sections cleaned (and simplified) into the loft's plane data.
// ---------------------------------------------------------------------------------------------------------------

void validate_options(size_t sections, const BranchingLoftOptions& options) {
  if (sections < 2) throw InputError("loft_branching: " + std::to_string(sections) + " sections; expected at least 2");
  if (!(options.min_overlap_fraction >= 0.0 && options.min_overlap_fraction < 1.0))
    throw InputError("loft_branching: min_overlap_fraction = " + std::to_string(options.min_overlap_fraction) +
                     "; expected a value in [0, 1)");
  if (!(options.max_detached_fraction >= 0.0) || !std::isfinite(options.max_detached_fraction))
    throw InputError("loft_branching: max_detached_fraction = " + std::to_string(options.max_detached_fraction) +
                     "; expected a finite value >= 0");
  if (!(options.simplify_tolerance_mm >= 0.0) || !std::isfinite(options.simplify_tolerance_mm))
    throw InputError("loft_branching: simplify_tolerance_mm = " + std::to_string(options.simplify_tolerance_mm) +
                     " mm; expected a finite value >= 0");
}

// Simplifies the polygon's rings, kept only when the simplified rings are still simple and apart: a chord across
// a narrow neck could touch the contour's other side (the overlap booleans then see no polygon at all).
void simplify_polygon(Poly& p, double tolerance, BranchingLoftDiagnostics& diag) {
  detail::CleanRing outer = p.outer;
  std::vector<detail::CleanRing> holes = p.holes;
  simplify_ring(outer, tolerance);
  for (detail::CleanRing& h : holes) simplify_ring(h, tolerance);
  std::vector<const Ring2*> rings{&outer.pts};
  for (const detail::CleanRing& h : holes) rings.push_back(&h.pts);
  if (rings_are_simple(rings)) {
    p.outer = std::move(outer);
    p.holes = std::move(holes);
  } else {
    ++diag.unsimplified_polygons;
  }
}

Poly read_polygon(const PolygonWithHoles2& sh, const std::string& ctx, const BranchingLoftOptions& options,
                  BranchingLoftDiagnostics& diag) {
  if (!sh.hole_labels.empty() && sh.hole_labels.size() != sh.holes.size())
    throw InputError(ctx + ": " + std::to_string(sh.hole_labels.size()) + " hole label arrays for " +
                     std::to_string(sh.holes.size()) + " holes; expected one per hole or none");
  Poly p;
  p.outer = detail::clean_ring(sh.outer, sh.outer_labels, true, ctx + " outer contour");
  for (size_t h = 0; h < sh.holes.size(); ++h)
    p.holes.push_back(detail::clean_ring(sh.holes[h], sh.hole_labels.empty() ? std::vector<int>{} : sh.hole_labels[h],
                                         false, ctx + " hole " + std::to_string(h)));
  if (options.simplify_tolerance_mm > 0) simplify_polygon(p, options.simplify_tolerance_mm, diag);
  p.shape.outer = p.outer.pts;
  for (const auto& h : p.holes) p.shape.holes.push_back(h.pts);
  p.area = area(p.shape);
  if (!(p.area > 0)) throw InputError(ctx + ": holes cover the outer contour; expected a positive area");
  p.centroid = vtrecon::centroid(p.shape);
  p.box = box_of(p.outer.pts);
  return p;
}

// Every plane of the loft, the area-weighted centroid of each, and the direction of the sequence.
struct Stack {
  std::vector<PlaneData> planes;
  std::vector<Eigen::Vector3d> centroids;
  int dir = 1;
};

// Section i: its polygons, the plane's coincidence tolerance (relative to its coordinates) and its centroid.
PlaneData read_section(const Section& s, int i, const BranchingLoftOptions& options, BranchingLoftDiagnostics& diag,
                       Eigen::Vector3d& centroid) {
  PlaneData pd;
  pd.plane = s.plane;
  double scale = 1.0, total = 0.0;
  Point2 c = Point2::Zero();
  for (size_t k = 0; k < s.polygons.size(); ++k) {
    const std::string ctx = "section " + std::to_string(i) + " polygon " + std::to_string(k);
    Poly p = read_polygon(s.polygons[k].shape, ctx, options, diag);
    scale = std::max(scale, p.box.max().cwiseAbs().maxCoeff());
    scale = std::max(scale, p.box.min().cwiseAbs().maxCoeff());
    c += p.area * p.centroid;
    total += p.area;
    pd.polys.push_back(std::move(p));
  }
  if (pd.polys.empty())
    throw InputError("section " + std::to_string(i) + ": no polygon; expected at least one per section");
  pd.eps = 1e-7 * scale;
  centroid = s.plane.to_3d(c / total);
  diag.polygons += static_cast<int>(pd.polys.size());
  return pd;
}

Stack read_sections(std::span<const Section> sections, const BranchingLoftOptions& options,
                    BranchingLoftDiagnostics& diag) {
  const int S = static_cast<int>(sections.size());
  Stack st;
  st.planes.resize(S);
  st.centroids.resize(S);
  std::vector<Plane> plane_list(S);
  for (int i = 0; i < S; ++i) {
    plane_list[i] = sections[i].plane;
    st.planes[i] = read_section(sections[i], i, options, diag, st.centroids[i]);
  }
  st.dir = detail::sequence_direction(st.centroids, plane_list);
  return st;
}

// ---------------------------------------------------------------------------------------------------------------
// Step 1: correspondences, slab by slab, and the partitions of the stars' centres.
// ---------------------------------------------------------------------------------------------------------------

struct Link {
  int a, b;
  double overlap;
};

// Overlapping polygon pairs of a slab (b projected into plane a), largest overlap first.
std::vector<Link> overlap_links(const PlaneData& PA, const std::vector<PolygonWithHoles2>& b_in_a,
                                double min_overlap_fraction) {
  std::vector<Link> links;
  for (int a = 0; a < static_cast<int>(PA.polys.size()); ++a) {
    for (int b = 0; b < static_cast<int>(b_in_a.size()); ++b) {
      if (!PA.polys[a].box.intersects(box_of(b_in_a[b].outer))) continue;
      const double ov = overlap_estimate(PA.polys[a].shape, PA.polys[a].area, b_in_a[b]);
      if (ov > min_overlap_fraction * std::min(PA.polys[a].area, area(b_in_a[b])) && ov > 0) links.push_back({a, b, ov});
    }
  }
  std::sort(links.begin(), links.end(), [](const Link& x, const Link& y) { return x.overlap > y.overlap; });
  return links;
}

// The links kept as a forest of stars (one-to-one, one-to-many, many-to-one): each star is tiled by partitioning
// its centre. A polygon already partitioned towards the previous section may not be partitioned again.
struct StarForest {
  std::vector<std::vector<int>> adj_a, adj_b;  // partners of each polygon of plane s / plane s + 1
};

StarForest star_forest(const std::vector<Link>& links, const PlaneData& PA, int nb, int s,
                       BranchingLoftDiagnostics& diag) {
  StarForest f{std::vector<std::vector<int>>(PA.polys.size()), std::vector<std::vector<int>>(nb)};
  for (const Link& l : links) {
    const int da = static_cast<int>(f.adj_a[l.a].size()), db = static_cast<int>(f.adj_b[l.b].size());
    bool ok;
    if (da == 0 && db == 0) {
      ok = true;
    } else if (da > 0 && db > 0) {
      ok = false;
    } else if (da > 0) {  // a would gain a second partner: a must be a centre (its partners have only a)
      ok = f.adj_b[f.adj_a[l.a][0]].size() == 1 && PA.polys[l.a].side[0].kind != SideUse::pieces;
    } else {  // b gains a second partner
      ok = f.adj_a[f.adj_b[l.b][0]].size() == 1;
    }
    if (!ok) {
      ++diag.dropped_links;
      diag.events.push_back("sections " + std::to_string(s) + "-" + std::to_string(s + 1) + ": overlap of polygon " +
                            std::to_string(l.a) + " with polygon " + std::to_string(l.b) +
                            " not tiled (many-to-many junction)");
      continue;
    }
    f.adj_a[l.a].push_back(l.b);
    f.adj_b[l.b].push_back(l.a);
  }
  return f;
}

// Holes of a one-to-one pair matched by overlap (largest first, each hole at most once); unmatched holes are
// capped in their plane later.
void match_holes(Poly& pa, Poly& pb, int a, int b, const PolygonWithHoles2& b_here, int s, double frac,
                 std::vector<Tile>& tiles) {
  struct HoleLink {
    int ha, hb;
    double ov;
  };
  std::vector<HoleLink> hl;
  for (size_t ha = 0; ha < pa.holes.size(); ++ha) {
    PolygonWithHoles2 qa;
    qa.outer = pa.holes[ha].pts;
    const double aa = std::abs(signed_area(qa.outer));
    for (size_t hb = 0; hb < pb.holes.size(); ++hb) {
      PolygonWithHoles2 qb;
      qb.outer = b_here.holes[hb];
      const double ov = overlap_estimate(qa, aa, qb);
      if (ov > 0 && ov > frac * std::min(aa, std::abs(signed_area(qb.outer))))
        hl.push_back({static_cast<int>(ha), static_cast<int>(hb), ov});
    }
  }
  std::sort(hl.begin(), hl.end(), [](const HoleLink& x, const HoleLink& y) { return x.ov > y.ov; });
  for (const HoleLink& h : hl) {
    if (pa.side[1].kept_holes[h.ha] || pb.side[0].kept_holes[h.hb]) continue;
    pa.side[1].kept_holes[h.ha] = 1;
    pb.side[0].kept_holes[h.hb] = 1;
    tiles.push_back({s, {a, h.ha}, {b, h.hb}});
  }
}

// One-to-one: outer to outer, then the holes.
void pair_one_to_one(PlaneData& PA, PlaneData& PB, int a, int b, const PolygonWithHoles2& b_here, int s, double frac,
                     std::vector<Tile>& tiles, BranchingLoftDiagnostics& diag) {
  Poly& pa = PA.polys[a];
  Poly& pb = PB.polys[b];
  pa.side[1] = {SideUse::rings, std::vector<char>(pa.holes.size(), 0), {}, b};
  pb.side[0] = {SideUse::rings, std::vector<char>(pb.holes.size(), 0), {}, a};
  tiles.push_back({s, {a, -1}, {b, -1}});
  ++diag.correspondences;
  match_holes(pa, pb, a, b, b_here, s, frac, tiles);
}

// Correspondences of slab s (plane s to plane s + 1): one-to-one pairs and partitioned stars, as tiling jobs.
void correspond_slab(int s, PlaneData& PA, PlaneData& PB, const BranchingLoftOptions& options,
                     std::vector<Tile>& tiles, BranchingLoftDiagnostics& diag) {
  const int na = static_cast<int>(PA.polys.size()), nb = static_cast<int>(PB.polys.size());
  std::vector<PolygonWithHoles2> b_in_a(nb), a_in_b(na);
  for (int b = 0; b < nb; ++b) b_in_a[b] = project(PB.polys[b], PB.plane, PA.plane);
  for (int a = 0; a < na; ++a) a_in_b[a] = project(PA.polys[a], PA.plane, PB.plane);
  const StarForest f = star_forest(overlap_links(PA, b_in_a, options.min_overlap_fraction), PA, nb, s, diag);
  for (int a = 0; a < na; ++a) {
    if (f.adj_a[a].empty()) continue;
    if (f.adj_a[a].size() == 1 && f.adj_b[f.adj_a[a][0]].size() == 1) {
      const int b = f.adj_a[a][0];
      pair_one_to_one(PA, PB, a, b, b_in_a[b], s, options.min_overlap_fraction, tiles, diag);
      continue;
    }
    if (f.adj_a[a].size() >= 2) {
      partition_star(PA.polys[a], 1, PB.polys, f.adj_a[a], b_in_a, s, a, tiles, diag.correspondences);
      ++diag.splits;
      diag.events.push_back("section " + std::to_string(s) + ": polygon " + std::to_string(a) + " splits into " +
                            std::to_string(f.adj_a[a].size()));
    }
  }
  for (int b = 0; b < nb; ++b) {
    if (f.adj_b[b].size() < 2) continue;
    partition_star(PB.polys[b], 0, PA.polys, f.adj_b[b], a_in_b, s, b, tiles, diag.correspondences);
    ++diag.merges;
    diag.events.push_back("section " + std::to_string(s + 1) + ": polygon " + std::to_string(b) + " merges " +
                          std::to_string(f.adj_b[b].size()) + " polygons");
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Step 2: pockets connected to neither end section (a region enclosed in some planes that never joins the tract,
// e.g. a slit between two articulators wide enough to hold air): not part of the cavity, left out.
// ---------------------------------------------------------------------------------------------------------------

// Connected components of the polygons of all planes through the tiles (union-find with path halving).
struct Components {
  std::vector<int> offset;  // index of plane i's first polygon
  std::vector<int> parent;
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
};

// Area of the region a ring reference stands for: a partition part, or the polygon.
double region_area(const std::vector<PlaneData>& planes, int plane, int side, const RingRef& ref) {
  const Poly& p = planes[plane].polys[ref.poly];
  return ref.which <= -2 ? std::abs(signed_area(p.side[side].parts[-2 - ref.which].pts)) : p.area;
}

struct PocketCensus {
  Components comp;
  std::vector<char> anchored, tiled;  // per root: joins an end section; has a tile
  std::vector<double> volume;         // per root: each tiled pair of outer regions as a prism of their mean area
  double anchored_volume = 0.0;
};

PocketCensus pocket_census(const Stack& st, const std::vector<Tile>& tiles) {
  const int S = static_cast<int>(st.planes.size());
  PocketCensus c;
  Components& comp = c.comp;
  comp.offset.assign(S + 1, 0);
  for (int i = 0; i < S; ++i) comp.offset[i + 1] = comp.offset[i] + static_cast<int>(st.planes[i].polys.size());
  const int n = comp.offset[S];
  comp.parent.resize(n);
  for (int k = 0; k < n; ++k) comp.parent[k] = k;
  for (const Tile& t : tiles)
    comp.parent[comp.find(comp.offset[t.slab] + t.a.poly)] = comp.find(comp.offset[t.slab + 1] + t.b.poly);
  c.anchored.assign(n, 0);
  for (int k = comp.offset[0]; k < comp.offset[1]; ++k) c.anchored[comp.find(k)] = 1;
  for (int k = comp.offset[S - 1]; k < comp.offset[S]; ++k) c.anchored[comp.find(k)] = 1;
  c.tiled.assign(n, 0);
  for (const Tile& t : tiles) c.tiled[comp.find(comp.offset[t.slab] + t.a.poly)] = 1;
  c.volume.assign(n, 0.0);
  for (const Tile& t : tiles) {
    if (t.a.which >= 0) continue;  // hole to hole: inside the outer regions' prism
    const int root = comp.find(comp.offset[t.slab] + t.a.poly);
    const double v = 0.5 * (region_area(st.planes, t.slab, 1, t.a) + region_area(st.planes, t.slab + 1, 0, t.b)) *
                     (st.centroids[t.slab + 1] - st.centroids[t.slab]).norm();
    c.volume[root] += v;
    if (c.anchored[root]) c.anchored_volume += v;
  }
  return c;
}

void leave_out_pockets(Stack& st, std::vector<Tile>& tiles, const BranchingLoftOptions& options,
                       BranchingLoftDiagnostics& diag) {
  const int S = static_cast<int>(st.planes.size());
  PocketCensus c = pocket_census(st, tiles);
  const int n = c.comp.offset[S];
  std::vector<std::pair<int, int>> range(n, {S, -1});  // sections spanned by each pocket
  std::vector<int> count(n, 0);
  for (int i = 0; i < S; ++i)
    for (int k = 0; k < static_cast<int>(st.planes[i].polys.size()); ++k) {
      const int root = c.comp.find(c.comp.offset[i] + k);
      if (c.anchored[root] || !c.tiled[root]) continue;
      ++count[root];
      range[root].first = std::min(range[root].first, i);
      range[root].second = std::max(range[root].second, i);
      // A large pocket is more likely a connection the correspondence missed than air outside the tract: kept.
      if (c.volume[root] > options.max_detached_fraction * c.anchored_volume) continue;
      Poly& p = st.planes[i].polys[k];
      p.detached = true;
      p.side[0] = p.side[1] = {};
      ++diag.detached_polygons;
    }
  for (int root = 0; root < n; ++root)
    if (count[root] > 0) {
      const bool kept = c.volume[root] > options.max_detached_fraction * c.anchored_volume;
      char share[32];
      std::snprintf(share, sizeof share, "%.2f", 100.0 * c.volume[root] / std::max(c.anchored_volume, 1e-300));
      diag.events.push_back("sections " + std::to_string(range[root].first) + "-" +
                            std::to_string(range[root].second) + ": a pocket of " + std::to_string(count[root]) +
                            " polygons (" + share + "% of the tract's volume) joins neither the first nor the last "
                            "section; " + (kept ? "kept as a separate component (larger than max_detached_fraction)"
                                                : "left out"));
    }
  const size_t before = tiles.size();
  std::erase_if(tiles, [&](const Tile& t) { return st.planes[t.slab].polys[t.a.poly].detached; });
  diag.correspondences -= static_cast<int>(before - tiles.size());
}

// ---------------------------------------------------------------------------------------------------------------
// Step 3: vertices. Partition cuts add vertices on outer contours (shared by both slabs) and inside.
// ---------------------------------------------------------------------------------------------------------------

// Points of the polygon's parts lying on edges of its outer contour (not at its vertices), per edge, in order
// along the edge.
std::vector<std::vector<std::pair<double, Point2>>> cut_points_on_outer(const Poly& p, double eps) {
  const int n = static_cast<int>(p.outer.pts.size());
  std::vector<std::vector<std::pair<double, Point2>>> on_edge(n);
  for (int side = 0; side < 2; ++side)
    for (const Piece& piece : p.side[side].parts)
      for (const Point2& q : piece.pts) {
        bool at_vertex = false;
        for (const Point2& v : p.outer.pts)
          if ((v - q).norm() <= eps) at_vertex = true;
        if (at_vertex) continue;
        for (int e = 0; e < n; ++e) {
          double f;
          if (seg_distance(q, p.outer.pts[e], p.outer.pts[(e + 1) % n], &f) <= eps) {
            bool dup = false;
            for (const auto& [g, r] : on_edge[e])
              if ((r - q).norm() <= eps) dup = true;
            if (!dup) on_edge[e].push_back({f, q});
            break;
          }
        }
      }
  for (auto& points : on_edge)
    std::sort(points.begin(), points.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  return on_edge;
}

// Numbers the polygon's outer contour (with the cut points on it) and its holes in the plane's vertex list.
void number_contours(Poly& p, std::vector<Point2>& verts, double eps) {
  const int n = static_cast<int>(p.outer.pts.size());
  const auto on_edge = cut_points_on_outer(p, eps);
  std::vector<Point2> ring_pts;
  p.outer_ids = {};
  for (int e = 0; e < n; ++e) {
    ring_pts.push_back(p.outer.pts[e]);
    p.outer_ids.labels.push_back(p.outer.labels[e]);
    for (const auto& [f, q] : on_edge[e]) {
      ring_pts.push_back(q);
      p.outer_ids.labels.push_back(p.outer.labels[e]);
    }
  }
  const int base = static_cast<int>(verts.size());
  for (size_t k = 0; k < ring_pts.size(); ++k) {
    p.outer_ids.ids.push_back(base + static_cast<int>(k));
    verts.push_back(ring_pts[k]);
  }
  p.hole_ids.clear();
  for (const auto& h : p.holes) {
    IdRing r;
    for (size_t k = 0; k < h.pts.size(); ++k) {
      r.ids.push_back(static_cast<int>(verts.size()));
      verts.push_back(h.pts[k]);
    }
    r.labels = h.labels;
    p.hole_ids.push_back(std::move(r));
  }
}

// A part's vertices as ids: contour vertices by position (pos: index on the outer contour), cut vertices inside
// the polygon as -1 - (index in `interior`), shared by the parts on both sides of a cut.
struct PieceIds {
  std::vector<int> ids, pos;  // pos -1: not on the outer contour
};

PieceIds piece_vertex_ids(const Piece& piece, const Poly& p, const std::vector<Point2>& verts, double eps,
                          std::vector<Point2>& interior) {
  const int m = static_cast<int>(p.outer_ids.ids.size());
  PieceIds out;
  for (const Point2& q : piece.pts) {
    int k = -1;
    for (int t = 0; t < m && k < 0; ++t)
      if ((verts[p.outer_ids.ids[t]] - q).norm() <= eps) k = t;
    int id;
    if (k >= 0) {
      id = p.outer_ids.ids[k];
    } else {
      int found = -1;
      for (size_t t = 0; t < interior.size(); ++t)
        if ((interior[t] - q).norm() <= eps) found = static_cast<int>(t);
      if (found < 0) {
        found = static_cast<int>(interior.size());
        interior.push_back(q);
      }
      id = -1 - found;  // resolved after all contours of this plane have their ids
    }
    if (!out.ids.empty() && out.ids.back() == id) continue;
    out.ids.push_back(id);
    out.pos.push_back(k);
  }
  while (out.ids.size() > 1 && out.ids.back() == out.ids.front()) out.ids.pop_back(), out.pos.pop_back();
  return out;
}

// The part's ring with contour vertices along its edges filled in (a part edge along the contour may span several
// contour edges) and edge labels: the contour's where the part follows it, kCutEdge across the polygon.
IdRing piece_ring(const PieceIds& pi, const Poly& p, const std::vector<Point2>& verts, double eps) {
  const std::vector<int>& ids = pi.ids;
  const std::vector<int>& pos = pi.pos;
  const int m = static_cast<int>(p.outer_ids.ids.size());
  IdRing r;
  const int pn = static_cast<int>(ids.size());
  for (int k = 0; k < pn; ++k) {
    const int k1 = (k + 1) % pn;
    r.ids.push_back(ids[k]);
    if (pos[k] >= 0 && pos[k1] >= 0) {
      // Walk forward along the contour; the part follows it when every vertex in between lies on the part's edge.
      const Point2 A = verts[ids[k]], B = verts[ids[k1]];
      std::vector<int> between;
      bool follows = true;
      for (int t = (pos[k] + 1) % m; t != pos[k1]; t = (t + 1) % m) {
        if (seg_distance(verts[p.outer_ids.ids[t]], A, B) > eps || static_cast<int>(between.size()) > m) {
          follows = false;
          break;
        }
        between.push_back(t);
      }
      if (follows) {
        int prev = pos[k];
        for (int t : between) {
          r.labels.push_back(p.outer_ids.labels[prev]);
          r.ids.push_back(p.outer_ids.ids[t]);
          prev = t;
        }
        r.labels.push_back(p.outer_ids.labels[prev]);
        continue;
      }
    }
    r.labels.push_back(kCutEdge);
  }
  return r;
}

// Numbers every contour and part of a plane; cut vertices inside polygons come after all contour vertices.
void number_plane(PlaneData& pd) {
  std::vector<Point2> interior;
  for (Poly& p : pd.polys) {
    number_contours(p, pd.verts, pd.eps);
    for (int side = 0; side < 2; ++side)
      for (Piece& piece : p.side[side].parts)
        piece.ring = piece_ring(piece_vertex_ids(piece, p, pd.verts, pd.eps, interior), p, pd.verts, pd.eps);
  }
  const int interior_base = static_cast<int>(pd.verts.size());
  pd.verts.insert(pd.verts.end(), interior.begin(), interior.end());
  for (Poly& p : pd.polys)
    for (int side = 0; side < 2; ++side)
      for (Piece& piece : p.side[side].parts)
        for (int& id : piece.ring.ids)
          if (id < 0) id = interior_base + (-1 - id);
}

// The planes' vertices in 3D, plane after plane (sets each plane's base).
void place_vertices(std::vector<PlaneData>& planes, TriMesh& mesh) {
  int nv = 0;
  for (PlaneData& pd : planes) pd.base = nv, nv += static_cast<int>(pd.verts.size());
  mesh.V.resize(nv, 3);
  for (const PlaneData& pd : planes)
    for (size_t k = 0; k < pd.verts.size(); ++k) mesh.V.row(pd.base + k) = pd.plane.to_3d(pd.verts[k]).transpose();
}

// ---------------------------------------------------------------------------------------------------------------
// Step 4: tiling. A band of triangles for each tile.
// ---------------------------------------------------------------------------------------------------------------

struct Faces {
  std::vector<std::array<int, 3>> F;
  std::vector<int> L;  // surface label per face
};

const IdRing& ring_of(const std::vector<PlaneData>& planes, int plane, int side, const RingRef& ref) {
  const Poly& p = planes[plane].polys[ref.poly];
  if (ref.which == -1) return p.outer_ids;
  if (ref.which >= 0) return p.hole_ids[ref.which];
  return p.side[side].parts[-2 - ref.which].ring;
}

IdRing global_ids(const PlaneData& pd, IdRing r) {
  for (int& id : r.ids) id += pd.base;
  return r;
}

void tile_slabs(const std::vector<Tile>& tiles, const std::vector<PlaneData>& planes, const MatrixX3d& V, int dir,
                Faces& out) {
  for (const Tile& t : tiles) {
    const IdRing ra = global_ids(planes[t.slab], ring_of(planes, t.slab, 1, t.a));
    const IdRing rb = global_ids(planes[t.slab + 1], ring_of(planes, t.slab + 1, 0, t.b));
    tile_rings(ra, rb, V, dir, out.F, out.L);
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Step 5: caps. Where the slabs below and above a plane use different regions of a polygon, the difference is a
// face in the plane.
// ---------------------------------------------------------------------------------------------------------------

// A cap of plane `plane` (data pd) bounded by `rings`; `toward_next` says which way its outward normal points
// along the sequence.
struct CapPlane {
  const PlaneData& pd;
  int index;  // section index
  int label;  // inlet, outlet or cap
  int dir;    // sequence direction
};

void cap_rings(const CapPlane& cp, const std::vector<const IdRing*>& rings, bool toward_next, const std::string& what,
               Faces& out) {
  std::vector<Ring2> pts;
  std::vector<int> ids;
  for (const IdRing* r : rings) {
    Ring2 q;
    for (int id : r->ids) q.push_back(cp.pd.verts[id]), ids.push_back(id + cp.pd.base);
    pts.push_back(std::move(q));
  }
  const auto tris = detail::triangulate_rings(pts, "section " + std::to_string(cp.index) + " " + what);
  // CCW in plane coordinates = normal +n; +n points along the sequence when dir > 0.
  const bool flip = toward_next ? cp.dir < 0 : cp.dir > 0;
  for (auto t : tris) {
    std::array<int, 3> f{ids[t[0]], ids[t[1]], ids[t[2]]};
    if (flip) std::swap(f[1], f[2]);
    out.F.push_back(f);
    out.L.push_back(cp.label);
  }
}

// A polygon used on one side only: cap what that side uses; the solid lies on that side. A branch end or start
// unless the plane is the first or last.
void cap_open_sides(const CapPlane& cp, int S, const Poly& p, const std::string& what, Faces& out,
                    BranchingLoftDiagnostics& diag) {
  const int i = cp.index;
  for (int side = 0; side < 2; ++side) {
    const SideUse& X = p.side[side];
    const SideUse& Y = p.side[1 - side];
    if (Y.kind != SideUse::none) continue;
    const bool toward_next = side == 0;
    if (X.kind == SideUse::rings) {
      std::vector<const IdRing*> rings{&p.outer_ids};
      for (size_t h = 0; h < p.holes.size(); ++h)
        if (X.kept_holes[h]) rings.push_back(&p.hole_ids[h]);
      cap_rings(cp, rings, toward_next, what, out);
    } else {
      for (const Piece& piece : X.parts)
        if (piece.partner >= 0) cap_rings(cp, {&piece.ring}, toward_next, what + " part", out);
    }
    if (i > 0 && i < S - 1) {
      if (side == 0) ++diag.branch_ends;
      else ++diag.branch_starts;
      diag.events.push_back("section " + std::to_string(i) + ": " + what +
                            (side == 0 ? " ends (capped)" : " starts (capped)"));
    }
  }
}

// A polygon used on both sides: holes kept on one side only, and parts without partner.
void cap_transitions(const CapPlane& cp, const Poly& p, const std::string& what, Faces& out,
                     BranchingLoftDiagnostics& diag) {
  const SideUse& D = p.side[0];
  const SideUse& U = p.side[1];
  for (size_t h = 0; h < p.holes.size(); ++h) {
    const bool below = D.kind == SideUse::rings && D.kept_holes[h];
    const bool above = U.kind == SideUse::rings && U.kept_holes[h];
    if (below == above) continue;
    // Kept below only: the solid above fills it, so the face looks towards the previous section.
    cap_rings(cp, {&p.hole_ids[h]}, !below, what + " hole " + std::to_string(h), out);
    ++diag.holes_capped;
  }
  for (int side = 0; side < 2; ++side)
    for (const Piece& piece : p.side[side].parts)
      if (piece.partner < 0) cap_rings(cp, {&piece.ring}, side == 1, what + " unpaired part", out);
}

void cap_planes(const std::vector<PlaneData>& planes, int dir, Faces& out, BranchingLoftDiagnostics& diag) {
  const int S = static_cast<int>(planes.size());
  for (int i = 0; i < S; ++i) {
    const PlaneData& pd = planes[i];
    const int label = i == 0 ? surface_label::inlet : (i == S - 1 ? surface_label::outlet : surface_label::cap);
    const CapPlane cp{pd, i, label, dir};
    for (size_t k = 0; k < pd.polys.size(); ++k) {
      const Poly& p = pd.polys[k];
      const bool down = p.side[0].kind != SideUse::none, up = p.side[1].kind != SideUse::none;
      const std::string what = "polygon " + std::to_string(k);
      if (!down && !up) {
        if (p.detached) continue;
        ++diag.isolated_polygons;
        diag.events.push_back("section " + std::to_string(i) + ": " + what + " overlaps nothing; left out");
        continue;
      }
      cap_open_sides(cp, S, p, what, out, diag);
      if (down && up) cap_transitions(cp, p, what, out, diag);
    }
  }
}

void set_faces(TriMesh& mesh, const Faces& faces) {
  mesh.F.resize(static_cast<Eigen::Index>(faces.F.size()), 3);
  mesh.labels.resize(static_cast<Eigen::Index>(faces.F.size()));
  for (size_t f = 0; f < faces.F.size(); ++f) {
    mesh.F.row(f) << faces.F[f][0], faces.F[f][1], faces.F[f][2];
    mesh.labels[f] = faces.L[f];
  }
}

}  // namespace

BranchingLoftResult loft_branching(std::span<const Section> sections, const BranchingLoftOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  BranchingLoftResult result;
  BranchingLoftDiagnostics& diag = result.diagnostics;
  validate_options(sections.size(), options);
  const int S = static_cast<int>(sections.size());
  diag.sections = S;
  Stack st = read_sections(sections, options, diag);

  std::vector<Tile> tiles;
  for (int s = 0; s + 1 < S; ++s) correspond_slab(s, st.planes[s], st.planes[s + 1], options, tiles, diag);
  if (!options.keep_detached) leave_out_pockets(st, tiles, options, diag);

  for (PlaneData& pd : st.planes) number_plane(pd);
  TriMesh& mesh = result.mesh;
  mesh.name = "cavity_branching";
  place_vertices(st.planes, mesh);

  Faces faces;
  tile_slabs(tiles, st.planes, mesh.V, st.dir, faces);
  cap_planes(st.planes, st.dir, faces, diag);
  set_faces(mesh, faces);
  detail::compact_mesh(mesh);
  if (options.certify) result.check = certify_surface(mesh, "branching loft");
  diag.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return result;
}

nlohmann::json to_json(const BranchingLoftDiagnostics& d) {
  return {{"sections", d.sections},
          {"polygons", d.polygons},
          {"correspondences", d.correspondences},
          {"splits", d.splits},
          {"merges", d.merges},
          {"branch_ends", d.branch_ends},
          {"branch_starts", d.branch_starts},
          {"holes_capped", d.holes_capped},
          {"dropped_links", d.dropped_links},
          {"isolated_polygons", d.isolated_polygons},
          {"detached_polygons", d.detached_polygons},
          {"unsimplified_polygons", d.unsimplified_polygons},
          {"events", d.events},
          {"seconds", d.seconds}};
}

}  // namespace vtrecon
