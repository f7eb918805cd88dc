#pragma once
// GC keeps a side cavity that joins the tract through a gap narrower than 2*r_min_mm as its own polygon; both contours
// then cross that gap with bridge edges between the same two boundary points, so the two polygons touch (on the
// ArtiSynth Badin larynx: 0.0014 mm apart). A zero-thickness wall between two lofted tubes cannot be a closed
// 2-manifold (the loft welds the coincident vertices into a non-manifold edge), so such a side polygon is dropped
// and the drop reported: the section loses a side cavity instead of the stretch losing its certificate.
#include <string>
#include <vector>

#include <vtrecon/cavity/section.hpp>

namespace vtrecon {

struct DroppedPolygon {
  double area = 0.0;          // mm^2
  double distance = 0.0;      // mm to the polygon it touched
  Point2 centroid = Point2::Zero();
};

// Removes from `section` every polygon other than the main one (the one holding the seed, else the largest) whose
// boundary comes closer than `min_gap` mm to a polygon that is kept, smallest polygons first; updates
// section.area. min_gap <= 0: nothing is dropped.
std::vector<DroppedPolygon> drop_touching_polygons(Section& section, double min_gap);

}  // namespace vtrecon
