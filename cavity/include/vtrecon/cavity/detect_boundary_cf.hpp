#pragma once
// CF, closing and filling (thesis ch. 8.1 A): GB preceded by two repairs of non-aligned boundaries.
//  * Closing: where vertices of one articulator's chain come closer than `max_gap_mm` to a different articulator
//    (without touching or entering it), a thin bridging quad is added as a solid at the narrowest point of each
//    such run of vertices (the throat of the gap; every vertex of an exact plateau), from the vertex to its nearest
//    point on the other articulator, so a slit between tongue and pharynx wall no longer connects the air region
//    to the outside. Vertices next to a crossing of the two boundaries are bridged only where the boundaries meet
//    at a small angle (< 30 deg): that removes tail-like spikes without chamfering ordinary corners.
//  * Filling: where two closed sections cross each other more than once, every thin lens between consecutive
//    crossings (both sides within `max_gap_mm` of the other boundary) is filled, i.e. one boundary is aligned to the
//    other between the crossings, so no sliver polygons form.
// Open chains (open sheets) are thickened into strips `sheet_half_thickness_mm` thick on each side so they act as
// walls. The bridges found on the region's boundary are reported in diagnostics.bridges (position and width).
#include <vtrecon/cavity/detect_boundary_gb.hpp>

namespace vtrecon {

struct CfOptions {
  BoundaryWindow window;
  int window_segments = 256;
  // Gaps between different articulators narrower than this are closed. 1 mm: wider than the cracks where meshes of
  // touching articulators meet, the scale GC closes at its default r_min_mm (gaps under 2 r_min_mm).
  double max_gap_mm = 1.0;
  // Half the width of a bridging quad (the area it takes from the region). 0.02 mm: the bridge must have area for
  // the booleans, and takes a negligible share of a section (< 0.1 mm^2 across a 1 mm gap).
  double bridge_half_width_mm = 0.02;
  // Half the thickness given to an open (one-sided) sheet so it has an inside. 0.01 mm: negligible area, thinner
  // than the bridges (bridge_half_width_mm).
  double sheet_half_thickness_mm = 0.01;
  bool fill = true;                    // fill thin lenses between consecutive crossings
};

// Throws InputError for non-finite input, a seed outside the window or options out of range; RunError when the seed
// lies inside an articulator. A region that still reaches the window is a leak: a Section without polygons, with
// diagnostics.leaked, leak_point and message set.
Section detect_boundary_cf(const PlaneSlice& slice, const Point2& seed, const CfOptions& options = {});

}  // namespace vtrecon
