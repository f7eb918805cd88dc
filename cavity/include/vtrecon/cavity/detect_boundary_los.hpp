#pragma once
// LoS, line of sight (thesis ch. 8.1 B): from a view point near the centre of the section, `rays` rays are cast *in
// the plane* against the 3D articulator triangles (Embree; no slicing needed); the hit points in angular order form
// the boundary, each edge labelled with the articulator hit. A ray escaping through a gap is recognised (no hit,
// a hit farther than max_distance_mm, or a run of rays whose distances jump up and back down by more than
// max(jump_abs_mm, jump_rel * distance) against both neighbours: the far side seen through a gap) and replaced by
// the point where it crosses the straight chord between the last good rays on either side (label kBridgeEdge,
// counted in diagnostics.rays_bridged, listed in diagnostics.bridges); slits narrower than max_gap_mm entered at
// grazing angles are closed the same way. Hit points come from the scene's
// double-precision refinement. Only star-shaped regions are captured: what hides behind a bulge is missed, so no
// side branches (use GC for those). Slivers and tails cannot form.
#include <vtrecon/cavity/section.hpp>
#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/geom/plane.hpp>

namespace vtrecon {

struct LosOptions {
  int rays = 1024;
  double max_distance_mm = 40.0;  // farther hits count as escaped; as ReconstructOptions::window_radius_mm
  // Neighbouring distances that differ by more than max(jump_abs_mm, jump_rel * the nearer) are a jump (an occluded
  // stretch of wall behind an edge). 2 mm: above the change between neighbouring rays along a wall at the window's
  // distances (1024 rays: 0.25 mm apart at 40 mm), below the step at an articulator's edge.
  double jump_abs_mm = 2.0;
  double jump_rel = 0.25;              // of the nearer of two neighbouring distances
  double max_bridge_angle_deg = 90.0;  // a run of escaped rays wider than this is a leak, not a gap
  // Slits narrower than this that rays enter at grazing angles (their distances grow smoothly, no jump, e.g. a
  // radial gap between two articulators) are closed: a stretch of the boundary whose ends are closer than
  // max_gap_mm but whose path between them is longer than 2 * chord + max_gap_mm, all behind the chord, is replaced
  // by the chord (bridge). 0 disables. 1 mm as CfOptions::max_gap_mm: the cracks between touching meshes.
  double max_gap_mm = 1.0;
};

// `view` is in plane coordinates. Throws InputError for non-finite input or options out of range, RunError when the
// view point lies inside an articulator (at least 90% of the rays hit one articulator's inner side). A plane where
// the rays escape over more than max_bridge_angle_deg (including one that cuts no articulator) is a leak: a Section
// without polygons, with diagnostics.leaked, leak_point and message set.
Section detect_boundary_los(const EmbreeScene& scene, const Plane& plane, const Point2& view,
                            const LosOptions& options = {});

}  // namespace vtrecon
