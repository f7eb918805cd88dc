#pragma once
// An 8-bit RGB raster (top row first) shared by the 3D renderer and the 2D plots, and its PNG file IO.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <vtrecon/viewer_offscreen/palette.hpp>

namespace vtrecon {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, row-major, top row first

  Image() = default;
  Image(int w, int h, Rgb fill = Rgb{1, 1, 1});
  Rgb8 at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

// Largest accepted side of any image we make. Larger requests are an InputError, not an allocation failure.
inline constexpr int kMaxImageSide = 8192;

// Throws InputError naming `what` unless 1 <= width, height <= kMaxImageSide.
void check_image_size(int width, int height, const std::string& what);

// Writes an 8-bit RGB PNG with fixed compression settings and no time chunk, so the same image gives the same bytes.
// Written to `<path>.tmp` and renamed. InputError when the folder is missing or not writable.
void write_png(const Image& image, const std::filesystem::path& path);
// Reads an 8-bit RGB or RGBA PNG (alpha dropped). InputError when unreadable or not a PNG.
Image read_png(const std::filesystem::path& path);

enum class Corner { top_left, top_right, bottom_left, bottom_right };
// Draws a line of text (cairo, sans, with a translucent backing box for legibility) in a corner of the image.
// `font_px` <= 0 picks a size from the image height.
void stamp_text(Image& image, const std::string& text, Corner corner = Corner::top_left, double font_px = 0.0);

}  // namespace vtrecon
