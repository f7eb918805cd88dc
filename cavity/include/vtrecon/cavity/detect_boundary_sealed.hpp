#pragma once
// GC with leak sealing, for real head models (missing walls, wide gaps, outside air through slits).
//
// GC alone closes gaps narrower than 2 * r_min_mm. Real models leave passages of 1-20 mm open: no lateral pharynx
// wall, teeth 8 mm apart, the skull base 5 mm from the pharynx sheet. When the region grown from the seed escapes
// to the window, this closes the passage it escaped by with a straight virtual wall (a seal) and grows again, until
// the region is enclosed or the passage is wider than max_bridge_mm. Which passage: the escape route is GC's chain of
// disks from the seed to the window, and the seal is the first candidate chord that route crosses, walking out from
// the seed, of
//   1. the seals of the neighbouring plane, projected into this plane and put back on the walls (the virtual wall
//      continues along the tract: a bridge on plane k seeds plane k +- 1);
//   2. the chords the seed sees across gaps: a line-of-sight fan from the seed (detect_boundary_los) marks where
//      its rays escape past a wall end or jump to a far wall, and the chord between the last wall points on either
//      side is how a missing wall is closed from one plane (DESIGN.md 11: the chord floor);
// and, when the route crosses none, 3. the route's bottleneck: the narrowest disk on it, sealed by the chord from
// its nearest wall point to the nearest wall point on the opposite side. Walls stay walls where they exist: the
// final GC at the fine r_min_mm snaps to them, and only the seals' edges are labelled kBridgeEdge.
//
// Deterministic (no randomness, no dependence on earlier calls) and a pure function of its arguments.
#include <vector>

#include <vtrecon/cavity/curve_seal.hpp>
#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/cavity/detect_boundary_los.hpp>
#include <vtrecon/cavity/section.hpp>
#include <vtrecon/geom/embree_scene.hpp>

namespace vtrecon {

struct SealOptions {
  bool enabled = true;
  // The widest passage closed by a seal. 20 mm: wider than the widest missing-wall chord of real models we
  // know (Badin's lateral pharynx, 14 mm from the pharynx sheet to the tongue; 8 mm between the teeth) and still
  // less than the tract's own width at the lips (~25-40 mm), where the mouth opening is the outlet, not a leak.
  double max_bridge_mm = 20.0;
  // Per plane: the most seals tried before the plane is reported as leaking (a budget: each costs one GC run).
  int max_seals = 12;
  // The line-of-sight fan that finds the chords the seed sees (rays, jump thresholds). Its max_distance_mm is the
  // window radius; max_bridge_angle_deg is ignored (every escaped run is a candidate chord, max_bridge_mm judges it).
  LosOptions view = [] {
    LosOptions l;
    l.rays = 720;
    l.max_gap_mm = 0.0;
    return l;
  }();
  // A neighbouring plane's seal end is put back on the nearest wall within this distance (hint 1). 3 mm: more than
  // a wall moves between planes 2 mm apart, less than the width of the openings seals cross.
  double hint_snap_mm = 3.0;
  // A passage is sealed where it first narrows to its width, walking out from the seed: at the first disk of the
  // escape route whose radius is within this fraction of the route's narrowest (usable) disk. A slit of constant
  // width has equal disks all along it, and the narrowest by a rounding error lies anywhere, often at its far end,
  // which takes the slit itself as air. 0.15: above the few percent a tessellated wall makes a straight slit's
  // width vary along it, well below the factor of ~2 between a slit and the tract it leaves.
  double neck_tolerance = 0.15;
  // The seed's line of sight gives the chord across a wide opening whose walls diverge (no narrowest place); seen
  // obliquely, a slit's view chord runs diagonally along it. When the escape route's narrowest passage is at most
  // 1/neck_preference times as wide as the first view chord it crosses, the passage is sealed there instead. 2: a
  // slit cut obliquely gives chords several times its width; an opening without a neck gives a bottleneck about as
  // wide as the view chord, and keeps it.
  double neck_preference = 2.0;
  // The seal's shape between its two wall points: the walls' continuation where they run on round the opening,
  // the straight chord where they meet it steeply (curve_seal.hpp). diagnostics.seals[k].sagitta says how far it
  // bows. Off by default (measured, docs/boundary_detection.md): on a tube missing a patch of its wall it halves
  // the volume error (the wall patch phantom: -5.5 % to -2.5 %), but on Badin, whose seals cross openings between
  // articulators of unrelated shape, the walls' continuation bows out into air the lumen does not hold (median
  // area error 0.55 to 0.90, volume ratio 1.49 to 1.84) and small motions change which seals a plane gets.
  SealCurveOptions curve = [] {
    SealCurveOptions c;
    c.enabled = false;
    return c;
  }();
};

// A seal of a neighbouring plane, in 3D (mm).
struct SealHint {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
};

// Returns the GC section of the sealed region. diagnostics.seals lists the seals used (plane coordinates; their
// edges carry kBridgeEdge and they are also in diagnostics.bridges); a plane that still leaks has no polygons and
// diagnostics.leaked, leak_point, leak_width (the passage's width) and message say where and how wide. Throws as
// detect_boundary_gc does. With impose_hints, the neighbour's seals (hint 1) are walls from the start, before any
// leak: the virtual wall continues into a plane whose region, enclosed but far larger than its neighbour's, has run
// past it into air beside the tract (reconstruct_frame's wall_continuation_ratio).
Section detect_boundary_sealed(const PlaneSlice& slice, const Point2& seed, const EmbreeScene& scene,
                               const GcOptions& gc, const SealOptions& options = {},
                               const std::vector<SealHint>& hints = {}, bool impose_hints = false);

}  // namespace vtrecon
