#pragma once
// Internal to acoustics: the cairo canvas the spectrum plots draw on, its PNG written atomically, and the tick step
// and anchored text they share (plot_spectrum.cpp, plot_transfer_comparison.cpp).
#include <cairo.h>

#include <filesystem>

namespace vtrecon::acoustics::detail {

// A width x height ARGB32 image painted white, with the plots' font selected: sans-serif, 13 px.
class PlotCanvas {
 public:
  PlotCanvas(int width, int height);  // RunError when cairo cannot make the image
  ~PlotCanvas();
  PlotCanvas(const PlotCanvas&) = delete;
  PlotCanvas& operator=(const PlotCanvas&) = delete;

  cairo_t* cr() const { return cr_; }
  // The image as a PNG, under "<file>.tmp" then renamed (write_file_atomic_at); RunError naming `file` on failure.
  void write_png(const std::filesystem::path& file) const;

 private:
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks over `range`.
double nice_step(double range, int target);

// Text anchored at (x, y): ax, ay are the fractions of its width and height left of and above the anchor.
void text_at(cairo_t* cr, const char* s, double x, double y, double ax, double ay);

}  // namespace vtrecon::acoustics::detail
