#include <vtrecon/acoustics/plot_transfer_comparison.hpp>

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <vtrecon/error.hpp>

#include "plot_canvas.hpp"

namespace vtrecon::acoustics {
namespace {

using detail::nice_step;
using detail::text_at;

double db_of(const TractResponse& r, FormantQuantity q) {
  return 20.0 * std::log10(std::max(std::abs(select(r, q)), 1e-300));
}

struct Frame {
  double left = 80, top = 44, pw = 0, ph = 0, f0 = 0, f1 = 1, ymin = 0, ymax = 1;
  double X(double f) const { return left + (f - f0) / (f1 - f0) * pw; }
  double Y(double v) const { return top + (ymax - std::clamp(v, ymin, ymax)) / (ymax - ymin) * ph; }
};

void axes(cairo_t* cr, const Frame& F, const SpectrumPlotOptions& o, const char* ylabel) {
  char buf[64];
  cairo_set_line_width(cr, 1.0);
  const double xs = nice_step(F.f1 - F.f0, 10), ys = nice_step(F.ymax - F.ymin, 6);
  for (double f = std::ceil(F.f0 / xs) * xs; f <= F.f1 + 1e-9; f += xs) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, F.X(f), F.top);
    cairo_line_to(cr, F.X(f), F.top + F.ph);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::snprintf(buf, sizeof buf, "%g", f);
    text_at(cr, buf, F.X(f), F.top + F.ph + 6, 0.5, 0.0);
  }
  for (double v = F.ymin; v <= F.ymax + 1e-9; v += ys) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, F.left, F.Y(v));
    cairo_line_to(cr, F.left + F.pw, F.Y(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::snprintf(buf, sizeof buf, "%g", v);
    text_at(cr, buf, F.left - 6, F.Y(v), 1.0, 0.5);
  }
  cairo_rectangle(cr, F.left, F.top, F.pw, F.ph);
  cairo_stroke(cr);
  text_at(cr, "frequency (Hz)", F.left + F.pw / 2, o.height - 22, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, 18, F.top + F.ph / 2);
  cairo_rotate(cr, -std::numbers::pi / 2);
  text_at(cr, ylabel, 0, 0, 0.5, 0.5);
  cairo_restore(cr);
  cairo_set_font_size(cr, 15);
  text_at(cr, o.title.c_str(), F.left + F.pw / 2, 12, 0.5, 0.0);
  cairo_set_font_size(cr, 13);
}

void curve(cairo_t* cr, const Frame& F, const TransferCurve& c, FormantQuantity q, int index) {
  cairo_set_source_rgb(cr, c.rgb[0], c.rgb[1], c.rgb[2]);
  cairo_save(cr);
  cairo_rectangle(cr, F.left, F.top, F.pw, F.ph);
  cairo_clip(cr);
  cairo_set_line_width(cr, 1.8);
  for (size_t i = 0; i < c.tf.frequency.size(); ++i) {
    const double x = F.X(c.tf.frequency[i]), y = F.Y(db_of(c.tf.response[i], q));
    if (i == 0) cairo_move_to(cr, x, y);
    else cairo_line_to(cr, x, y);
  }
  cairo_stroke(cr);
  cairo_set_line_width(cr, 2.5);
  for (double f : c.formants) {  // ticks along the bottom, one row per curve
    cairo_move_to(cr, F.X(f), F.top + F.ph - 4 - 14 * index);
    cairo_line_to(cr, F.X(f), F.top + F.ph - 14 - 14 * index);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
  cairo_move_to(cr, F.left + F.pw - 260, F.top + 18 + 18 * index);
  cairo_rel_line_to(cr, 30, 0);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text_at(cr, c.label.c_str(), F.left + F.pw - 222, F.top + 18 + 18 * index, 0.0, 0.5);
}

}  // namespace

void plot_transfer_comparison_png(const std::vector<TransferCurve>& curves, FormantQuantity q,
                                  const std::filesystem::path& file, const SpectrumPlotOptions& o) {
  if (curves.empty()) throw InputError("comparison plot: no curves");
  Frame F;
  F.f0 = 1e300;
  F.f1 = -1e300;
  double ymax = -1e300;
  for (const auto& c : curves) {
    if (c.tf.frequency.size() < 2) throw InputError("comparison plot: curve '" + c.label + "' has < 2 points");
    F.f0 = std::min(F.f0, c.tf.frequency.front());
    F.f1 = std::max(F.f1, c.tf.frequency.back());
    for (const auto& r : c.tf.response) ymax = std::max(ymax, db_of(r, q));
  }
  if (F.f0 <= 0.05 * F.f1) F.f0 = 0;
  const double ys = nice_step(o.dynamic_range, 6);
  F.ymax = std::ceil((ymax + 1.0) / ys) * ys;
  F.ymin = F.ymax - std::ceil(o.dynamic_range / ys) * ys;
  F.pw = o.width - F.left - 20;
  F.ph = o.height - F.top - 60;
  const detail::PlotCanvas canvas(o.width, o.height);
  axes(canvas.cr(), F, o, q == FormantQuantity::u_lips ? "|U_lips / U_glottis| (dB)" : "|H| (dB re 1 Pa s/m^3)");
  for (size_t k = 0; k < curves.size(); ++k) curve(canvas.cr(), F, curves[k], q, static_cast<int>(k));
  canvas.write_png(file);
}

}  // namespace vtrecon::acoustics
