#pragma once
// Branching lofting (thesis 8.2, second method): any number of polygons per plane, with holes, branches that
// appear, split, merge and end (piriform fossae, vallecula, sublingual cavity).
//  * Input: contours cleaned and simplified within simplify_tolerance_mm (micrometre notches fold the bands).
//  * Correspondence: polygons of consecutive sections correspond when they overlap after projection into the
//    neighbour's plane (by more than a fraction of the smaller one).
//  * Partition: a polygon connecting to several polygons of a neighbour is partitioned into one part per
//    partner, cut along the middle of the gap between the partners (perpendicular bisectors of their closest
//    points; power diagram of their centroids where those do not cover the polygon); a part, hole or polygon
//    with no partner belongs to its own section and is capped in the plane (constrained Delaunay, no new vertex).
//  * Tiling: each corresponding pair of contours is joined by the minimal-area band of triangles between them.
//  * Pockets joining neither the first nor the last section are left out (keep_detached, max_detached_fraction).
// The result is closed, 2-manifold and outward; certify_surface checks it before it is returned. Branch ends sit in
// the last plane that cuts them: refine_sections.hpp inserts planes there first.
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include <vtrecon/cavity/section.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct BranchingLoftOptions {
  // Two polygons correspond when their projected overlap exceeds this fraction of the smaller one's area.
  double min_overlap_fraction = 0.02;
  // Contour vertices within this distance of the chord of their neighbours are dropped before lofting: it removes
  // micrometre notches of detected contours, on which the bands of consecutive slabs fold. 0: keep all. 0.005 mm:
  // above the notches, a quarter of the surface's mean error against the truth (0.021 mm on the default phantom).
  double simplify_tolerance_mm = 0.005;
  // Polygons linked into a pocket that reaches neither the first nor the last section are not part of the tract
  // (an enclosed slit between articulators); they are left out unless this is set, or unless the pocket's volume
  // exceeds max_detached_fraction of the tract's (then a missed connection is more likely: kept, and an event
  // says so).
  bool keep_detached = false;
  double max_detached_fraction = 0.02;
  bool certify = true;  // run certify_surface on the result (throws RunError when it fails)
};

struct BranchingLoftDiagnostics {
  int sections = 0, polygons = 0;
  int correspondences = 0;        // tiled polygon pairs (including partitioned parts)
  int splits = 0, merges = 0;     // a polygon partitioned towards several partners (next / previous section)
  int branch_ends = 0;            // polygons capped because nothing continues them in the next section
  int branch_starts = 0;          // polygons capped because nothing precedes them
  int holes_capped = 0;           // holes that close or open between sections
  int dropped_links = 0;          // overlaps not tiled: a many-to-many junction is reduced to one-to-many stars
  int isolated_polygons = 0;      // polygons overlapping nothing on either side: left out (a flat sheet)
  int detached_polygons = 0;      // polygons of pockets joining neither end section: left out (keep_detached)
  int unsimplified_polygons = 0;  // polygons kept unsimplified: simplification would have made their rings touch
  std::vector<std::string> events;  // "section 12: polygon 0 splits into 2", ...
  double seconds = 0.0;
};

struct BranchingLoftResult {
  TriMesh mesh;
  MeshCheck check;  // filled when options.certify
  BranchingLoftDiagnostics diagnostics;
};

// Throws InputError for fewer than two sections, degenerate contours, non-finite coordinates, label arrays of
// the wrong length, self-intersecting polygons, or sections not ordered along their normals; RunError when the
// surface fails certification.
BranchingLoftResult loft_branching(std::span<const Section> sections, const BranchingLoftOptions& options = {});

nlohmann::json to_json(const BranchingLoftDiagnostics& diagnostics);

}  // namespace vtrecon
