#pragma once
// Plain 2D polygon types in plane coordinates (mm). Outer boundaries are counter-clockwise, holes clockwise.
#include <Eigen/Core>
#include <vector>

namespace vtrecon {

using Point2 = Eigen::Vector2d;
using Ring2 = std::vector<Point2>;  // closed implicitly: last vertex connects to the first

// Edge label convention for boundaries of the air region: the index of the articulator (in scene order) the
// edge lies on, or kBridgeEdge where the edge spans a gap between articulators, or kWindowEdge on the window.
inline constexpr int kBridgeEdge = -1;
inline constexpr int kWindowEdge = -2;

struct PolygonWithHoles2 {
  Ring2 outer;                            // CCW
  std::vector<Ring2> holes;               // CW
  std::vector<int> outer_labels;          // optional: one label per edge (i -> i+1) of `outer`
  std::vector<std::vector<int>> hole_labels;  // optional: per hole, one label per edge
};

// Signed area (CCW positive) and helpers shared by every module.
double signed_area(const Ring2& ring);
double area(const PolygonWithHoles2& poly);        // outer minus holes, >= 0 for well-formed input
double perimeter(const Ring2& ring);
Point2 centroid(const PolygonWithHoles2& poly);    // area centroid
bool contains(const Ring2& ring, const Point2& p); // even-odd rule
bool contains(const PolygonWithHoles2& polygon, const Point2& p);  // inside the outer ring, in no hole

}  // namespace vtrecon
