#pragma once
// Internal: conversions between Image (RGB8) and cairo RGB24 surfaces, shared by the plots and stamp_text, and the
// plots' axis titles.
#include <cairo.h>

#include <string>

#include <vtrecon/viewer_offscreen/image.hpp>

namespace vtrecon::detail {

// A new RGB24 surface of the image's size holding its pixels (or filled with `fill` when image is null).
// RunError when cairo cannot allocate it. The caller destroys it.
cairo_surface_t* make_surface(int width, int height, const Image* image, const std::string& what);
Image surface_to_image(cairo_surface_t* surface);

// A plot's x title centred under the plot box (left, top, pw x ph) of an image `height` tall, its y title rotated
// along the left edge, and its title above, at 1.2 times the font size (`font` px, which stays set afterwards).
void draw_axis_titles(cairo_t* cr, double left, double top, double pw, double ph, double height, double font,
                      const std::string& x_title, const std::string& y_title, const std::string& title);

}  // namespace vtrecon::detail
