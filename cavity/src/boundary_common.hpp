#pragma once
// Internal helpers shared by the boundary-detection methods (not installed, not part of the public API).
#include <Eigen/Core>
#include <Eigen/Geometry>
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
Point2 closest_on_segment(const Point2& a, const Point2& b, const Point2& p, double* param = nullptr);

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
  // Nearest segment to p accepted by `accept` (all when empty), searched out to `max_distance`.
  Nearest nearest(const Point2& p, double max_distance = std::numeric_limits<double>::infinity(),
                  const std::function<bool(const Segment2&)>& accept = {}) const;
  // Calls f(segment index) once for every segment whose bounding box may overlap `box`.
  void for_each_in_box(const Eigen::AlignedBox2d& box, const std::function<void(int)>& f) const;

 private:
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
