#include <vtrecon/viewer_offscreen/plot_section.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include <vtrecon/error.hpp>

#include "cairo_image.hpp"

namespace vtrecon {

namespace {

using Box2 = Eigen::AlignedBox2d;

Box2 plot_bounds(const SectionPlot& p) {
  Box2 b;
  for (const LabelledPolyline2& c : p.cuts)
    for (const Point2& q : c.points) b.extend(q);
  for (const SectionPolygon& sp : p.section->polygons) {
    for (const Point2& q : sp.shape.outer) b.extend(q);
    for (const Ring2& h : sp.shape.holes)
      for (const Point2& q : h) b.extend(q);
  }
  for (const GapBridge& g : p.section->diagnostics.bridges) {
    b.extend(g.a);
    b.extend(g.b);
  }
  if (b.isEmpty()) b = Box2(Point2(-10, -10), Point2(10, 10));
  if (b.sizes().maxCoeff() < 1e-6) b.extend(b.min() - Point2(5, 5)).extend(b.max() + Point2(5, 5));
  return b;
}

void set_rgb(cairo_t* cr, Rgb c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

Rgb articulator_color(const SectionPlot& p, int a) {
  if (a >= 0 && a < static_cast<int>(p.roles.size())) return role_color(p.roles[a]);
  return Rgb::from_hex(0x999999);
}

std::string articulator_name(const SectionPlot& p, int a) {
  if (a >= 0 && a < static_cast<int>(p.names.size()) && !p.names[a].empty()) return p.names[a];
  if (a >= 0 && a < static_cast<int>(p.roles.size())) return role_label(p.roles[a]);
  return "unlabelled";
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A "nice" scale-bar length (1, 2, 5 x 10^n mm) near a quarter of the visible width.
double nice_length(double mm) {
  const double p = std::pow(10.0, std::floor(std::log10(std::max(mm, 1e-6))));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= mm) return m * p;
  return p;
}

struct Frame2 {
  double x0, y0, w, h;  // pixel rectangle
  double mm_per_px;
  Point2 centre;        // plane coordinates at the rectangle's centre
  void map(const Point2& q, double& x, double& y) const {
    x = x0 + 0.5 * w + (q.x() - centre.x()) / mm_per_px;
    y = y0 + 0.5 * h - (q.y() - centre.y()) / mm_per_px;  // plane v up
  }
};

void ring_path(cairo_t* cr, const Frame2& f, const Ring2& r) {
  if (r.size() < 2) return;
  double x, y;
  f.map(r[0], x, y);
  cairo_move_to(cr, x, y);
  for (std::size_t i = 1; i < r.size(); ++i) {
    f.map(r[i], x, y);
    cairo_line_to(cr, x, y);
  }
  cairo_close_path(cr);
}

void draw_labelled_edges(cairo_t* cr, const Frame2& f, const Ring2& r, const std::vector<int>& labels, double lw) {
  if (labels.size() != r.size()) return;
  set_rgb(cr, palette::bridge);
  cairo_set_line_width(cr, 2.5 * lw);
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (labels[i] != kBridgeEdge) continue;
    double x0, y0, x1, y1;
    f.map(r[i], x0, y0);
    f.map(r[(i + 1) % r.size()], x1, y1);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    cairo_stroke(cr);
  }
}

// Air region: translucent fill (holes left open by the even-odd rule), then its outline.
void draw_air_region(cairo_t* cr, const Section& s, const Frame2& f, double lw) {
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  for (const SectionPolygon& sp : s.polygons) {
    cairo_new_path(cr);
    ring_path(cr, f, sp.shape.outer);
    for (const Ring2& h : sp.shape.holes) ring_path(cr, f, h);
    set_rgb(cr, palette::cavity, 0.25);
    cairo_fill_preserve(cr);
    set_rgb(cr, palette::cavity);
    cairo_set_line_width(cr, 1.5 * lw);
    cairo_stroke(cr);
  }
}

// Articulator cuts over the region, so where the boundary follows a wall the wall's colour shows.
void draw_cuts(cairo_t* cr, const SectionPlot& p, const Frame2& f, double lw) {
  for (const LabelledPolyline2& c : p.cuts) {
    if (c.points.size() < 2) continue;
    cairo_new_path(cr);
    double x, y;
    f.map(c.points[0], x, y);
    cairo_move_to(cr, x, y);
    for (std::size_t i = 1; i < c.points.size(); ++i) {
      f.map(c.points[i], x, y);
      cairo_line_to(cr, x, y);
    }
    if (c.closed) cairo_close_path(cr);
    set_rgb(cr, articulator_color(p, c.articulator));
    cairo_set_line_width(cr, 2.0 * lw);
    cairo_stroke(cr);
  }
}

// Bridge edges of the region's rings, then the bridges from the diagnostics: dashed, thick, with end dots.
void draw_bridges(cairo_t* cr, const Section& s, const Frame2& f, double lw) {
  for (const SectionPolygon& sp : s.polygons) {
    draw_labelled_edges(cr, f, sp.shape.outer, sp.shape.outer_labels, lw);
    for (std::size_t h = 0; h < sp.shape.holes.size() && h < sp.shape.hole_labels.size(); ++h)
      draw_labelled_edges(cr, f, sp.shape.holes[h], sp.shape.hole_labels[h], lw);
  }
  const double dash[2] = {4 * lw, 2.5 * lw};
  for (const GapBridge& g : s.diagnostics.bridges) {
    double x0, y0, x1, y1;
    f.map(g.a, x0, y0);
    f.map(g.b, x1, y1);
    set_rgb(cr, palette::bridge);
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 2.5 * lw);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_arc(cr, x0, y0, 2 * lw, 0, 2 * M_PI);
    cairo_fill(cr);
    cairo_arc(cr, x1, y1, 2 * lw, 0, 2 * M_PI);
    cairo_fill(cr);
  }
}

// Seed: a small black cross; a leaked plane's leak point: a cross labelled "leak".
void draw_markers(cairo_t* cr, const Section& s, const Frame2& f, double font_px, double lw) {
  {
    double x, y;
    f.map(s.seed, x, y);
    set_rgb(cr, palette::outline);
    cairo_set_line_width(cr, lw);
    const double r = 3 * lw;
    cairo_move_to(cr, x - r, y);
    cairo_line_to(cr, x + r, y);
    cairo_move_to(cr, x, y - r);
    cairo_line_to(cr, x, y + r);
    cairo_stroke(cr);
  }
  if (s.diagnostics.leaked) {
    double x, y;
    f.map(s.diagnostics.leak_point, x, y);
    set_rgb(cr, palette::bridge);
    cairo_set_line_width(cr, 2 * lw);
    const double r = 5 * lw;
    cairo_move_to(cr, x - r, y - r);
    cairo_line_to(cr, x + r, y + r);
    cairo_move_to(cr, x - r, y + r);
    cairo_line_to(cr, x + r, y - r);
    cairo_stroke(cr);
    cairo_move_to(cr, x + r * 1.2, y - r * 1.2);
    cairo_set_font_size(cr, font_px);
    cairo_show_text(cr, "leak");
  }
}

// Scale bar, bottom left.
void draw_scale_bar(cairo_t* cr, const Frame2& f, double font_px, double lw) {
  const double len_mm = nice_length(0.25 * f.w * f.mm_per_px);
  const double len_px = len_mm / f.mm_per_px;
  const double x = f.x0 + font_px, y = f.y0 + f.h - font_px;
  set_rgb(cr, palette::outline);
  cairo_set_line_width(cr, 1.5 * lw);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + len_px, y);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 0.8 * font_px);
  cairo_move_to(cr, x, y - 0.4 * font_px);
  cairo_show_text(cr, (fmt("%g", len_mm) + " mm").c_str());
}

// The section itself: cuts, air region, bridges, seed, leak, scale bar and a one-line title.
void draw_section(cairo_t* cr, const SectionPlot& p, const Frame2& f, double font_px, bool title) {
  const Section& s = *p.section;
  const double lw = std::max(1.0, font_px / 8.0);
  cairo_save(cr);
  cairo_rectangle(cr, f.x0, f.y0, f.w, f.h);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  draw_air_region(cr, s, f, lw);
  draw_cuts(cr, p, f, lw);
  draw_bridges(cr, s, f, lw);
  draw_markers(cr, s, f, font_px, lw);
  draw_scale_bar(cr, f, font_px, lw);
  if (title) {
    set_rgb(cr, palette::outline);
    cairo_set_font_size(cr, font_px);
    cairo_move_to(cr, f.x0 + 0.5 * font_px, f.y0 + 1.2 * font_px);
    char t[128];
    std::snprintf(t, sizeof t, "#%d  s=%.1f  A=%.1f%s", s.index, s.s, s.area, s.diagnostics.leaked ? "  LEAK" : "");
    cairo_show_text(cr, t);
  }
  cairo_restore(cr);
}

struct LegendEntry {
  std::string text;
  Rgb color;
  int kind;  // 0 line, 1 filled box, 2 dashed line, 3 text only
};

std::vector<LegendEntry> legend_entries(std::span<const SectionPlot> plots) {
  std::vector<LegendEntry> e;
  std::set<std::pair<std::string, std::uint32_t>> seen;
  for (const SectionPlot& p : plots)
    for (const LabelledPolyline2& c : p.cuts) {
      const Rgb col = articulator_color(p, c.articulator);
      const std::string name = articulator_name(p, c.articulator);
      const Rgb8 c8 = col.to8();
      if (seen.insert({name, (std::uint32_t(c8.r) << 16) | (c8.g << 8) | c8.b}).second) e.push_back({name, col, 0});
    }
  e.push_back({"air region", palette::cavity, 1});
  e.push_back({"gap bridge", palette::bridge, 2});
  return e;
}

void draw_legend_entry(cairo_t* cr, const LegendEntry& e, double x, double y, double font_px) {
  const double w = 1.6 * font_px;
  if (e.kind == 1) {
    set_rgb(cr, e.color, 0.25);
    cairo_rectangle(cr, x, y - 0.7 * font_px, w, 0.7 * font_px);
    cairo_fill_preserve(cr);
    set_rgb(cr, e.color);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
  } else if (e.kind == 0 || e.kind == 2) {
    set_rgb(cr, e.color);
    cairo_set_line_width(cr, std::max(2.0, font_px / 4));
    if (e.kind == 2) {
      const double dash[2] = {font_px / 3, font_px / 5};
      cairo_set_dash(cr, dash, 2, 0);
    }
    cairo_move_to(cr, x, y - 0.35 * font_px);
    cairo_line_to(cr, x + w, y - 0.35 * font_px);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  set_rgb(cr, palette::outline);
  cairo_set_font_size(cr, font_px);
  cairo_move_to(cr, x + (e.kind == 3 ? 0 : w + 0.5 * font_px), y);
  cairo_show_text(cr, e.text.c_str());
}

void begin(cairo_t* cr) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
}

}  // namespace

Image plot_section(const SectionPlot& p, const PlotOptions& o) {
  if (!p.section) throw InputError("plot_section: no section given");
  check_image_size(o.width, o.height, "plot_section");
  const double font_px = o.font_px > 0 ? o.font_px : std::clamp(o.height / 45.0, 9.0, 28.0);
  cairo_surface_t* surf = detail::make_surface(o.width, o.height, nullptr, "plot_section");
  cairo_t* cr = cairo_create(surf);
  begin(cr);
  const double legend_w = o.legend ? std::min(0.3 * o.width, 16.0 * font_px) : 0.0;
  Frame2 f{0, 0, o.width - legend_w, static_cast<double>(o.height), 1.0, Point2::Zero()};
  const Box2 b = plot_bounds(p);
  f.centre = b.center();
  f.mm_per_px = o.mm_per_px > 0 ? o.mm_per_px
                                : 1.1 * std::max(b.sizes().x() / std::max(f.w, 1.0), b.sizes().y() / f.h);
  draw_section(cr, p, f, font_px, !o.legend);
  if (o.legend) {
    const Section& s = *p.section;
    const double x = o.width - legend_w + 0.5 * font_px;
    double y = 1.6 * font_px;
    std::vector<LegendEntry> head = {{"plane " + std::to_string(s.index), palette::outline, 3},
                                     {"s = " + fmt("%.1f", s.s) + " mm", palette::outline, 3},
                                     {"area = " + fmt("%.1f", s.area) + " mm\u00b2", palette::outline, 3}};
    if (!s.diagnostics.method.empty()) head.push_back({"method " + s.diagnostics.method, palette::outline, 3});
    if (s.polygons.size() > 1) head.push_back({std::to_string(s.polygons.size()) + " regions", palette::outline, 3});
    if (!s.diagnostics.bridges.empty())
      head.push_back({std::to_string(s.diagnostics.bridges.size()) + " bridges", palette::outline, 3});
    if (s.diagnostics.leaked) head.push_back({"LEAKED", palette::bridge, 3});
    for (const LegendEntry& e : head) {
      draw_legend_entry(cr, e, x, y, font_px);
      y += 1.4 * font_px;
    }
    y += 0.6 * font_px;
    for (const LegendEntry& e : legend_entries(std::span<const SectionPlot>(&p, 1))) {
      draw_legend_entry(cr, e, x, y, font_px);
      y += 1.4 * font_px;
    }
  }
  cairo_destroy(cr);
  Image img = detail::surface_to_image(surf);
  cairo_surface_destroy(surf);
  return img;
}

Image plot_contact_sheet(std::span<const SectionPlot> plots, int columns, int tile_w, int tile_h) {
  if (plots.empty()) throw InputError("plot_contact_sheet: no sections given");
  for (std::size_t i = 0; i < plots.size(); ++i)
    if (!plots[i].section) throw InputError("plot_contact_sheet: plot " + std::to_string(i) + " has no section");
  check_image_size(tile_w, tile_h, "plot_contact_sheet tile");
  const int n = static_cast<int>(plots.size());
  if (columns <= 0) columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  columns = std::min(columns, n);
  const int rows = (n + columns - 1) / columns;
  const double font_px = std::clamp(tile_h / 22.0, 8.0, 20.0);
  const std::vector<LegendEntry> legend = legend_entries(plots);
  // Legend strip: entries flow left to right in rows of the sheet's width.
  const int width = columns * tile_w;
  const double entry_w = 10.0 * font_px;
  const int per_row = std::max(1, static_cast<int>(width / entry_w));
  const int legend_rows = (static_cast<int>(legend.size()) + per_row - 1) / per_row;
  const int legend_h = static_cast<int>(std::ceil((legend_rows + 0.8) * 1.5 * font_px));
  const long height = static_cast<long>(rows) * tile_h + legend_h;
  if (width > kMaxImageSide || height > kMaxImageSide)
    throw InputError("plot_contact_sheet: " + std::to_string(n) + " tiles of " + std::to_string(tile_w) + "x" +
                     std::to_string(tile_h) + " make a " + std::to_string(width) + "x" + std::to_string(height) +
                     " sheet; expected at most " + std::to_string(kMaxImageSide) + " per side (use smaller tiles)");
  // One scale for every tile, so section sizes compare at a glance; each tile centred on its own geometry.
  double mm_per_px = 0;
  for (const SectionPlot& p : plots) {
    const Box2 b = plot_bounds(p);
    mm_per_px = std::max({mm_per_px, 1.1 * b.sizes().x() / tile_w, 1.1 * b.sizes().y() / (tile_h - 1.5 * font_px)});
  }
  cairo_surface_t* surf = detail::make_surface(width, static_cast<int>(height), nullptr, "plot_contact_sheet");
  cairo_t* cr = cairo_create(surf);
  begin(cr);
  for (int i = 0; i < n; ++i) {
    const int cx = (i % columns) * tile_w, cy = (i / columns) * tile_h;
    Frame2 f{double(cx), double(cy), double(tile_w), double(tile_h), mm_per_px, plot_bounds(plots[i]).center()};
    draw_section(cr, plots[i], f, font_px, true);
    cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
    cairo_set_line_width(cr, 1);
    cairo_rectangle(cr, cx + 0.5, cy + 0.5, tile_w - 1, tile_h - 1);
    cairo_stroke(cr);
  }
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const int r = static_cast<int>(i) / per_row, c = static_cast<int>(i) % per_row;
    draw_legend_entry(cr, legend[i], 0.5 * font_px + c * entry_w, rows * tile_h + (r + 1.2) * 1.5 * font_px, font_px);
  }
  cairo_destroy(cr);
  Image img = detail::surface_to_image(surf);
  cairo_surface_destroy(surf);
  return img;
}

}  // namespace vtrecon
