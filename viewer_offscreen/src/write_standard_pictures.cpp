#include <vtrecon/viewer_offscreen/write_standard_pictures.hpp>

#include <cmath>

#include <vtrecon/error.hpp>

namespace vtrecon {

std::vector<std::filesystem::path> write_standard_pictures(const Scene& scene, const TriMesh* cavity,
                                                           std::span<const SectionPlot> sections,
                                                           const std::filesystem::path& dir,
                                                           const StandardPicturesOptions& o) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir))
    throw InputError("write_standard_pictures: cannot create the output folder " + dir.string());
  std::vector<std::filesystem::path> written;
  OffscreenRenderer renderer;
  const AnatomicalFrame frame = anatomical_frame(scene.landmarks);
  const double aspect = static_cast<double>(o.render.width) / o.render.height;
  auto view = [&](const RenderInput& in, const Eigen::AlignedBox3d& box, ViewPreset v, const char* name) {
    const Camera c = fit_camera(v, box, frame, aspect);
    const std::filesystem::path p = dir / name;
    write_png(renderer.render(in, c, o.render).image, p);
    written.push_back(p);
  };
  // Every view uses one box, so the cavity-alone view lines up with the others. With a cavity: the cavity and the
  // landmarks plus a margin, not the whole scene -- a full head model would frame the skull and leave the tract a
  // sliver; articulators beyond the box are cut off by the view, the rest are drawn see-through.
  Eigen::AlignedBox3d box = scene_bounds(scene, cavity);
  if (cavity && cavity->num_faces() > 0) {
    Eigen::AlignedBox3d tract = scene_bounds(Scene{}, cavity);
    tract.extend(scene.landmarks.glottis).extend(scene.landmarks.lips);
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(o.tract_margin_mm);
    box = Eigen::AlignedBox3d(tract.min() - margin, tract.max() + margin).intersection(box);
  }
  SceneStyle with;
  with.articulator_opacity = cavity ? o.articulator_opacity : 1.0;
  const RenderInput all = scene_render_input(scene, cavity, {}, {}, with);
  view(all, box, ViewPreset::lateral, "lateral.png");
  view(all, box, ViewPreset::frontal, "frontal.png");
  if (cavity) {
    SceneStyle alone;
    alone.articulators = false;
    const RenderInput in = scene_render_input(scene, cavity, {}, {}, alone);
    view(in, box, ViewPreset::lateral, "cavity_lateral.png");
    view(in, scene_bounds(Scene{}, cavity), ViewPreset::oblique, "cavity_oblique.png");
  }
  if (!sections.empty()) {
    const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(sections.size()))));
    const int rows = (static_cast<int>(sections.size()) + columns - 1) / columns;
    // Shrink the tiles of a long slicing grid so the sheet stays within the image size limit.
    const double shrink = std::min({1.0, (kMaxImageSide - 200.0) / (rows * o.tile_height),
                                    static_cast<double>(kMaxImageSide) / (columns * o.tile_width)});
    const int tw = std::max(40, static_cast<int>(o.tile_width * shrink));
    const int th = std::max(40, static_cast<int>(o.tile_height * shrink));
    std::filesystem::path p = dir / "sections.png";
    write_png(plot_contact_sheet(sections, columns, tw, th), p);
    written.push_back(p);
    AreaCurve measured;
    measured.label = "reconstructed";
    for (const SectionPlot& sp : sections) {
      if (!sp.section) throw InputError("write_standard_pictures: a section plot has no section");
      measured.s_mm.push_back(sp.section->s);
      measured.area_mm2.push_back(sp.section->area);
    }
    p = dir / "area_function.png";
    write_png(plot_area_function(measured, o.reference, {}), p);
    written.push_back(p);
  }
  return written;
}

}  // namespace vtrecon
