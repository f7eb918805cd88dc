#pragma once
// Area of the intersection of two polygons with holes, in double precision, without building the intersection.
#include <vtrecon/geom/polygon.hpp>

namespace vtrecon {

// Area (mm^2) of a ∩ b, by Green's theorem: the boundary of the intersection is the part of a's boundary inside b
// plus the part of b's boundary inside a, so the area is the sum of the signed-area contributions of those edge
// pieces. Rings may come in either orientation (outer rings are taken counter-clockwise, holes clockwise); each must
// be simple and the holes inside their outer ring. Cost O((n + m) log(n + m) + k) for k edge crossings, against an
// exact boolean that first checks simplicity and then builds the overlay. Accurate to rounding for rings in general
// position; where boundaries overlap along a stretch (shared collinear edges) that stretch is counted from a's side
// only when both run the same way, as the exact result would. Throws InputError for a non-finite vertex.
double intersection_area(const PolygonWithHoles2& a, const PolygonWithHoles2& b);

}  // namespace vtrecon
