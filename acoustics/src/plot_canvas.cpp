#include "plot_canvas.hpp"

#include <cmath>
#include <string>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::acoustics::detail {

PlotCanvas::PlotCanvas(int width, int height) {
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface_);
    throw RunError("plot: cannot make a " + std::to_string(width) + "x" + std::to_string(height) + " image");
  }
  cr_ = cairo_create(surface_);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, 13);
}

PlotCanvas::~PlotCanvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void PlotCanvas::write_png(const std::filesystem::path& file) const {
  write_file_atomic_at(file, [&](const std::filesystem::path& tmp) {
    const cairo_status_t st = cairo_surface_write_to_png(surface_, tmp.c_str());
    if (st != CAIRO_STATUS_SUCCESS) throw RunError(file.string() + ": cannot write PNG: " + cairo_status_to_string(st));
  });
}

double nice_step(double range, int target) {
  const double raw = range / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

void text_at(cairo_t* cr, const char* s, double x, double y, double ax, double ay) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s, &e);
  cairo_move_to(cr, x - ax * e.width - e.x_bearing, y - ay * e.height - e.y_bearing);
  cairo_show_text(cr, s);
}

}  // namespace vtrecon::acoustics::detail
