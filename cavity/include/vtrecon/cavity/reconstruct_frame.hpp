#pragma once
// One frame of the pipeline (DESIGN.md section 2): slicing grid -> per plane the boundary of the air region
// (GB | CF | LoS | GC) -> sections -> surface (tube or branching loft) -> certification. A pure function of the
// scene and the options: frame k needs nothing of frames 0..k-1, so sequences and sweeps run frames independently.
//
// Seeding: each plane's region is seeded from its neighbour (the centroid of the previous section's main polygon,
// projected into the plane) when that point is free, else from the grid's midline point on the plane, so a wrong
// seed cannot silently pick another cavity; the seed used is kept in every Section.
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <vtrecon/cavity/certify_surface.hpp>
#include <vtrecon/cavity/detect_boundary_cf.hpp>
#include <vtrecon/cavity/detect_boundary_gb.hpp>
#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/cavity/detect_boundary_sealed.hpp>
#include <vtrecon/cavity/detect_boundary_los.hpp>
#include <vtrecon/cavity/estimate_midline.hpp>
#include <vtrecon/cavity/loft_branching.hpp>
#include <vtrecon/cavity/loft_tube.hpp>
#include <vtrecon/cavity/refine_sections.hpp>
#include <vtrecon/cavity/section.hpp>
#include <vtrecon/cavity/slicing_grid.hpp>
#include <vtrecon/deadline.hpp>
#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

enum class GridKind { midline, semi_polar, auto_midline };
enum class BoundaryMethod { gb, cf, los, gc };
enum class LoftMethod { none, tube, branching };

struct ReconstructOptions {
  // Grid. `midline`: planes normal to landmarks.midline (required); `auto_midline`: the midline is estimated first
  // (estimate_midline.hpp); `semi_polar`: the thesis' grid from the landmarks.
  GridKind grid = GridKind::midline;
  // Between planes. 2 mm: a tract section changes little over it (the rules below are stated for it); a 170 mm
  // tract gets ~85 planes.
  double spacing_mm = 2.0;
  // > 0: this many planes, evenly spaced along the midline, instead of `spacing_mm` (midline grids). A sequence whose
  // tract changes length keeps the same number of planes, so the tube loft keeps its connectivity frame to frame.
  int planes = 0;
  // The first and last planes are moved this far inwards from the glottis and lip landmarks: a plane exactly at the
  // end of a model usually lies on its end faces, where the cut is degenerate. 0.05 mm: clear of the end faces, far
  // below the spacing, so the end sections are those of the landmarks.
  double end_inset_mm = 0.05;
  // A plane that lies inside a slit between two articulators (a gap across the tract, e.g. where the larynx ends and
  // the pharynx wall begins) cuts no tissue on that side and leaks. Such a plane is retried moved along its normal by
  // these fractions of spacing_mm, in order; the first that does not leak is kept (Section::s and the plane say
  // where it ended up, and a warning names it). Empty: no retries.
  std::vector<double> leak_retry_shifts = {0.25, -0.25, 0.45, -0.45};
  // A plane that still leaks after sealing and retries is left out of the loft, which joins its neighbours
  // directly, when no more than this many consecutive planes leaked; more, and the tract is lofted in stretches.
  // 5: at 2 mm spacing the loft then spans up to 12 mm, an 8 mm gap between structures (the widest real models
  // bring, issue 15) with a plane either side: planes inside such a gap see no wall on that side at all, and the
  // loft across it is the interpolation of the walls either side. A loft that cuts a corner at a bend folds and is
  // caught by certification. The skipped planes stay listed in leaked_planes with their reasons.
  int max_skipped_planes = 5;
  // Planes whose sections cross their neighbour's plane (a bend sharper than the sections are wide) are turned to the
  // mean normal of uncross_window planes on either side and detected again, up to uncross_passes times. 2 planes
  // either side average the normal over 8 mm at the default 2 mm spacing, about the tract's radius: it spreads a
  // bend's turn over the planes the section's width needs without moving the planes off the midline. 0 disables.
  int uncross_passes = 3;
  // A section enclosed but more than this many times larger than its sealed neighbour's is detected again with the
  // neighbour's seals as walls (the virtual wall continues; kept when its area is then closer to the neighbour's).
  // 1.5: between planes 2 mm apart a tract section changes by far less except where a branch opens, which adds
  // a polygon (the rule then does not apply, nor where the previous plane had no seal). 0 disables.
  double wall_continuation_ratio = 1.5;
  // When the branching loft of a run fails certification, loft the run as one tube through its main polygons (side
  // branches are then left out, and a warning says so) rather than give no surface. True: a certified tube is what
  // the solvers downstream need; the branching result stays available with the option off.
  bool branching_fallback_to_tube = true;
  // A plane that still leaks after every seal (inside a wide gap between structures it sees no wall at all on one
  // side, so no seal has two wall ends to join) is closed by the previous section's outline, projected into it,
  // where it has no wall of its own (further than seal.hint_snap_mm from its cut): the wall is interpolated along
  // the tract from the last plane that had it. Those edges are bridges; the planes are listed in
  // outline_filled_planes. True: without it such a plane has no section and the loft has to skip it.
  bool outline_fill = true;
  // A plane closed by seals is also closed by the previous section's outline where it has no wall of its own (as
  // outline_fill does), and keeps that section when its area is closer to the previous one's: a missing patch of a
  // round wall is then bridged by the wall's own shape, carried along the tract, not by a straight chord that cuts
  // the round part off. Listed in outline_sealed_planes. Off by default: on the wall_patch defect phantom it takes
  // the volume error from -5.5 % to -4.5 %, but on Badin, whose previous outlines are mostly seals themselves, it
  // carries pockets along the tract (volume by sections 1.49 -> 1.76 times the lumen's).
  bool outline_seals = false;
  int uncross_window = 2;
  // A section whose area exceeds this many times both neighbours', with no change in its polygon count, is detected
  // again in a window of area_jump_window_factor times the neighbours' extent around its seed (see reconstruct_frame.cpp).
  // 2 is the value to use (a tract section doubles over one 2 mm step only where a branch opens, which changes the
  // polygon count); off (0) by default until it is measured on the phantoms.
  double area_jump_ratio = 0.0;
  double area_jump_window_factor = 1.5;
  SemiPolarGridOptions semi_polar;
  MidlineEstimateOptions midline_estimate;
  // auto_midline with GC: centre the midline on the sealed GC sections themselves (the sections the reconstruction
  // uses), not on ray fans, which on real models see through the missing walls. Planes every
  // max(spacing_mm, midline_spacing_mm) during the estimate (4 mm: half the tract's narrowest width, and a quarter
  // of the cost of 2 mm); the grid is then laid at `spacing_mm` along the converged line. JSON:
  // midline_estimate.spacing_mm.
  bool midline_from_sections = true;
  double midline_spacing_mm = 4.0;

  BoundaryMethod method = BoundaryMethod::gc;
  // When both seed candidates lie inside tissue, the nearest free point within this radius of the first one. 15 mm:
  // about half the tract's widest section, so the search stays inside the tract round the candidate.
  double seed_search_radius_mm = 15.0;
  // A seed candidate with less clearance than max(this, 2 gc.r_min_mm) (a thin slit) is moved to the freest point
  // within twice this distance of it (reconstruct_frame.cpp, find_free_seed). 0 (default): off, any candidate outside
  // tissue is taken; on Badin 2 mm lost more planes than it gained (79 vs 83 of 88).
  double seed_min_clearance_mm = 0.0;
  // The region of interest around the seed; a region reaching it has leaked. 40 mm: wider than the tract's widest
  // section (~25-40 mm at the lips) seen from a seed near its middle.
  double window_radius_mm = 40.0;
  // > 0: a side polygon closer than this to another polygon of its section is dropped
  // (drop_touching_polygons.hpp), with a warning: on the Badin larynx such a pair leaves a non-manifold edge in the
  // loft. Off by default: the branching loft copes with it on the phantoms, where dropping would lose real pockets.
  double min_polygon_gap_mm = 0.0;
  GbOptions gb;
  CfOptions cf;
  LosOptions los;
  GcOptions gc = [] {
    GcOptions g;
    g.find_enclosed = true;  // side cavities that are separate in a plane (piriform fossae) are part of the tract
    return g;
  }();
  // GC only: a plane whose region escapes to the window is closed at the passage it escaped by, up to
  // seal.max_bridge_mm wide (detect_boundary_sealed.hpp), seeded by the seals of the plane before it.
  SealOptions seal;

  LoftMethod loft = LoftMethod::branching;
  TubeLoftOptions tube;
  BranchingLoftOptions branching;
  // Branching loft: planes inserted where consecutive sections differ in topology or jump (refine_sections.hpp),
  // detected like the grid's planes, so that branch ends and openings sit within refine.event_resolution_mm of where
  // they are. Only the loft sees them: `sections` keeps one section per grid plane.
  bool refine_events = true;
  RefineSectionsOptions refine;

  // Optional: a ground-truth description (JSON written by `vtrecon phantom`), path relative to the scene file.
  // reconstruct_frame ignores it; the tool compares the result with it.
  std::string ground_truth;

  // Wall-clock limit of the call (deadline.hpp), checked before every plane's detection (grid planes, retries,
  // inserted planes, the midline estimate's planes) and before every loft and certification; past it the frame
  // stops with a TimeLimitError (a RunError) naming the limit and the stage. No limit by default (limit_s = 0):
  // how long a frame may take is the caller's policy (`--frame-timeout` of `vtrecon sequence` and of the sweep),
  // not a property of the scene, so it is neither read from nor written to the scene's "reconstruction" object.
  Deadline deadline;
};

// Reads the scene's "reconstruction" object (docs/reconstruct.md lists every field). `where` names the source
// (file) in error messages; unknown fields are errors (a typo must not silently fall back to a default).
ReconstructOptions reconstruct_options_from_json(const nlohmann::json& j, const std::string& where);
nlohmann::json to_json(const ReconstructOptions& options);
// Sets one top-level field from text (a command-line override, e.g. "method" = "LoS"), validated like the file.
void set_reconstruct_option(ReconstructOptions& options, const std::string& key, const std::string& value);
std::string boundary_method_name(BoundaryMethod m);  // "GB", "CF", "LoS", "GC"
std::string loft_method_name(LoftMethod m);          // "none", "tube", "branching"
std::string grid_kind_name(GridKind g);              // "midline", "semi_polar", "auto_midline"

struct StageTimes {
  // seconds. `refine`: refine_sections' own work (comparing neighbouring sections, checking inserted planes); the
  // slicing and detection of the planes it inserts are counted in `slicing` and `boundary`.
  double bvh = 0, grid = 0, slicing = 0, boundary = 0, refine = 0, loft = 0, certify = 0, total = 0;
};

// One run of >= 2 consecutive reconstructed planes, lofted and certified as its own closed surface.
struct Stretch {
  int first_plane = 0, last_plane = 0;  // grid plane indices, inclusive
  double s_begin = 0, s_end = 0;        // mm, the s of those planes
  TriMesh surface;                      // empty when the loft failed; check `certification` before using it
  std::optional<Certification> certification;
  nlohmann::json loft_diagnostics = nlohmann::json::object();
  std::string loft_error;               // why the loft could not be built
  // When the whole run failed certification and a run one plane shorter passed: the run as found and why it
  // failed (first/last_plane are then the planes kept). -1 / empty otherwise.
  int untrimmed_first_plane = -1, untrimmed_last_plane = -1;
  std::string untrimmed_problem;
  bool certified() const { return loft_error.empty() && certification && certification->certified(); }
};

struct FrameResult {
  SlicingGrid grid;
  GridCheck grid_check;
  std::vector<PlaneSlice> slices;   // per plane (empty chains for LoS, which casts rays instead)
  std::vector<Section> sections;    // per plane, in grid order; a leaked plane has no polygons
  std::vector<int> leaked_planes;
  std::vector<int> crossing_sections;  // i: planes i and i+1 cross inside the detected sections
  std::optional<MidlineEstimate> midline;  // when the grid was auto_midline
  // Every run of >= 2 consecutive reconstructed planes, lofted and certified separately (find_stretches.hpp), in
  // grid order; empty when loft == none. `surface`, `certification`, `loft_diagnostics` and `loft_error` below are
  // those of the longest stretch (the first of equally long ones), as before stretches existed.
  std::vector<Stretch> stretches;
  int longest_stretch = -1;         // index into `stretches`
  TriMesh surface;                  // empty when loft == none or when too few planes reconstructed
  std::optional<Certification> certification;
  nlohmann::json loft_diagnostics = nlohmann::json::object();
  std::string loft_error;           // why the loft could not be built (then `surface` is empty)
  std::vector<int> shifted_planes;  // planes moved by a leak retry
  std::vector<int> outline_filled_planes;  // planes closed by the previous section's outline (outline_fill)
  std::vector<int> outline_sealed_planes;  // sealed planes whose seals gave way to that outline (outline_seals)
  std::vector<int> reexamined_planes;  // planes detected again after an unexplained area jump (and replaced)
  std::vector<std::string> warnings;
  StageTimes times;
};

// Builds the grid, detects the boundary on every plane, lofts and certifies. Throws InputError for bad options or
// landmarks; RunError when no plane could be reconstructed; TimeLimitError past options.deadline. Leaking planes do not throw: they are listed in
// `leaked_planes` with the reason in their Section's diagnostics, and every run of >= 2 consecutive reconstructed
// planes is lofted and certified as its own stretch (a warning says which planes were left out). `scene_bvh` must have been built from
// `scene.articulators` in order. A surface that fails certification is returned with its report (check
// `certification->certified()`): callers must not write it as if it were good.
FrameResult reconstruct_frame(const Scene& scene, const EmbreeScene& scene_bvh, const ReconstructOptions& options,
                              const std::function<void(double)>& progress = {});

// Builds the EmbreeScene of a scene's articulators (geometry id == articulator index).
EmbreeScene build_scene_bvh(const Scene& scene);

}  // namespace vtrecon
