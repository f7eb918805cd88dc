#pragma once
// The shape of a seal: a virtual wall that follows the walls it joins instead of cutting straight across.
//
// A seal closes a passage the data leaves open: a missing pharynx wall, a window between two articulators. The
// straight chord between its two wall points cuts off the segment of lumen between the chord and where the wall
// would have run: on a missing patch 15 mm wide of a tube 12 mm in radius that is 13-15 % of the section. Where the
// walls on either side curve on round the opening, their continuation is a better guess than the chord. The seal
// is then a cubic Bezier curve that leaves each end along its wall's tangent, with handles of a circular arc's
// length. Each end's tangent and curvature come from the circle through the end and two wall points behind it.
//
// The wall's own curvature bounds how much the seal bows: a circle of that curvature through both ends meets the
// chord at asin(chord * curvature / 2), and the seal leaves the end at no more than that over `support`. On a round
// wall with a piece missing that is the tangent's own angle, so the circle is continued exactly; straight walls that
// flare out of an opening, or the parallel walls of a slit's mouth, support no bow at all and give the chord, however
// steeply they meet it (with support > 0). Near max_angle_deg the angle is also faded linearly onto the chord, which
// keeps a slit's mouth (walls at ~90 degrees) straight in any case. The shape is a continuous function of the walls, so
// a small motion moves the seal a little, and a curve that would cross a wall or come near the seed is flattened (half,
// then straight).
//
// Deterministic and a pure function of its arguments.
#include <vector>
#include <vtrecon/geom/plane_slice.hpp>
#include <vtrecon/geom/polygon.hpp>

namespace vtrecon {

struct SealCurveOptions {
  // false: every seal is the straight chord (DESIGN.md's chord floor). curve_seal's own default is on; the
  // reconstruction's (SealOptions::curve) is off, for the reason given there.
  bool enabled = true;
  // The wall tangent at each end comes from the wall points at arc length window * chord and 2 * window * chord
  // behind the end. 0.25: long enough to average a tessellated wall's facets (a 16 mm seal looks 4 and 8 mm
  // back), short enough to be the wall next to the opening, not its far side.
  double window = 0.25;
  // Degrees: the steepest angle at which a seal leaves a wall. Up to 3/4 of it the supported angle is used; at it
  // and beyond that end is straight, with a linear fade between. 80: a circular arc that turns up to 60 degrees at
  // each end (a missing third of a round tube, sagitta 0.29 chord) is followed in full.
  double max_angle_deg = 80.0;
  // The least fraction of the tangent's angle that the wall's own curvature must account for: the seal leaves an
  // end at no more than asin(chord * curvature / 2) / support (0: no such bound). Straight walls that flare out of
  // an opening account for none of their angle, so any support > 0 keeps their seal straight. 0 by default: the
  // wall beside a missing patch is often least trustworthy right at its edge (the rounded edge of a cut-out turns
  // away from the lumen, curvature < 0, which would give no bow at all), and the tangent alone follows the tube.
  double support = 0.0;
  // Between the curve's samples. 1 mm: as fine as GC's snapping resolution at the default r_min_mm, so GC traces
  // the curve and not its facets.
  double spacing_mm = 1.0;
};

// What curve_seal made.
struct SealCurve {
  std::vector<Point2> points;  // a first, b last (plane coordinates, mm); two points for a straight seal
  double sagitta = 0.0;        // mm: the curve's largest distance from the chord
};

// The seal from a to b (both on walls of `walls`, plane coordinates, mm). `walls` holds the articulators' cut
// (no other seals). The curve keeps at least `keep_clear` mm from `seed`.
SealCurve curve_seal(const PlaneSlice& walls, const Point2& a, const Point2& b, const Point2& seed, double keep_clear,
                     const SealCurveOptions& options = {});

}  // namespace vtrecon
