#include <vtrecon/viewer_offscreen/write_frame_pictures.hpp>

#include <vtrecon/cavity/certify_surface.hpp>
#include <vtrecon/viewer_offscreen/frame_section_plots.hpp>
#include <vtrecon/viewer_offscreen/write_standard_pictures.hpp>

namespace vtrecon {

std::vector<std::filesystem::path> write_frame_pictures(const Scene& scene, const FrameResult& r,
                                                        const SectionsComparison* truth_sections,
                                                        const TriMesh& stretch_union,
                                                        const std::filesystem::path& out) {
  const std::vector<SectionPlot> plots = frame_section_plots(r, scene);
  StandardPicturesOptions po;
  AreaCurve reference;
  if (truth_sections) {
    reference.label = "ground truth (same planes)";
    for (const SectionTruth& t : truth_sections->sections) {
      reference.s_mm.push_back(t.s);
      reference.area_mm2.push_back(t.truth_area);
    }
    po.reference = &reference;
  }
  const bool good = r.certification && r.certification->certified();
  const TriMesh* shown = stretch_union.num_faces() > 0 ? &stretch_union : good ? &r.surface : nullptr;
  return write_standard_pictures(scene, shown, plots, out, po);
}

}  // namespace vtrecon
