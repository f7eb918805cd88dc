#pragma once
// The standard set of pictures next to a reconstruction's results (what `vtrecon reconstruct --render` writes):
// lateral and frontal views of the articulators (see-through) with the cavity, the cavity alone, a contact sheet
// of the cross-sections and the area-function plot.
#include <filesystem>
#include <span>
#include <vector>

#include <vtrecon/viewer_offscreen/plot_area_function.hpp>
#include <vtrecon/viewer_offscreen/plot_section.hpp>
#include <vtrecon/viewer_offscreen/render_scene.hpp>

namespace vtrecon {

struct StandardPicturesOptions {
  RenderOptions render;                 // size and antialiasing of the 3D views
  double articulator_opacity = 0.35;    // articulators around the cavity
  int tile_width = 300, tile_height = 300;  // contact sheet tiles
  const AreaCurve* reference = nullptr;     // ground-truth area function, drawn dashed when given
  // mm around the cavity and the landmarks that the 3D views frame (a cavity inside a whole head stays visible).
  double tract_margin_mm = 15.0;
};

// Writes into `dir` (created if missing): lateral.png, frontal.png, cavity_lateral.png, cavity_oblique.png (when a
// cavity is given), sections.png and area_function.png (when sections are given). Returns the files written.
// Each plot's section pointer must be valid. InputError for an unwritable folder.
std::vector<std::filesystem::path> write_standard_pictures(const Scene& scene, const TriMesh* cavity,
                                                           std::span<const SectionPlot> sections,
                                                           const std::filesystem::path& dir,
                                                           const StandardPicturesOptions& options = {});

}  // namespace vtrecon
