#pragma once
// GB, geometric booleans (thesis ch. 8.1): the free region of a plane is the window minus the union of the closed
// articulator sections; the result is the connected component that holds the seed. Exact (CGAL 2D arrangement with
// an exact kernel), so perfectly aligned boundaries give the exact region. It works only when the region really is
// closed: when the component reaches the window border the region leaked through a gap, and that is reported
// (diagnostics.leaked, leak_point, message), never returned as a result.
#include <vtrecon/cavity/section.hpp>
#include <vtrecon/geom/plane_slice.hpp>

namespace vtrecon {

// The region of interest around the seed, plane coordinates (mm). A region that reaches its border has leaked.
struct BoundaryWindow {
  Point2 center = Point2::Zero();
  double radius_mm = 40.0;  // disk radius, or half the side of the square; as ReconstructOptions::window_radius_mm
  bool square = false;   // false: disk, true: axis-aligned square
};

struct GbOptions {
  BoundaryWindow window;
  int window_segments = 256;  // the disk window is polygonised (circumscribed) with this many vertices
};

// Open chains are ignored (they enclose nothing; use CF, LoS or GC for open sheets); their count is named in
// diagnostics.message. Throws InputError for non-finite input or a seed outside the window, RunError when the seed
// lies inside an articulator or exactly on a boundary. A leak returns a Section without polygons.
Section detect_boundary_gb(const PlaneSlice& slice, const Point2& seed, const GbOptions& options = {});

}  // namespace vtrecon
