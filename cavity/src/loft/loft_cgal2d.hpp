#pragma once
// Internal to cavity/: the 2D CGAL operations the lofts need, behind a CGAL-free interface so that CGAL is
// compiled in one translation unit (loft_cgal2d.cpp) rather than in every loft source.
#include <array>
#include <string>
#include <vector>

#include <vtrecon/geom/polygon.hpp>

namespace vtrecon::detail {

// Triangulates the region bounded by `rings` (rings[0] the outer boundary, the others holes; any orientation)
// with a constrained Delaunay triangulation that adds no vertex. Triangles index into the concatenation of the
// rings and are counter-clockwise. Throws InputError naming `context` when the rings cross or touch each other
// (a CDT would need new vertices there).
std::vector<std::array<int, 3>> triangulate_rings(const std::vector<Ring2>& rings, const std::string& context);

// The parts of the simple polygon `ring` inside the convex polygon `cell` (both any orientation), as
// counter-clockwise outer rings (the intersection of two simply connected regions has no holes).
std::vector<Ring2> clip_ring_to_convex(const Ring2& ring, const Ring2& cell);

}  // namespace vtrecon::detail
