#pragma once
// Real articulator data leak on some planes (an open lateral pharynx, a plane in a slit): the sections that were
// reconstructed come in runs of consecutive planes separated by leaked ones. Each run of at least two planes is a
// "stretch" that can be lofted and certified on its own, so one leak no longer discards the rest of the tract.
// Also: the part of a reference surface that lies within a stretch's s range, so a partial reconstruction is
// measured against the matching part of a (possibly open) reference, not against all of it.
#include <span>
#include <vector>

#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/section.hpp>
#include <vtrecon/cavity/slicing_grid.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct PlaneRun {
  int first = 0, last = 0;  // grid plane indices, inclusive
  int size() const { return last - first + 1; }
};

// Maximal runs of consecutive sections that have polygons, with at least `min_planes` planes, in grid order. Runs
// separated by at most `max_skipped` consecutive empty sections are one run (the loft then joins the sections on
// either side of the skipped planes directly): a lone leaked plane need not cut the tract in two.
std::vector<PlaneRun> find_stretches(std::span<const Section> sections, int min_planes = 2, int max_skipped = 0);

// The faces of `reference` whose centroid belongs to planes first..last of `sections`: the nearest section
// (by distance to its plane, among sections whose plane origin is within `radius` mm of the centroid) is one of
// them and the centroid lies within half the local spacing of that plane. Vertices are compacted; labels kept.
// The result is open in general: compare distances with it, not volumes.
TriMesh crop_to_stretch(const TriMesh& reference, std::span<const Section> sections, const PlaneRun& run,
                        double radius);

// A stretch against a reference surface that may be an open tube covering more (or less) of the tract: the
// stretch's walls and bridges (not its inlet/outlet/caps, which are cuts at leaked planes, not anatomy) against the
// reference cropped to the stretch's s range (crop_to_stretch), and that cropped reference against the whole
// stretch surface.
struct StretchComparison {
  int reference_faces_in_range = 0;
  DistanceStats stretch_to_reference;  // samples on the stretch's walls and bridges -> cropped reference
  DistanceStats reference_to_stretch;  // samples on the cropped reference -> stretch surface
};
// InputError when the stretch has no wall faces or the reference is empty; empty statistics when no reference
// face lies in range.
StretchComparison compare_stretch(const TriMesh& stretch, const TriMesh& reference, std::span<const Section> sections,
                                  const PlaneRun& run, double radius, const CompareOptions& options = {});

// Volume between the planes of a run by the trapezoidal rule over s of the given per-plane areas (mm^2 -> mm^3):
// the volume of a lofted stretch and of a reference cut by the same planes are then comparable.
double volume_by_sections(std::span<const double> s_mm, std::span<const double> area_mm2);

}  // namespace vtrecon
