#include <vtrecon/cavity/compare_stretch_volume.hpp>

#include <vector>

namespace vtrecon {

std::optional<StretchVolumeComparison> compare_stretch_volume(std::span<const Section> sections,
                                                              const SectionsComparison& truth, const PlaneRun& run,
                                                              double surface_volume_mm3) {
  if (truth.sections.size() != sections.size()) return std::nullopt;
  std::vector<double> s_mm, area, truth_area;
  for (int i = run.first; i <= run.last; ++i) {
    s_mm.push_back(sections[i].s);
    area.push_back(sections[i].area);
    truth_area.push_back(truth.sections[i].truth_area);
  }
  StretchVolumeComparison c;
  c.surface_mm3 = surface_volume_mm3;
  c.sections_mm3 = volume_by_sections(s_mm, area);
  c.truth_sections_mm3 = volume_by_sections(s_mm, truth_area);
  c.error = c.truth_sections_mm3 > 0 ? (c.sections_mm3 - c.truth_sections_mm3) / c.truth_sections_mm3 : 0.0;
  return c;
}

nlohmann::json to_json(const StretchVolumeComparison& c) {
  return {{"surface_mm3", c.surface_mm3},
          {"sections_mm3", c.sections_mm3},
          {"truth_sections_mm3", c.truth_sections_mm3},
          {"error", c.error}};
}

}  // namespace vtrecon
