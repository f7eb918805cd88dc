#pragma once
// A stretch's volume against the ground truth's, both measured the same way: by the trapezoidal rule over the
// planes of the stretch (volume_by_sections), of the reconstructed areas and of the truth's areas in those planes.
#include <nlohmann/json.hpp>
#include <optional>
#include <span>

#include <vtrecon/cavity/compare_sections.hpp>
#include <vtrecon/cavity/find_stretches.hpp>
#include <vtrecon/cavity/section.hpp>

namespace vtrecon {

struct StretchVolumeComparison {
  double surface_mm3 = 0;         // enclosed by the stretch's lofted surface (as given)
  double sections_mm3 = 0;        // by sections, reconstructed areas
  double truth_sections_mm3 = 0;  // by sections, the truth's areas in the same planes
  double error = 0;               // (sections - truth_sections) / truth_sections; 0 when the truth's is 0
};

// Planes run.first..run.last of `sections` against `truth` (compare_sections of the same sections). Empty when
// `truth` does not hold one entry per section. The truth must be a closed lumen (is_closed_manifold) for its areas
// to mean anything: the caller checks.
std::optional<StretchVolumeComparison> compare_stretch_volume(std::span<const Section> sections,
                                                              const SectionsComparison& truth, const PlaneRun& run,
                                                              double surface_volume_mm3);

// {"surface_mm3", "sections_mm3", "truth_sections_mm3", "error"}
nlohmann::json to_json(const StretchVolumeComparison& c);

}  // namespace vtrecon
