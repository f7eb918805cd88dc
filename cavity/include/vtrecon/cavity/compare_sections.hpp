#pragma once
// Sections against a ground-truth cavity: the truth is cut by exactly the same planes (slice_mesh), so every
// reconstructed section is compared with the exact section of the true cavity in its own plane -- area, number of
// separate polygons -- rather than with an area function sampled elsewhere.
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include <vtrecon/cavity/section.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct SectionTruth {
  int index = 0;
  double s = 0;                 // mm
  double area = 0;              // reconstructed, mm^2
  double truth_area = 0;        // the true cavity cut by the same plane (all its loops inside the window), mm^2
  double relative_error = 0;    // (area - truth_area) / truth_area; 0 when both are empty
  int polygons = 0, truth_polygons = 0;
  bool reconstructed = false;   // the section has polygons
};

struct SectionsComparison {
  std::vector<SectionTruth> sections;
  // Over reconstructed sections with a non-empty truth (and, when given, outside the excluded s ranges):
  double median_abs_error = 0, p95_abs_error = 0, max_abs_error = 0;  // relative
  int compared = 0;
  double polygon_count_agreement = 0;  // fraction of compared sections with equal polygon counts
  int missing = 0;                     // sections not reconstructed although the truth has air there
};

struct CompareSectionsOptions {
  // Around the section's seed: truth loops outside it are not counted; 40 mm as ReconstructOptions::window_radius_mm.
  double window_radius_mm = 40.0;
  std::vector<std::pair<double, double>> exclude_s_mm;  // s ranges left out of the statistics; none by default
};

// `truth` must be a closed, outward mesh. Never throws for empty sections.
SectionsComparison compare_sections(std::span<const Section> sections, const TriMesh& truth,
                                    const CompareSectionsOptions& options = {});

nlohmann::json to_json(const SectionsComparison& c);

}  // namespace vtrecon
