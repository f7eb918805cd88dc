#include <vtrecon/acoustics/plot_spectrum.hpp>

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <vtrecon/error.hpp>

#include "plot_canvas.hpp"

namespace vtrecon::acoustics {
namespace {

using detail::nice_step;
using detail::text_at;

const char* quantity_label(FormantQuantity q) {
  switch (q) {
    case FormantQuantity::u_lips: return "|U_lips / U_glottis| (dB)";
    case FormantQuantity::p_lips: return "|P_lips / U_glottis| (dB re 1 Pa s/m^3)";
    case FormantQuantity::p_radiated: return "|P_rad / U_glottis| (dB re 1 Pa s/m^3)";
  }
  return "";
}

// The plot's axes (frequency in Hz, level in dB) and its place in the image.
struct SpectrumAxes {
  double f0 = 0, f1 = 0, ystep = 0, ymin = 0, ymax = 0;
  double left = 80, right = 20, top = 20, bottom = 60, pw = 0, ph = 0;
  double X(double f) const { return left + (f - f0) / (f1 - f0) * pw; }
  double Y(double v) const { return top + (ymax - std::clamp(v, ymin, ymax)) / (ymax - ymin) * ph; }
};

std::vector<double> response_db(const TransferFunction& tf, FormantQuantity quantity) {
  std::vector<double> db(tf.frequency.size());
  for (size_t i = 0; i < db.size(); ++i)
    db[i] = 20.0 * std::log10(std::max(std::abs(select(tf.response[i], quantity)), 1e-300));
  return db;
}

SpectrumAxes spectrum_axes(const TransferFunction& tf, const std::vector<double>& db, const SpectrumPlotOptions& o) {
  SpectrumAxes a;
  // Start the axis at 0 Hz when the grid starts near it, so that the axis reads naturally.
  a.f1 = tf.frequency.back();
  a.f0 = tf.frequency.front() <= 0.05 * a.f1 ? 0.0 : tf.frequency.front();
  const double ymax_data = *std::max_element(db.begin(), db.end());
  a.ystep = nice_step(o.dynamic_range, 6);
  a.ymax = std::ceil((ymax_data + 1.0) / a.ystep) * a.ystep;
  a.ymin = a.ymax - std::ceil(o.dynamic_range / a.ystep) * a.ystep;
  a.top = o.title.empty() ? 20 : 44;
  a.pw = o.width - a.left - a.right;
  a.ph = o.height - a.top - a.bottom;
  return a;
}

// Grid and ticks, the plot's box, the axis titles and the title.
void draw_axes(cairo_t* cr, const SpectrumAxes& a, FormantQuantity quantity, const SpectrumPlotOptions& o) {
  char buf[64];
  const double xstep = nice_step(a.f1 - a.f0, 10);
  cairo_set_line_width(cr, 1.0);
  for (double f = std::ceil(a.f0 / xstep) * xstep; f <= a.f1 + 1e-9; f += xstep) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, a.X(f), a.top);
    cairo_line_to(cr, a.X(f), a.top + a.ph);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::snprintf(buf, sizeof buf, "%g", f);
    text_at(cr, buf, a.X(f), a.top + a.ph + 6, 0.5, 0.0);
  }
  for (double v = a.ymin; v <= a.ymax + 1e-9; v += a.ystep) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, a.left, a.Y(v));
    cairo_line_to(cr, a.left + a.pw, a.Y(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::snprintf(buf, sizeof buf, "%g", v);
    text_at(cr, buf, a.left - 6, a.Y(v), 1.0, 0.5);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, a.left, a.top, a.pw, a.ph);
  cairo_stroke(cr);
  text_at(cr, "frequency (Hz)", a.left + a.pw / 2, o.height - 22, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, 18, a.top + a.ph / 2);
  cairo_rotate(cr, -std::numbers::pi / 2);
  text_at(cr, quantity_label(quantity), 0, 0, 0.5, 0.5);
  cairo_restore(cr);
  if (!o.title.empty()) {
    cairo_set_font_size(cr, 15);
    text_at(cr, o.title.c_str(), a.left + a.pw / 2, 12, 0.5, 0.0);
    cairo_set_font_size(cr, 13);
  }
}

// Formant markers under the curve: a dashed line and "Fk <Hz>", close formants' labels on the next row down.
void draw_formant_markers(cairo_t* cr, const SpectrumAxes& a, const std::vector<Formant>& formants) {
  char buf[64];
  const double dashes[] = {5.0, 4.0};
  double label_end[4] = {-1e9, -1e9, -1e9, -1e9};  // right end of the last label on each of four rows
  for (size_t k = 0; k < formants.size(); ++k) {
    const double f = formants[k].frequency;
    if (f < a.f0 || f > a.f1) continue;
    cairo_set_source_rgb(cr, 0.8, 0.2, 0.1);
    cairo_set_dash(cr, dashes, 2, 0);
    cairo_move_to(cr, a.X(f), a.top);
    cairo_line_to(cr, a.X(f), a.top + a.ph);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    std::snprintf(buf, sizeof buf, "F%zu %.0f", k + 1, f);
    cairo_text_extents_t e;
    cairo_text_extents(cr, buf, &e);
    int row = 0;
    while (row < 3 && a.X(f) + 4 < label_end[row] + 4) ++row;
    text_at(cr, buf, a.X(f) + 4, a.top + 4 + row * 17, 0.0, 0.0);
    label_end[row] = a.X(f) + 4 + e.x_advance;
  }
}

// The curve, clipped to the plot.
void draw_curve(cairo_t* cr, const SpectrumAxes& a, const TransferFunction& tf, const std::vector<double>& db) {
  cairo_set_source_rgb(cr, 0.1, 0.25, 0.7);
  cairo_set_line_width(cr, 1.8);
  cairo_rectangle(cr, a.left, a.top, a.pw, a.ph);
  cairo_clip(cr);
  for (size_t i = 0; i < db.size(); ++i) {
    if (i == 0)
      cairo_move_to(cr, a.X(tf.frequency[i]), a.Y(db[i]));
    else
      cairo_line_to(cr, a.X(tf.frequency[i]), a.Y(db[i]));
  }
  cairo_stroke(cr);
  cairo_reset_clip(cr);
}

}  // namespace

void plot_spectrum_png(const TransferFunction& tf, FormantQuantity quantity, const std::vector<Formant>& formants,
                       const std::filesystem::path& file, const SpectrumPlotOptions& o) {
  if (tf.frequency.size() < 2) throw InputError("spectrum plot: the transfer function has fewer than 2 points");
  if (o.width < 200 || o.height < 150 || o.width > 10000 || o.height > 10000)
    throw InputError("spectrum plot: size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     "; expected 200..10000 x 150..10000 pixels");
  const std::vector<double> db = response_db(tf, quantity);
  const SpectrumAxes axes = spectrum_axes(tf, db, o);

  const detail::PlotCanvas canvas(o.width, o.height);
  draw_axes(canvas.cr(), axes, quantity, o);
  draw_formant_markers(canvas.cr(), axes, formants);
  draw_curve(canvas.cr(), axes, tf, db);
  canvas.write_png(file);
}

}  // namespace vtrecon::acoustics
