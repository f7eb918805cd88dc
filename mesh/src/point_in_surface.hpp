#pragma once
// Exact point-in-closed-surface test for Mesh_3's implicit domain, which asks it millions of times (bisection of
// every boundary point, projections during sliver perturbation). Private to tetrahedralize.cpp (CGAL types).
//
// Ray parity along one axis, with the triangles binned in a 2D grid perpendicular to it: a query only tests the
// triangles whose projection overlaps its cell — a handful — instead of traversing an AABB tree along the whole
// ray (CGAL's Side_of_triangle_mesh: ~30x slower here, and ~2/3 of the meshing time). Every decision is an exact
// (filtered) orientation predicate; when the ray passes exactly through an edge or a vertex of the projection, the
// parity is ambiguous and the query is answered by the fallback (CGAL's test, which re-casts random rays).
#include <CGAL/Bbox_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

namespace vtrecon::detail {

template <class K>
class PointInSurface {
 public:
  using Point = typename K::Point_3;
  using Point2 = typename K::Point_2;

  // triangles: the closed surface's faces as point triples; axis: the ray direction (0, 1, 2), best the surface's
  // thinnest extent; fallback answers ambiguous queries (true = inside or on the surface).
  PointInSurface(const std::vector<std::array<Point, 3>>& triangles, int axis, std::function<bool(const Point&)> fallback)
        : ax_((axis + 1) % 3), ay_((axis + 2) % 3), fallback_(std::move(fallback)) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (const auto& t : triangles)
      for (const Point& p : t) {
        lo[0] = std::min(lo[0], p[ax_]), hi[0] = std::max(hi[0], p[ax_]);
        lo[1] = std::min(lo[1], p[ay_]), hi[1] = std::max(hi[1], p[ay_]);
      }
    x0_ = lo[0], y0_ = lo[1];
    // About eight cells per triangle over the projected box: a few triangles per cell on a tract-like surface.
    const double w = std::max(hi[0] - lo[0], 1e-9), h = std::max(hi[1] - lo[1], 1e-9);
    const double cells = std::max(16.0, 8.0 * static_cast<double>(triangles.size()));
    cell_ = std::sqrt(w * h / cells);
    nx_ = std::max(1, static_cast<int>(std::ceil(w / cell_)) + 1);
    ny_ = std::max(1, static_cast<int>(std::ceil(h / cell_)) + 1);
    std::vector<int> count(static_cast<size_t>(nx_) * ny_ + 1, 0);
    auto range = [&](const std::array<Point, 3>& t, int& i0, int& i1, int& j0, int& j1) {
      double a = 1e300, b = -1e300, c = 1e300, d = -1e300;
      for (const Point& p : t) a = std::min(a, p[ax_]), b = std::max(b, p[ax_]), c = std::min(c, p[ay_]), d = std::max(d, p[ay_]);
      i0 = cx(a), i1 = cx(b), j0 = cy(c), j1 = cy(d);
    };
    tri_.reserve(triangles.size());
    for (const auto& t : triangles) {
      Tri q{{project(t[0]), project(t[1]), project(t[2])}, {1e300, 1e300}, {-1e300, -1e300}, t, CGAL::ZERO};
      for (const Point2& v : q.p)
        for (int k = 0; k < 2; ++k) q.lo[k] = std::min(q.lo[k], v[k]), q.hi[k] = std::max(q.hi[k], v[k]);
      q.up = CGAL::orientation(q.p[0], q.p[1], q.p[2]);
      tri_.push_back(q);  // triangles seen edge-on (up == ZERO) are never crossed transversally: skipped below
    }
    for (const Tri& q : tri_) {
      if (q.up == CGAL::ZERO) continue;
      int i0, i1, j0, j1;
      range(q.t, i0, i1, j0, j1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) ++count[static_cast<size_t>(j) * nx_ + i + 1];
    }
    for (size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
    start_ = count;
    items_.resize(static_cast<size_t>(count.back()));
    for (int f = 0; f < static_cast<int>(tri_.size()); ++f) {
      if (tri_[f].up == CGAL::ZERO) continue;
      int i0, i1, j0, j1;
      range(tri_[f].t, i0, i1, j0, j1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) items_[static_cast<size_t>(count[static_cast<size_t>(j) * nx_ + i]++)] = f;
    }
  }

  // True when q is inside the surface or on it.
  bool operator()(const Point& q) const {
    const double x = q[ax_], y = q[ay_];
    if (x < x0_ || y < y0_ || x > x0_ + nx_ * cell_ || y > y0_ + ny_ * cell_) return false;
    const size_t c = static_cast<size_t>(cy(y)) * nx_ + cx(x);
    const Point2 p = project(q);
    int crossings = 0;
    for (int k = start_[c]; k < start_[c + 1]; ++k) {
      const Tri& t = tri_[static_cast<size_t>(items_[static_cast<size_t>(k)])];
      if (x < t.lo[0] || x > t.hi[0] || y < t.lo[1] || y > t.hi[1]) continue;  // cheap reject, exact below
      const CGAL::Orientation o0 = CGAL::orientation(t.p[0], t.p[1], p);
      const CGAL::Orientation o1 = CGAL::orientation(t.p[1], t.p[2], p);
      const CGAL::Orientation o2 = CGAL::orientation(t.p[2], t.p[0], p);
      const bool outside = o0 == -t.up || o1 == -t.up || o2 == -t.up;
      if (outside) continue;
      if (o0 == CGAL::ZERO || o1 == CGAL::ZERO || o2 == CGAL::ZERO) return fallback_(q);  // through an edge/vertex
      // Inside the projection: the triangle is crossed when q lies below it (rays run towards +axis). Seen from
      // +axis a counter-clockwise triangle (up > 0) has q below it when q is on its negative side.
      const CGAL::Orientation side = CGAL::orientation(t.t[0], t.t[1], t.t[2], q);
      if (side == CGAL::ZERO) return true;  // on the surface
      if (side == -t.up) ++crossings;
    }
    return crossings % 2 == 1;
  }

 private:
  struct Tri {
    std::array<Point2, 3> p;  // projection
    double lo[2], hi[2];      // its bounding box
    std::array<Point, 3> t;
    CGAL::Orientation up;     // orientation of the projection
  };
  Point2 project(const Point& p) const { return Point2(p[ax_], p[ay_]); }
  int cx(double x) const { return std::clamp(static_cast<int>((x - x0_) / cell_), 0, nx_ - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>((y - y0_) / cell_), 0, ny_ - 1); }

  // (ax, ay, axis) is a cyclic permutation of (x, y, z): right-handed, so 3D orientations keep their sign.
  int ax_, ay_;
  std::function<bool(const Point&)> fallback_;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<Tri> tri_;
  std::vector<int> start_, items_;
};

}  // namespace vtrecon::detail
