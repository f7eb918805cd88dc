#pragma once
// Internal: conversions between Image (RGB8) and cairo RGB24 surfaces, shared by the plots and stamp_text.
#include <cairo.h>

#include <string>

#include <vtrecon/viewer_offscreen/image.hpp>

namespace vtrecon::detail {

// A new RGB24 surface of the image's size holding its pixels (or filled with `fill` when image is null).
// RunError when cairo cannot allocate it. The caller destroys it.
cairo_surface_t* make_surface(int width, int height, const Image* image, const std::string& what);
Image surface_to_image(cairo_surface_t* surface);

}  // namespace vtrecon::detail
