#pragma once
// 2D cross-section plots (cairo): each articulator's cut in its role colour, the detected air region, the gap bridges
// highlighted, a legend with plane index, position and area; and a contact sheet of all planes at one scale.
#include <span>
#include <string>
#include <vector>

#include <vtrecon/cavity/section.hpp>
#include <vtrecon/mesh/scene.hpp>
#include <vtrecon/viewer_offscreen/image.hpp>

namespace vtrecon {

// One chain of a plane cut through one articulator, in that plane's coordinates (mm).
struct LabelledPolyline2 {
  std::vector<Point2> points;
  bool closed = false;
  int articulator = -1;  // index into SectionPlot::roles / names; -1 = unknown (drawn grey)
};

struct SectionPlot {
  const Section* section = nullptr;     // required; not owned
  std::vector<LabelledPolyline2> cuts;  // may be empty (then only the air region is drawn)
  std::vector<Role> roles;              // per articulator index: colour
  std::vector<std::string> names;       // per articulator index: legend text (empty: the role's name)
};

struct PlotOptions {
  int width = 900, height = 900;        // pixels, 1..kMaxImageSide
  bool legend = true;
  double mm_per_px = 0.0;               // 0: fit this plot's geometry; > 0: fixed scale (contact sheets)
  double font_px = 0.0;                 // 0: from the image size
};

// InputError when section is null or the size is bad.
Image plot_section(const SectionPlot& plot, const PlotOptions& options = {});

// A grid of `columns` (0: about square) tiles of tile_width x tile_height, every tile at the same mm-per-pixel scale
// (fitted to the largest section) with a scale bar, and one legend strip at the bottom.
Image plot_contact_sheet(std::span<const SectionPlot> plots, int columns = 0, int tile_width = 300,
                         int tile_height = 300);

}  // namespace vtrecon
