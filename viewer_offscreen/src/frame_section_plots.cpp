#include <vtrecon/viewer_offscreen/frame_section_plots.hpp>

namespace vtrecon {

std::vector<SectionPlot> frame_section_plots(const FrameResult& r, const Scene& scene) {
  std::vector<SectionPlot> plots(r.sections.size());
  for (size_t i = 0; i < r.sections.size(); ++i) {
    plots[i].section = &r.sections[i];
    for (const SlicePolyline& c : r.slices[i].chains) plots[i].cuts.push_back({c.points, c.closed, c.articulator});
    for (const Articulator& a : scene.articulators) {
      plots[i].roles.push_back(a.role);
      plots[i].names.push_back(a.name);
    }
  }
  return plots;
}

}  // namespace vtrecon
