#include <vtrecon/viewer_offscreen/image.hpp>

#include <cairo.h>
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

#include "cairo_image.hpp"

namespace vtrecon {

Image::Image(int w, int h, Rgb fill) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3) {
  const Rgb8 c = fill.to8();
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = c.r;
    rgb[i + 1] = c.g;
    rgb[i + 2] = c.b;
  }
}

void check_image_size(int width, int height, const std::string& what) {
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide)
    throw InputError(what + ": image size " + std::to_string(width) + "x" + std::to_string(height) +
                     " is out of range; expected width and height between 1 and " + std::to_string(kMaxImageSide));
}

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

// libpng reports errors through longjmp by default; an error callback that throws would unwind through C frames,
// so errors are recorded and the png_ functions are left with longjmp to the setjmp below.
void write_png_file(const Image& image, std::FILE* f, const std::filesystem::path& path) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) throw RunError("write_png: libpng could not start for " + path.string());
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw RunError("write_png: libpng could not start for " + path.string());
  }
  std::vector<png_bytep> rows(image.height);
  for (int y = 0; y < image.height; ++y)
    rows[y] = const_cast<png_bytep>(image.rgb.data() + static_cast<std::size_t>(y) * image.width * 3);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw RunError("write_png: libpng failed while writing " + path.string() + " (disk full?)");
  }
  png_init_io(png, f);
  png_set_compression_level(png, 6);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
}

}  // namespace

void write_png(const Image& image, const std::filesystem::path& path) {
  check_image_size(image.width, image.height, "write_png " + path.string());
  if (image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw InputError("write_png " + path.string() + ": pixel buffer size does not match width x height x 3");
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError("write_png: output folder " + dir.string() + " does not exist (for " + path.string() + ")");
  if (std::filesystem::is_directory(path, ec))
    throw InputError("write_png: output path " + path.string() + " is a folder; expected a file name ending in .png");
  write_file_atomic_at(path, [&](const std::filesystem::path& tmp) {
    std::unique_ptr<std::FILE, FileCloser> f(std::fopen(tmp.c_str(), "wb"));
    if (!f)
      throw InputError("write_png: cannot write " + path.string() + ": " + std::strerror(errno) +
                       " (expected a writable folder)");
    write_png_file(image, f.get(), path);
    if (std::fflush(f.get()) != 0)
      throw RunError("write_png: cannot finish " + path.string() + ": " + std::strerror(errno));
  });
}

Image read_png(const std::filesystem::path& path) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw InputError("read_png: cannot read " + path.string() + " as PNG: " + img.message);
  img.format = PNG_FORMAT_RGB;
  if (img.width < 1 || img.height < 1 || img.width > kMaxImageSide || img.height > kMaxImageSide) {
    png_image_free(&img);
    throw InputError("read_png: " + path.string() + " has an image size out of range");
  }
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgb.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr)) {
    png_image_free(&img);
    throw InputError("read_png: cannot decode " + path.string() + ": " + img.message);
  }
  return out;
}

namespace detail {

cairo_surface_t* make_surface(int width, int height, const Image* image, const std::string& what) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    throw RunError(what + ": cairo could not allocate a " + std::to_string(width) + "x" + std::to_string(height) +
                   " surface");
  }
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    if (!image) {
      std::fill(row, row + width, 0xffffffffu);
      continue;
    }
    const std::uint8_t* src = image->rgb.data() + static_cast<std::size_t>(y) * width * 3;
    for (int x = 0; x < width; ++x)
      row[x] = 0xff000000u | (std::uint32_t(src[3 * x]) << 16) | (std::uint32_t(src[3 * x + 1]) << 8) | src[3 * x + 2];
  }
  cairo_surface_mark_dirty(s);
  return s;
}

Image surface_to_image(cairo_surface_t* s) {
  cairo_surface_flush(s);
  Image out;
  out.width = cairo_image_surface_get_width(s);
  out.height = cairo_image_surface_get_height(s);
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < out.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    std::uint8_t* dst = out.rgb.data() + static_cast<std::size_t>(y) * out.width * 3;
    for (int x = 0; x < out.width; ++x) {
      dst[3 * x] = (row[x] >> 16) & 0xff;
      dst[3 * x + 1] = (row[x] >> 8) & 0xff;
      dst[3 * x + 2] = row[x] & 0xff;
    }
  }
  return out;
}

void draw_axis_titles(cairo_t* cr, double left, double top, double pw, double ph, double height, double font,
                      const std::string& x_title, const std::string& y_title, const std::string& title) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, x_title.c_str(), &e);
  cairo_move_to(cr, left + pw / 2 - e.x_advance / 2, height - 0.6 * font);
  cairo_show_text(cr, x_title.c_str());
  cairo_text_extents(cr, y_title.c_str(), &e);
  cairo_save(cr);
  cairo_move_to(cr, 1.2 * font, top + ph / 2 + e.x_advance / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, y_title.c_str());
  cairo_restore(cr);
  cairo_set_font_size(cr, 1.2 * font);
  cairo_move_to(cr, left, 1.8 * font);
  cairo_show_text(cr, title.c_str());
  cairo_set_font_size(cr, font);
}

}  // namespace detail

void stamp_text(Image& image, const std::string& text, Corner corner, double font_px) {
  if (image.width < 1 || image.height < 1 || text.empty()) return;
  cairo_surface_t* s = detail::make_surface(image.width, image.height, &image, "stamp_text");
  cairo_t* cr = cairo_create(s);
  const double px = font_px > 0 ? font_px : std::max(10.0, image.height / 28.0);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, px);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  const double pad = px * 0.4;
  const double box_w = ext.x_advance + 2 * pad, box_h = px * 1.3 + pad;
  const bool right = corner == Corner::top_right || corner == Corner::bottom_right;
  const bool bottom = corner == Corner::bottom_left || corner == Corner::bottom_right;
  const double bx = right ? image.width - box_w - pad : pad;
  const double by = bottom ? image.height - box_h - pad : pad;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
  cairo_rectangle(cr, bx, by, box_w, box_h);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_move_to(cr, bx + pad, by + pad * 0.5 + px);
  cairo_show_text(cr, text.c_str());
  cairo_destroy(cr);
  image = detail::surface_to_image(s);
  cairo_surface_destroy(s);
}

}  // namespace vtrecon
