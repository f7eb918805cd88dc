#include <vtrecon/viewer_offscreen/plot_time_series.hpp>

#include "tick_step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include <vtrecon/error.hpp>

#include "cairo_image.hpp"

namespace vtrecon {

namespace {

using detail::tick_step;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}

// Perceptually ordered colour ramp (dark blue -> green -> yellow), t in [0, 1].
Rgb ramp(double t) {
  static const double c[5][3] = {{0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38},
                                 {0.99, 0.91, 0.14}};
  t = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(t));
  const double a = t - i;
  return {c[i][0] * (1 - a) + c[i + 1][0] * a, c[i][1] * (1 - a) + c[i + 1][1] * a,
          c[i][2] * (1 - a) + c[i + 1][2] * a};
}

// Axes with ticks and titles; returns the plot rectangle. Coordinates mapped by X, Y set by the caller.
struct Axes {
  double left, top, pw, ph, font;
  double x0, x1, y0, y1;
  double X(double x) const { return left + (x - x0) / (x1 - x0) * pw; }
  double Y(double y) const { return top + ph - (y - y0) / (y1 - y0) * ph; }
};

Axes draw_axes(cairo_t* cr, int width, int height, double x0, double x1, double y0, double y1, double right_margin,
               const std::string& xl, const std::string& yl, const std::string& title) {
  Axes a;
  a.font = std::clamp(height / 32.0, 9.0, 28.0);
  a.left = 5.0 * a.font;
  a.top = 2.8 * a.font;
  a.pw = width - a.left - right_margin * a.font;
  a.ph = height - a.top - 3.2 * a.font;
  if (a.pw < 10 || a.ph < 10) throw InputError("plot: image too small for the axes (expected at least ~300x200)");
  a.x0 = x0, a.x1 = x1 > x0 ? x1 : x0 + 1, a.y0 = y0, a.y1 = y1 > y0 ? y1 : y0 + 1;
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, a.font);
  cairo_set_line_width(cr, 1);
  cairo_set_source_rgb(cr, 0, 0, 0);
  const double xs = tick_step(a.x1 - a.x0, 8), ys = tick_step(a.y1 - a.y0, 6);
  cairo_text_extents_t e;
  for (double x = std::ceil(a.x0 / xs) * xs; x <= a.x1 + 1e-9 * xs; x += xs) {
    const std::string t = num(x);
    cairo_text_extents(cr, t.c_str(), &e);
    cairo_move_to(cr, a.X(x) - e.x_advance / 2, a.top + a.ph + 1.3 * a.font);
    cairo_show_text(cr, t.c_str());
  }
  for (double y = std::ceil(a.y0 / ys) * ys; y <= a.y1 + 1e-9 * ys; y += ys) {
    const std::string t = num(y);
    cairo_text_extents(cr, t.c_str(), &e);
    cairo_move_to(cr, a.left - e.x_advance - 0.4 * a.font, a.Y(y) + 0.35 * a.font);
    cairo_show_text(cr, t.c_str());
  }
  detail::draw_axis_titles(cr, a.left, a.top, a.pw, a.ph, height, a.font, xl, yl, title);
  return a;
}

Image finish(cairo_surface_t* surf, cairo_t* cr) {
  cairo_destroy(cr);
  cairo_surface_flush(surf);
  Image img = detail::surface_to_image(surf);
  cairo_surface_destroy(surf);
  return img;
}

void check_frames(const AreaOverTime& d) {
  if (d.time_s.empty()) throw InputError("plot_area_heat_map: no frames");
  if (d.s_mm.size() != d.time_s.size() || d.area_mm2.size() != d.time_s.size())
    throw InputError("plot_area_heat_map: " + std::to_string(d.time_s.size()) + " times, " +
                     std::to_string(d.s_mm.size()) + " s rows, " + std::to_string(d.area_mm2.size()) +
                     " area rows; expected one of each per frame");
  for (size_t i = 0; i < d.time_s.size(); ++i) {
    if (d.s_mm[i].size() != d.area_mm2[i].size() || !std::isfinite(d.time_s[i]))
      throw InputError("plot_area_heat_map: frame " + std::to_string(i) + ": s and area differ in length or t not finite");
    for (size_t k = 0; k < d.s_mm[i].size(); ++k)
      if (!std::isfinite(d.s_mm[i][k]) || !std::isfinite(d.area_mm2[i][k]))
        throw InputError("plot_area_heat_map: frame " + std::to_string(i) + " value " + std::to_string(k) + " not finite");
  }
}

}  // namespace

Image plot_area_heat_map(const AreaOverTime& d, const TimeSeriesPlotOptions& o) {
  check_image_size(o.width, o.height, "plot_area_heat_map");
  check_frames(d);
  const size_t n = d.time_s.size();
  double smax = 1, amax = 1e-9;
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < d.s_mm[i].size(); ++k) {
      smax = std::max(smax, d.s_mm[i][k]);
      amax = std::max(amax, d.area_mm2[i][k]);
    }
  // Column i spans the midpoints to its neighbours in time.
  auto edge = [&](size_t i) {
    if (n == 1) return d.time_s[0] + (i == 0 ? -0.5 : 0.5);
    if (i == 0) return d.time_s[0] - 0.5 * (d.time_s[1] - d.time_s[0]);
    if (i == n) return d.time_s[n - 1] + 0.5 * (d.time_s[n - 1] - d.time_s[n - 2]);
    return 0.5 * (d.time_s[i - 1] + d.time_s[i]);
  };
  cairo_surface_t* surf = detail::make_surface(o.width, o.height, nullptr, "plot_area_heat_map");
  cairo_t* cr = cairo_create(surf);
  const Axes a = draw_axes(cr, o.width, o.height, edge(0), edge(n), 0, smax, 7.0, "time (s)",
                           "distance from the glottis s (mm)", o.title.empty() ? "Area function over time" : o.title);
  for (size_t i = 0; i < n; ++i) {
    const double xa = a.X(edge(i)), xb = a.X(edge(i + 1));
    if (d.s_mm[i].empty()) {
      cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
      cairo_rectangle(cr, xa, a.Y(smax), xb - xa, a.Y(0) - a.Y(smax));
      cairo_fill(cr);
      continue;
    }
    const auto& s = d.s_mm[i];
    for (size_t k = 0; k < s.size(); ++k) {
      const double lo = k == 0 ? s[0] : 0.5 * (s[k - 1] + s[k]);
      const double hi = k + 1 == s.size() ? s[k] : 0.5 * (s[k] + s[k + 1]);
      const Rgb c = ramp(d.area_mm2[i][k] / amax);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_rectangle(cr, xa, a.Y(hi), xb - xa + 0.5, a.Y(lo) - a.Y(hi) + 0.5);
      cairo_fill(cr);
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, a.left + 0.5, a.top + 0.5, a.pw, a.ph);
  cairo_stroke(cr);
  // Colour bar with its scale (mm^2).
  const double bx = a.left + a.pw + 1.2 * a.font, bw = 1.2 * a.font;
  for (int j = 0; j < 100; ++j) {
    const Rgb c = ramp((j + 0.5) / 100);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, bx, a.top + a.ph * (1 - (j + 1) / 100.0), bw, a.ph / 100 + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  const double st = tick_step(amax, 5);
  for (double v = 0; v <= amax + 1e-9; v += st) {
    cairo_move_to(cr, bx + bw + 0.3 * a.font, a.top + a.ph * (1 - v / amax) + 0.35 * a.font);
    cairo_show_text(cr, num(v).c_str());
  }
  cairo_move_to(cr, bx - 0.3 * a.font, a.top - 0.5 * a.font);
  cairo_show_text(cr, "mm\u00b2");
  return finish(surf, cr);
}

Image plot_formant_tracks(const std::vector<double>& t, const std::vector<std::vector<double>>& tracks,
                          const TimeSeriesPlotOptions& o) {
  check_image_size(o.width, o.height, "plot_formant_tracks");
  if (t.empty()) throw InputError("plot_formant_tracks: no frames");
  double fmax = 1000;
  for (const auto& tr : tracks) {
    if (tr.size() != t.size())
      throw InputError("plot_formant_tracks: a track has " + std::to_string(tr.size()) + " values for " +
                       std::to_string(t.size()) + " frames");
    for (double f : tr)
      if (std::isfinite(f)) fmax = std::max(fmax, f);
  }
  const double t0 = t.front(), t1 = t.size() > 1 ? t.back() : t0 + 1;
  cairo_surface_t* surf = detail::make_surface(o.width, o.height, nullptr, "plot_formant_tracks");
  cairo_t* cr = cairo_create(surf);
  const Axes a = draw_axes(cr, o.width, o.height, t0, t1, 0, std::ceil(fmax * 1.05 / 500) * 500, 1.5, "time (s)",
                           "frequency (Hz)", o.title.empty() ? "Formant tracks (1D model)" : o.title);
  static const Rgb colours[5] = {{0.85, 0.2, 0.15}, {0.15, 0.45, 0.8}, {0.2, 0.65, 0.25}, {0.6, 0.3, 0.7},
                                 {0.9, 0.55, 0.1}};
  for (size_t k = 0; k < tracks.size(); ++k) {
    const Rgb c = colours[k % 5];
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_set_line_width(cr, std::max(1.5, a.font / 7));
    bool pen = false;
    for (size_t i = 0; i < t.size(); ++i) {
      const double f = tracks[k][i];
      if (!std::isfinite(f)) {
        pen = false;
        continue;
      }
      if (pen) cairo_line_to(cr, a.X(t[i]), a.Y(f));
      else cairo_move_to(cr, a.X(t[i]), a.Y(f));
      pen = true;
    }
    cairo_stroke(cr);
    for (size_t i = 0; i < t.size(); ++i)
      if (std::isfinite(tracks[k][i])) {
        cairo_arc(cr, a.X(t[i]), a.Y(tracks[k][i]), std::max(2.0, a.font / 5), 0, 2 * M_PI);
        cairo_fill(cr);
      }
    const std::string label = "F" + std::to_string(k + 1);
    cairo_move_to(cr, a.left + a.pw - 3 * a.font, a.top + (1.3 + 1.2 * static_cast<double>(k)) * a.font);
    cairo_show_text(cr, label.c_str());
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, a.left + 0.5, a.top + 0.5, a.pw, a.ph);
  cairo_stroke(cr);
  return finish(surf, cr);
}

}  // namespace vtrecon
