#include <vtrecon/viewer_offscreen/render_surface_field.hpp>

#include "tick_step.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include <vtrecon/error.hpp>
#include <vtrecon/viewer_offscreen/render_meshes.hpp>

#include "cairo_image.hpp"

namespace vtrecon {

Rgb viridis(double t) {
  static constexpr std::array<std::uint32_t, 9> anchors = {0x440154, 0x472D7B, 0x3B528B, 0x2C728E, 0x21918C,
                                                           0x28AE80, 0x5EC962, 0xADDC30, 0xFDE725};
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  const double x = t * (anchors.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), anchors.size() - 2);
  const double u = x - i;
  const Rgb a = Rgb::from_hex(anchors[i]), b = Rgb::from_hex(anchors[i + 1]);
  return {a.r + u * (b.r - a.r), a.g + u * (b.g - a.g), a.b + u * (b.b - a.b)};
}

namespace {

void check_field(const TriMesh& s, const std::vector<double>& v) {
  if (s.num_faces() == 0) throw InputError("render_surface_field: surface '" + s.name + "' has no faces");
  if (static_cast<int>(v.size()) != s.num_vertices())
    throw InputError("render_surface_field: " + std::to_string(v.size()) + " values for " +
                     std::to_string(s.num_vertices()) + " vertices of '" + s.name + "'; expected one per vertex");
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError("render_surface_field: value " + std::to_string(i) + " of '" + s.name + "' is not finite");
}

using detail::tick_step;

// The colour bar in the right `bar_w` pixels of `image`: a gradient, a frame, ticks with values, the unit above.
void draw_colour_bar(Image& image, int bar_w, double lo, double hi, const std::string& unit) {
  cairo_surface_t* s = detail::make_surface(image.width, image.height, &image, "render_surface_field");
  cairo_t* cr = cairo_create(s);
  const double px = std::clamp(image.height / 40.0, 10.0, 26.0);
  const double x0 = image.width - bar_w + px, w = 1.6 * px;
  const double y0 = 3.5 * px, y1 = image.height - 2.5 * px;
  for (int y = static_cast<int>(y0); y < static_cast<int>(y1); ++y) {
    const Rgb c = viridis((y1 - y) / (y1 - y0));
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, x0, y, w, 1.0);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x0, y0, w, y1 - y0);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, px);
  const double step = tick_step(hi - lo, 5);
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    const double y = y1 - (v - lo) / (hi - lo) * (y1 - y0);
    cairo_move_to(cr, x0 + w, y);
    cairo_line_to(cr, x0 + w + 0.4 * px, y);
    cairo_stroke(cr);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", std::abs(v) < 1e-9 * step ? 0.0 : v);
    cairo_move_to(cr, x0 + w + 0.6 * px, y + 0.35 * px);
    cairo_show_text(cr, buf);
  }
  cairo_text_extents_t ext;
  cairo_text_extents(cr, unit.c_str(), &ext);
  cairo_move_to(cr, std::max(2.0, image.width - ext.x_advance - 0.5 * px), y0 - 1.2 * px);
  cairo_show_text(cr, unit.c_str());
  cairo_destroy(cr);
  image = detail::surface_to_image(s);
  cairo_surface_destroy(s);
}

}  // namespace

SurfaceFieldImage render_surface_field(const TriMesh& surface, const std::vector<double>& v,
                                       const SurfaceFieldOptions& o) {
  check_image_size(o.width, o.height, "render_surface_field");
  check_field(surface, v);
  SurfaceFieldImage out;
  out.value_min = std::isfinite(o.value_min) ? o.value_min : *std::min_element(v.begin(), v.end());
  out.value_max = std::isfinite(o.value_max) ? o.value_max : *std::max_element(v.begin(), v.end());
  if (!(out.value_max > out.value_min)) out.value_max = out.value_min + std::max(1.0, std::abs(out.value_min));

  MeshDraw d;
  d.mesh = &surface;
  d.face_colors.resize(surface.num_faces());
  for (int f = 0; f < surface.num_faces(); ++f) {
    const double m = (v[surface.F(f, 0)] + v[surface.F(f, 1)] + v[surface.F(f, 2)]) / 3.0;
    d.face_colors[f] = viridis((m - out.value_min) / (out.value_max - out.value_min));
  }
  RenderInput in;
  in.meshes.push_back(std::move(d));
  const int bar_w = std::clamp(o.width / 6, 120, 400);
  if (o.width - bar_w < 50) throw InputError("render_surface_field: width " + std::to_string(o.width) + " too small");
  // The title gets its own band above the picture (stamp_text's font is height / 28), so it never covers the mesh.
  const int title_h = o.title.empty() ? 0 : static_cast<int>(std::max(10.0, o.height / 28.0) * 2.2);
  RenderOptions ro;
  ro.width = o.width - bar_w;
  ro.height = o.height - title_h;
  if (ro.height < 50) throw InputError("render_surface_field: height " + std::to_string(o.height) + " too small");
  Eigen::AlignedBox3d box;
  for (int i = 0; i < surface.num_vertices(); ++i) box.extend(surface.V.row(i).transpose());
  const Camera cam = fit_camera(o.view, box, o.frame, static_cast<double>(ro.width) / ro.height);
  const Image mesh_image = render_meshes(in, cam, ro).image;

  out.image = Image(o.width, o.height);
  for (int y = 0; y < ro.height; ++y)
    std::copy_n(mesh_image.rgb.begin() + static_cast<long>(y) * ro.width * 3, ro.width * 3,
                out.image.rgb.begin() + static_cast<long>(y + title_h) * o.width * 3);
  draw_colour_bar(out.image, bar_w, out.value_min, out.value_max, o.unit);
  if (!o.title.empty()) stamp_text(out.image, o.title, Corner::top_left);
  return out;
}

}  // namespace vtrecon
