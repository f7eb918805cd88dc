#include <vtrecon/viewer_offscreen/plot_area_function.hpp>

#include "tick_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <vtrecon/error.hpp>
#include <vtrecon/viewer_offscreen/palette.hpp>

#include "cairo_image.hpp"

namespace vtrecon {

AreaCurve area_curve_from_sections(std::span<const Section> sections, const std::string& label) {
  AreaCurve c;
  c.label = label;
  for (const Section& s : sections) {
    c.s_mm.push_back(s.s);
    c.area_mm2.push_back(s.area);
  }
  return c;
}

namespace {

void check_curve(const AreaCurve& c, const std::string& what) {
  if (c.s_mm.size() != c.area_mm2.size())
    throw InputError("plot_area_function: " + what + " has " + std::to_string(c.s_mm.size()) + " s values and " +
                     std::to_string(c.area_mm2.size()) + " areas; expected the same number");
  if (c.s_mm.empty()) throw InputError("plot_area_function: " + what + " is empty");
  for (std::size_t i = 0; i < c.s_mm.size(); ++i)
    if (!std::isfinite(c.s_mm[i]) || !std::isfinite(c.area_mm2[i]))
      throw InputError("plot_area_function: " + what + " point " + std::to_string(i) + " is not finite");
}

using detail::tick_step;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

// The plot's axes (s in mm, area in mm^2 or cm^2 scaled by yscale) and its place in the image.
struct PlotFrame {
  double yscale = 1, smin = 0, smax = 0, sstep = 0, astep = 0, atop = 0;
  double font_px = 0, left = 0, right = 0, top = 0, bottom = 0, pw = 0, ph = 0;
  double X(double s) const { return left + (s - smin) / (smax - smin) * pw; }
  double Y(double a) const { return top + ph - a / atop * ph; }
};

// Axis ranges rounded out to ticks over both curves (s from 0 at least), margins from the font size.
PlotFrame plot_frame(const AreaCurve& measured, const AreaCurve* reference, const AreaPlotOptions& o) {
  PlotFrame f;
  f.yscale = o.area_in_cm2 ? 0.01 : 1.0;
  double smin = *std::min_element(measured.s_mm.begin(), measured.s_mm.end());
  double smax = *std::max_element(measured.s_mm.begin(), measured.s_mm.end());
  double amax = *std::max_element(measured.area_mm2.begin(), measured.area_mm2.end()) * f.yscale;
  if (reference) {
    smin = std::min(smin, *std::min_element(reference->s_mm.begin(), reference->s_mm.end()));
    smax = std::max(smax, *std::max_element(reference->s_mm.begin(), reference->s_mm.end()));
    amax = std::max(amax, *std::max_element(reference->area_mm2.begin(), reference->area_mm2.end()) * f.yscale);
  }
  smin = std::min(smin, 0.0);
  if (smax - smin < 1e-9) smax = smin + 1.0;
  if (amax <= 0) amax = 1.0;
  f.sstep = tick_step(smax - smin, 8);
  f.astep = tick_step(amax * 1.05, 6);
  f.smin = std::floor(smin / f.sstep) * f.sstep;
  f.smax = std::ceil(smax / f.sstep) * f.sstep;
  f.atop = std::ceil(amax * 1.05 / f.astep) * f.astep;

  f.font_px = std::clamp(o.height / 32.0, 9.0, 28.0);
  f.left = 5.0 * f.font_px;
  f.right = 1.5 * f.font_px;
  f.top = 2.8 * f.font_px;
  f.bottom = 3.2 * f.font_px;
  f.pw = o.width - f.left - f.right;
  f.ph = o.height - f.top - f.bottom;
  if (f.pw < 10 || f.ph < 10)
    throw InputError("plot_area_function: size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     " leaves no room for the plot; expected at least about 200x150");
  return f;
}

// Grid lines with their tick labels, and the plot's box.
void draw_grid(cairo_t* cr, const PlotFrame& f) {
  cairo_set_line_width(cr, 1);
  for (double s = f.smin; s <= f.smax + 1e-9 * f.sstep; s += f.sstep) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, std::round(f.X(s)) + 0.5, f.top);
    cairo_line_to(cr, std::round(f.X(s)) + 0.5, f.top + f.ph);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_text_extents_t e;
    const std::string t = num(s);
    cairo_text_extents(cr, t.c_str(), &e);
    cairo_move_to(cr, f.X(s) - e.x_advance / 2, f.top + f.ph + 1.3 * f.font_px);
    cairo_show_text(cr, t.c_str());
  }
  for (double a = 0; a <= f.atop + 1e-9 * f.astep; a += f.astep) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, f.left, std::round(f.Y(a)) + 0.5);
    cairo_line_to(cr, f.left + f.pw, std::round(f.Y(a)) + 0.5);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_text_extents_t e;
    const std::string t = num(a);
    cairo_text_extents(cr, t.c_str(), &e);
    cairo_move_to(cr, f.left - e.x_advance - 0.4 * f.font_px, f.Y(a) + 0.35 * f.font_px);
    cairo_show_text(cr, t.c_str());
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, f.left + 0.5, f.top + 0.5, f.pw, f.ph);
  cairo_stroke(cr);
}

// Axis titles and the plot's title.
void draw_titles(cairo_t* cr, const PlotFrame& f, const AreaPlotOptions& o) {
  const std::string yl = o.area_in_cm2 ? "area (cm\u00b2)" : "area (mm\u00b2)";
  detail::draw_axis_titles(cr, f.left, f.top, f.pw, f.ph, o.height, f.font_px, "distance from the glottis s (mm)", yl,
                           o.title);
}

// One curve in order of s, clipped to the plot, optionally dashed and with a dot per point (up to 200 points).
void draw_curve(cairo_t* cr, const PlotFrame& f, const AreaCurve& c, Rgb col, bool dashed, bool dots) {
  std::vector<std::size_t> idx(c.s_mm.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return c.s_mm[a] < c.s_mm[b]; });
  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top, f.pw, f.ph);
  cairo_clip(cr);
  cairo_set_source_rgb(cr, col.r, col.g, col.b);
  cairo_set_line_width(cr, std::max(1.5, f.font_px / 7));
  if (dashed) {
    const double d[2] = {f.font_px * 0.5, f.font_px * 0.3};
    cairo_set_dash(cr, d, 2, 0);
  }
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const double x = f.X(c.s_mm[idx[k]]), y = f.Y(c.area_mm2[idx[k]] * f.yscale);
    if (k == 0)
      cairo_move_to(cr, x, y);
    else
      cairo_line_to(cr, x, y);
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  if (dots && idx.size() <= 200)
    for (std::size_t i : idx) {
      cairo_arc(cr, f.X(c.s_mm[i]), f.Y(c.area_mm2[i] * f.yscale), std::max(2.0, f.font_px / 6), 0, 2 * M_PI);
      cairo_fill(cr);
    }
  cairo_restore(cr);
}

// Legend, top right inside the plot.
void draw_legend(cairo_t* cr, const PlotFrame& f, const AreaCurve& measured, const AreaCurve* reference) {
  double y = f.top + 1.4 * f.font_px;
  const double x = f.left + f.pw - 14 * f.font_px;
  auto entry = [&](const std::string& label, Rgb col, bool dashed) {
    cairo_set_source_rgb(cr, col.r, col.g, col.b);
    cairo_set_line_width(cr, std::max(1.5, f.font_px / 7));
    if (dashed) {
      const double d[2] = {f.font_px * 0.5, f.font_px * 0.3};
      cairo_set_dash(cr, d, 2, 0);
    }
    cairo_move_to(cr, x, y - 0.35 * f.font_px);
    cairo_line_to(cr, x + 2 * f.font_px, y - 0.35 * f.font_px);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, x + 2.5 * f.font_px, y);
    cairo_show_text(cr, label.c_str());
    y += 1.4 * f.font_px;
  };
  entry(measured.label.empty() ? "measured" : measured.label, palette::cavity, false);
  if (reference) entry(reference->label.empty() ? "reference" : reference->label, palette::reference, true);
}

}  // namespace

Image plot_area_function(const AreaCurve& measured, const AreaCurve* reference, const AreaPlotOptions& o) {
  check_image_size(o.width, o.height, "plot_area_function");
  check_curve(measured, "curve '" + measured.label + "'");
  if (reference) check_curve(*reference, "reference '" + reference->label + "'");
  const PlotFrame f = plot_frame(measured, reference, o);
  cairo_surface_t* surf = detail::make_surface(o.width, o.height, nullptr, "plot_area_function");
  cairo_t* cr = cairo_create(surf);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, f.font_px);
  draw_grid(cr, f);
  draw_titles(cr, f, o);
  if (reference) draw_curve(cr, f, *reference, palette::reference, true, false);
  draw_curve(cr, f, measured, palette::cavity, false, true);
  draw_legend(cr, f, measured, reference);
  cairo_destroy(cr);
  Image img = detail::surface_to_image(surf);
  cairo_surface_destroy(surf);
  return img;
}

}  // namespace vtrecon
