#pragma once
// Internal helpers shared by the boundary-detection methods (not installed, not part of the public API).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <vtrecon/cavity/detect_boundary_gb.hpp>
#include <vtrecon/cavity/section.hpp>
#include <vtrecon/geom/plane_slice.hpp>

namespace vtrecon::detail {

struct Segment2 {
  Point2 a, b;
  int articulator = -1;
  int chain = -1;  // index in PlaneSlice::chains
  int index = -1;  // edge index within the chain (a = points[index])
};

// All non-degenerate segments of the slice's chains (closed chains include their closing edge).
std::vector<Segment2> slice_segments(const PlaneSlice& slice);

// Closest point on segment [a, b] to p and its parameter in [0, 1].
inline Point2 closest_on_segment(const Point2& a, const Point2& b, const Point2& p, double* param = nullptr) {
  const Point2 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  if (param) *param = t;
  return a + t * d;
}

// Uniform grid over segments for nearest-segment and box queries: the cost of a query grows with the segments near
// the point, not with all segments (sections of real scenes hold thousands of segments).
class SegmentGrid {
 public:
  SegmentGrid() = default;
  explicit SegmentGrid(std::vector<Segment2> segments);

  const std::vector<Segment2>& segments() const { return segs_; }
  bool empty() const { return segs_.empty(); }

  struct Nearest {
    double distance = std::numeric_limits<double>::infinity();
    int segment = -1;
    Point2 point = Point2::Zero();
  };
  // Nearest segment to p accepted by `accept(const Segment2&)`, searched out to `max_distance`. A template, not a
  // std::function: GC asks this for every disk sample, and an indirect call per candidate segment was a third of it.
  template <class Accept>
  Nearest nearest(const Point2& p, double max_distance, Accept&& accept) const;
  Nearest nearest(const Point2& p, double max_distance = std::numeric_limits<double>::infinity()) const {
    return nearest(p, max_distance, [](const Segment2&) { return true; });
  }
  // Whether some segment lies within `radius` of p (a nearest query that stops at the first such segment).
  bool any_within(const Point2& p, double radius) const;
  // Calls f(segment index) once for every segment whose bounding box may overlap `box`.
  void for_each_in_box(const Eigen::AlignedBox2d& box, const std::function<void(int)>& f) const;

 private:
  // Visits the segments (visit(index, closest point to p); false stops) in rings of cells around p, out to the
  // distance limit() returns (it may shrink as the visit goes on).
  template <class Limit, class Visit>
  void walk_rings(const Point2& p, Limit&& limit, Visit&& visit) const;
  void cell_range(const Eigen::AlignedBox2d& box, int& i0, int& j0, int& i1, int& j1) const;
  std::vector<Segment2> segs_;
  Eigen::AlignedBox2d bounds_;
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> start_;  // CSR: cell -> [start_[c], start_[c+1]) in items_
  std::vector<int> items_;
  mutable std::vector<int> stamp_;  // de-duplication in box queries (queries are single-threaded per grid)
  mutable int epoch_ = 0;
};

template <class Limit, class Visit>
void SegmentGrid::walk_rings(const Point2& p, Limit&& limit, Visit&& visit) const {
  if (segs_.empty()) return;
  // Distance from p to the grid bounds: rings of cells closer than that hold nothing.
  const Eigen::Vector2d lo = bounds_.min(), hi = bounds_.max();
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  const double to_bounds = std::hypot(dx, dy);
  if (to_bounds > limit()) return;
  // Expanding square rings of cells around p's (clamped) cell; stop when the ring is beyond the limit.
  const int pi = std::clamp(static_cast<int>(std::floor((p.x() - lo.x()) / cell_)), 0, nx_ - 1);
  const int pj = std::clamp(static_cast<int>(std::floor((p.y() - lo.y()) / cell_)), 0, ny_ - 1);
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  // Inside the grid, ring r >= 1 lies beyond the square of rings < r, at least (r - 1) * cell_ plus p's clearance
  // to its own cell's sides away; outside, (r - 1) * cell_ plus the distance to the grid (p may sit off its cell).
  double margin = to_bounds;
  if (to_bounds == 0.0) {
    const double fx = p.x() - (lo.x() + pi * cell_), fy = p.y() - (lo.y() + pj * cell_);
    margin = std::max(0.0, std::min({fx, cell_ - fx, fy, cell_ - fy}));
  }
  const int max_ring = std::max(nx_, ny_);
  for (int ring = 0; ring <= max_ring; ++ring) {
    const double ring_min = ring == 0 ? 0.0 : margin + (ring - 1) * cell_;
    if (ring_min > limit()) return;
    for (int j = pj - ring; j <= pj + ring; ++j) {
      if (j < 0 || j >= ny_) continue;
      const bool edge_row = (j == pj - ring || j == pj + ring);
      for (int i = pi - ring; i <= pi + ring; i += (edge_row ? 1 : 2 * ring)) {
        if (i >= 0 && i < nx_) {
          const int c = j * nx_ + i;
          for (int k = start_[c]; k < start_[c + 1]; ++k) {
            const int s = items_[k];
            if (stamp_[s] == epoch_) continue;
            stamp_[s] = epoch_;
            const Segment2& sg = segs_[s];
            const Point2 d = sg.b - sg.a;
            const double l2 = d.squaredNorm();
            const double t = l2 > 0 ? std::clamp((p - sg.a).dot(d) / l2, 0.0, 1.0) : 0.0;
            if (!visit(s, Point2(sg.a + t * d))) return;
          }
        }
        if (ring == 0) break;
      }
    }
  }
}

template <class Accept>
SegmentGrid::Nearest SegmentGrid::nearest(const Point2& p, double max_distance, Accept&& accept) const {
  Nearest best;
  // Squared distances in the scan; the square root is taken only when the best hit improves.
  double best_d2 = std::numeric_limits<double>::infinity();
  walk_rings(
      p, [&] { return std::min(best.distance, max_distance); },
      [&](int s, const Point2& q) {
        if (!accept(segs_[s])) return true;
        const double d2 = (q - p).squaredNorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best = {std::sqrt(d2), s, q};
        }
        return true;
      });
  if (best.distance > max_distance) return Nearest{};
  return best;
}

inline bool SegmentGrid::any_within(const Point2& p, double radius) const {
  bool found = false;
  const double r2 = radius * radius;
  walk_rings(
      p, [&] { return radius; },
      [&](int, const Point2& q) {
        found = (q - p).squaredNorm() <= r2;
        return !found;
      });
  return found;
}

// Throws InputError when the seed, the window or the slice hold non-finite values or sizes out of range.
void validate_slice(const PlaneSlice& slice, const std::string& method);
void validate_point(const Point2& p, const std::string& what, const std::string& method);
void validate_window(const BoundaryWindow& w, const std::string& method);

// Whether p lies inside the window region.
bool window_contains(const BoundaryWindow& w, const Point2& p);
// Distance from p (inside) to the window's border.
double window_clearance(const BoundaryWindow& w, const Point2& p);
// The window as a CCW polygon (the disk polygonised with `segments` vertices, circumscribed so the polygon
// contains the disk).
Ring2 window_ring(const BoundaryWindow& w, int segments);

// The articulator whose section contains p (even-odd over all closed chains of that articulator), or -1.
int articulator_containing(const PlaneSlice& slice, const Point2& p);
bool inside_articulator(const PlaneSlice& slice, int articulator, const Point2& p);

// Groups CCW outer rings and CW holes into polygons with holes (each hole to the smallest outer containing it).
std::vector<SectionPolygon> assemble_polygons(std::vector<Ring2> rings, std::vector<std::vector<int>> labels);

// Edges labelled `label` (a virtual wall's articulator index) become kBridgeEdge, on outer rings and holes.
void relabel_as_bridge(std::vector<SectionPolygon>& polygons, int label);

// Turns runs of kBridgeEdge edges of the section's polygons into GapBridge records.
std::vector<GapBridge> bridges_from_labels(const std::vector<SectionPolygon>& polygons);

// Removes consecutive duplicate vertices and vertices where the ring goes straight on with one label. `payload`
// (optional, one value per vertex) is filtered along with the vertices.
void simplify_ring(Ring2& ring, std::vector<int>& labels, double tolerance, std::vector<int>* payload = nullptr);

// A place where rings are not simple and disjoint: edge `edge_a` of ring `ring_a` comes within the tolerance of edge
// `edge_b` of ring `ring_b` (crossing, touching, overlapping, or folding back onto its neighbour), or has zero
// length (then both sides name the same edge), or the ring has fewer than 3 vertices (edge -1).
struct RingConflict {
  int ring_a = -1, edge_a = -1, ring_b = -1, edge_b = -1;
};
// Every conflict among the rings (edge i runs from vertex i to vertex i+1). Robust: two edges conflict when their
// distance is at most `tolerance`, so a tolerance well above the rounding error of the coordinates makes "no
// conflict" hold in exact arithmetic too (what an exact-predicate triangulator of the rings then sees).
std::vector<RingConflict> ring_conflicts(const std::vector<Ring2>& rings, double tolerance);

}  // namespace vtrecon::detail
