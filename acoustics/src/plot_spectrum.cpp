#include <vtrecon/acoustics/plot_spectrum.hpp>

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::acoustics {
namespace {

// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks over `range`.
double nice_step(double range, int target) {
  const double raw = range / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

const char* quantity_label(FormantQuantity q) {
  switch (q) {
    case FormantQuantity::u_lips: return "|U_lips / U_glottis| (dB)";
    case FormantQuantity::p_lips: return "|P_lips / U_glottis| (dB re 1 Pa s/m^3)";
    case FormantQuantity::p_radiated: return "|P_rad / U_glottis| (dB re 1 Pa s/m^3)";
  }
  return "";
}

}  // namespace

void plot_spectrum_png(const TransferFunction& tf, FormantQuantity quantity, const std::vector<Formant>& formants,
                       const std::filesystem::path& file, const SpectrumPlotOptions& o) {
  if (tf.frequency.size() < 2) throw InputError("spectrum plot: the transfer function has fewer than 2 points");
  if (o.width < 200 || o.height < 150 || o.width > 10000 || o.height > 10000)
    throw InputError("spectrum plot: size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                     "; expected 200..10000 x 150..10000 pixels");
  std::vector<double> db(tf.frequency.size());
  for (size_t i = 0; i < db.size(); ++i)
    db[i] = 20.0 * std::log10(std::max(std::abs(select(tf.response[i], quantity)), 1e-300));
  // Start the axis at 0 Hz when the grid starts near it, so that the axis reads naturally.
  const double f1 = tf.frequency.back();
  const double f0 = tf.frequency.front() <= 0.05 * f1 ? 0.0 : tf.frequency.front();
  const double ymax_data = *std::max_element(db.begin(), db.end());
  const double ystep = nice_step(o.dynamic_range, 6);
  const double ymax = std::ceil((ymax_data + 1.0) / ystep) * ystep;
  const double ymin = ymax - std::ceil(o.dynamic_range / ystep) * ystep;

  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, o.width, o.height);
  cairo_t* cr = cairo_create(surf);
  const double left = 80, right = 20, top = o.title.empty() ? 20 : 44, bottom = 60;
  const double pw = o.width - left - right, ph = o.height - top - bottom;
  auto X = [&](double f) { return left + (f - f0) / (f1 - f0) * pw; };
  auto Y = [&](double v) { return top + (ymax - std::clamp(v, ymin, ymax)) / (ymax - ymin) * ph; };

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);
  char buf[64];
  auto text_at = [&](const char* s, double x, double y, double ax, double ay) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, s, &e);
    cairo_move_to(cr, x - ax * e.width - e.x_bearing, y - ay * e.height - e.y_bearing);
    cairo_show_text(cr, s);
  };

  // Grid and ticks.
  const double xstep = nice_step(f1 - f0, 10);
  cairo_set_line_width(cr, 1.0);
  for (double f = std::ceil(f0 / xstep) * xstep; f <= f1 + 1e-9; f += xstep) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, X(f), top);
    cairo_line_to(cr, X(f), top + ph);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::snprintf(buf, sizeof buf, "%g", f);
    text_at(buf, X(f), top + ph + 6, 0.5, 0.0);
  }
  for (double v = ymin; v <= ymax + 1e-9; v += ystep) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, Y(v));
    cairo_line_to(cr, left + pw, Y(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::snprintf(buf, sizeof buf, "%g", v);
    text_at(buf, left - 6, Y(v), 1.0, 0.5);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_stroke(cr);
  text_at("frequency (Hz)", left + pw / 2, o.height - 22, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, 18, top + ph / 2);
  cairo_rotate(cr, -std::numbers::pi / 2);
  text_at(quantity_label(quantity), 0, 0, 0.5, 0.5);
  cairo_restore(cr);
  if (!o.title.empty()) {
    cairo_set_font_size(cr, 15);
    text_at(o.title.c_str(), left + pw / 2, 12, 0.5, 0.0);
    cairo_set_font_size(cr, 13);
  }

  // Formant markers under the curve.
  const double dashes[] = {5.0, 4.0};
  double label_end[4] = {-1e9, -1e9, -1e9, -1e9};  // right end of the last label on each of four rows
  for (size_t k = 0; k < formants.size(); ++k) {
    const double f = formants[k].frequency;
    if (f < f0 || f > f1) continue;
    cairo_set_source_rgb(cr, 0.8, 0.2, 0.1);
    cairo_set_dash(cr, dashes, 2, 0);
    cairo_move_to(cr, X(f), top);
    cairo_line_to(cr, X(f), top + ph);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    std::snprintf(buf, sizeof buf, "F%zu %.0f", k + 1, f);
    cairo_text_extents_t e;
    cairo_text_extents(cr, buf, &e);
    int row = 0;
    while (row < 3 && X(f) + 4 < label_end[row] + 4) ++row;  // close formants: next row down
    text_at(buf, X(f) + 4, top + 4 + row * 17, 0.0, 0.0);
    label_end[row] = X(f) + 4 + e.x_advance;
  }

  // The curve.
  cairo_set_source_rgb(cr, 0.1, 0.25, 0.7);
  cairo_set_line_width(cr, 1.8);
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_clip(cr);
  for (size_t i = 0; i < db.size(); ++i) {
    if (i == 0) cairo_move_to(cr, X(tf.frequency[i]), Y(db[i]));
    else cairo_line_to(cr, X(tf.frequency[i]), Y(db[i]));
  }
  cairo_stroke(cr);
  cairo_reset_clip(cr);

  cairo_destroy(cr);
  const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> owned(surf, cairo_surface_destroy);
  write_file_atomic_at(file, [&](const std::filesystem::path& tmp) {
    const cairo_status_t st = cairo_surface_write_to_png(surf, tmp.c_str());
    if (st != CAIRO_STATUS_SUCCESS) throw RunError(file.string() + ": cannot write PNG: " + cairo_status_to_string(st));
  });
}

}  // namespace vtrecon::acoustics
