#pragma once
// GC's last step (private to cavity/boundary): the traced contour of the disk union snapped onto the walls, with
// every edge labelled by the articulator it runs along (or kBridgeEdge), and untangled where snapping made edges
// cross. Used by detect_boundary_gc.cpp.
#include <vector>
#include <vtrecon/geom/plane_slice.hpp>
#include <vtrecon/geom/polygon.hpp>

#include "boundary/boundary_common.hpp"

namespace vtrecon::detail {

struct SnappedRings {
  std::vector<Ring2> rings;              // simple, disjoint rings (those simplified below 3 vertices dropped)
  std::vector<std::vector<int>> labels;  // per ring, per edge: articulator index or kBridgeEdge
  int unsnapped = 0;                     // rings kept unsnapped: snapping them made edges cross
  int conflicts = 0, misnested = 0;      // left even unsnapped (the trace itself is not simple)
};

// Snaps every vertex of `rings` (GC's traced contour, inside on the left) onto its nearest wall point within
// `snap` mm, labels the edges, and unsnaps vertices, in passes of growing scope, until no edges cross, no ring is
// misnested and no spike is left (rings that cannot be untangled keep their unsnapped contour).
SnappedRings snap_rings_to_walls(const std::vector<Ring2>& rings, const PlaneSlice& slice, const SegmentGrid& grid,
                                 double snap);

}  // namespace vtrecon::detail
