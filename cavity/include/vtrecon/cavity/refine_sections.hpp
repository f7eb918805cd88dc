#pragma once
// Adaptive planes at events between consecutive sections, so that the branching loft's flat caps, partitions and
// ramps sit close to where the cavity really changes instead of in the last plane before it:
//  * topology events: a polygon appears, ends, splits or merges, or a hole opens or closes (the correspondence
//    rule of the branching loft: projected overlap above a fraction of the smaller polygon);
//  * step events: one polygon continues but its contour jumps (a side pocket that ends flat while merged into the
//    tract), i.e. the contours of the slab are further apart than `max_wall_slope` times its width and the change
//    stays concentrated in one half when the slab is bisected (a steep but straight wall is lofted exactly and is
//    not refined further).
// A slab with an event is bisected (plane origins interpolated, frames rotated halfway: no twist), the new plane is
// detected by the caller's function (same slicing, boundary method and seeding as the grid's planes) and each half
// that still shows the event is bisected again, until the event lies in a slab no wider than `event_resolution_mm` or
// the budget of inserted planes is spent. An inserted plane whose detection fails or whose section crosses a
// neighbouring plane is dropped and the event stays in the wider slab (counted in `unresolved`).
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include <vtrecon/cavity/certify_surface.hpp>
#include <vtrecon/cavity/loft_branching.hpp>
#include <vtrecon/cavity/section.hpp>
#include <vtrecon/geom/plane.hpp>

namespace vtrecon {

struct RefineSectionsOptions {
  // Of Section::s: an event is localised in a slab this wide (+10 %). 0.25 mm: an eighth of the 2 mm spacing,
  // three bisections per event.
  double event_resolution_mm = 0.25;
  int max_inserted_planes = 96;        // per call
  double min_overlap_fraction = 0.02;  // correspondence rule (BranchingLoftOptions::min_overlap_fraction)
  // Step events: contour distance / slab width above which a slab is bisected; 0 turns step events off.
  double max_wall_slope = 1.0;
};

struct RefineSectionsDiagnostics {
  int topology_events = 0;   // input slabs whose sections differ in topology
  int step_events = 0;       // input slabs with a contour step
  int inserted_planes = 0;
  int failed_planes = 0;     // inserted planes dropped: detection failed or leaked, or the section crossed a plane
  int unresolved = 0;        // events left in a slab wider than event_resolution_mm (failed planes or budget)
  std::vector<std::string> events;  // "s 4.06-6.06 mm: polygons 1 -> 3, localised in 4.06-4.31 mm", ...
  double seconds = 0.0;
};

struct RefineSectionsResult {
  std::vector<Section> sections;  // the input sections with the inserted ones between them, in order
  std::vector<char> inserted;     // per output section: 1 when it was inserted
  RefineSectionsDiagnostics diagnostics;
};

// Detects the section on `plane`; `before` is the section just before it in the sequence (a seed source). It may
// return a section without polygons when detection fails; its plane and s are set by refine_sections.
using DetectSectionFn = std::function<Section(const Plane& plane, const Section& before)>;

// The plane a fraction t in [0, 1] of the way from a to b: origins interpolated linearly, the frame (u, v, normal)
// rotated by the fraction t of the rotation taking a's frame to b's.
Plane interpolate_planes(const Plane& a, const Plane& b, double t);

// Throws InputError for options out of range, sections whose s does not increase, or a missing detect function.
RefineSectionsResult refine_sections(std::span<const Section> sections, const DetectSectionFn& detect,
                                     const RefineSectionsOptions& options = {});

// The branching loft of refined sections, certified, with the refinement undone where it fails: a slab of
// event_resolution_mm next to a contour cusp (where a pocket merges into the tract) can fold its band. When the surface
// has self-intersecting faces with a vertex on an inserted plane, those planes are dropped and the loft repeated
// (at most 3 times, then without any inserted plane). `refined` is updated to the sections finally lofted.
struct RefinedLoftResult {
  BranchingLoftResult loft;    // loft.check is not filled: see certification
  Certification certification;
  int dropped_planes = 0;      // inserted planes removed because the loft folded on them
  std::vector<std::string> warnings;
  double loft_seconds = 0.0, certify_seconds = 0.0;
};
RefinedLoftResult loft_refined_sections(RefineSectionsResult& refined, const BranchingLoftOptions& options = {});

nlohmann::json to_json(const RefineSectionsDiagnostics& diagnostics);

}  // namespace vtrecon
