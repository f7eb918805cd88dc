#pragma once
// The exact 2D boolean core of GB and CF (internal). Kept behind this plain interface so CGAL is compiled in one
// translation unit only (boundary_booleans.cpp).
#include <string>
#include <vector>

#include <vtrecon/cavity/section.hpp>

namespace vtrecon::detail {

// A solid: one or more rings with even-odd inside over all of them (an articulator's section is all its closed
// chains: material CCW, its holes CW), labelled with the articulator, or kBridgeEdge for polygons a method added
// to close a gap, or kFillLabel for fills whose edges all lie on articulator edges.
inline constexpr int kFillLabel = -3;
struct Solid {
  std::vector<Ring2> rings;
  int label = -1;
};

struct FreeComponent {
  std::vector<SectionPolygon> polygons;  // empty when leaked
  bool leaked = false;
  Point2 leak_point = Point2::Zero();
  int seed_solid = -1;      // >= 0: the seed lies inside this solid (no region)
  bool seed_on_edge = false;  // the seed lies exactly on a boundary (no region)
};

// The connected component of (window minus union of solids) holding the seed. Edge labels: the articulator of the
// edge it lies on (preferred), kBridgeEdge for bridge/fill edges, kWindowEdge never appears (that is a leak).
FreeComponent free_component(const std::vector<Solid>& solids, const Ring2& window, const Point2& seed);

}  // namespace vtrecon::detail
