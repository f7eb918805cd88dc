// Cross-section plots, contact sheets and area-function plots: colours land where the geometry is.
#include <gtest/gtest.h>

#include <vtrecon/error.hpp>
#include <vtrecon/viewer_offscreen/plot_area_function.hpp>
#include <vtrecon/viewer_offscreen/plot_section.hpp>

#include "test_paths.hpp"

using namespace vtrecon;

namespace {

// A 20 x 10 mm air rectangle closed by a tongue cut below and a palate cut above, bridged on the right.
Section rectangle_section(int index, double s_mm, double scale = 1.0) {
  Section s;
  s.index = index;
  s.s = s_mm;
  SectionPolygon p;
  p.shape.outer = {{-10 * scale, -5 * scale}, {10 * scale, -5 * scale}, {10 * scale, 5 * scale}, {-10 * scale, 5 * scale}};
  p.shape.outer_labels = {0, kBridgeEdge, 1, 1};
  s.polygons.push_back(p);
  s.diagnostics.method = "CF";
  s.diagnostics.bridges.push_back({{10 * scale, -5 * scale}, {10 * scale, 5 * scale}, 0, 1, 10 * scale, ""});
  update_measures(s);
  return s;
}

SectionPlot plot_of(const Section& s) {
  SectionPlot p;
  p.section = &s;
  const double h = s.polygons[0].shape.outer[2].y();
  const double w = s.polygons[0].shape.outer[2].x();
  p.cuts.push_back({{{-w - 5, -h}, {w, -h}}, false, 0});
  p.cuts.push_back({{{w, h}, {-w - 5, h}}, false, 1});
  p.roles = {Role::tongue, Role::hard_palate};
  return p;
}

bool has_colour(const Image& img, Rgb8 c, int tol, int x0 = 0, int y0 = 0, int x1 = -1, int y1 = -1) {
  if (x1 < 0) x1 = img.width;
  if (y1 < 0) y1 = img.height;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const Rgb8 p = img.at(x, y);
      if (std::abs(p.r - c.r) <= tol && std::abs(p.g - c.g) <= tol && std::abs(p.b - c.b) <= tol) return true;
    }
  return false;
}

}  // namespace

TEST(PlotSection, DrawsRegionCutsAndBridges) {
  const Section s = rectangle_section(7, 42.0);
  ASSERT_NEAR(s.area, 200.0, 1e-9);
  PlotOptions o;
  o.width = 600;
  o.height = 400;
  o.legend = false;
  const Image img = plot_section(plot_of(s), o);
  ASSERT_EQ(img.width, 600);
  // Inside the air region: the cavity colour at 25 % over white.
  const Rgb c = palette::cavity;
  const Rgb8 tint = Rgb{0.75 + 0.25 * c.r, 0.75 + 0.25 * c.g, 0.75 + 0.25 * c.b}.to8();
  const Rgb8 centre = img.at(300, 200 + 40);  // below the seed cross, inside the rectangle
  EXPECT_NEAR(centre.r, tint.r, 2);
  EXPECT_NEAR(centre.g, tint.g, 2);
  EXPECT_NEAR(centre.b, tint.b, 2);
  // The tongue cut is the bottom edge, the palate the top edge, the bridge the right edge.
  EXPECT_TRUE(has_colour(img, role_color(Role::tongue).to8(), 3, 0, 200, 600, 400));
  EXPECT_FALSE(has_colour(img, role_color(Role::tongue).to8(), 3, 0, 0, 600, 190));
  EXPECT_TRUE(has_colour(img, role_color(Role::hard_palate).to8(), 3, 0, 0, 600, 200));
  EXPECT_TRUE(has_colour(img, palette::bridge.to8(), 3, 310, 0, 600, 400));
  EXPECT_FALSE(has_colour(img, palette::bridge.to8(), 3, 0, 0, 290, 400));
}

TEST(PlotSection, LegendAndBadInput) {
  const Section s = rectangle_section(3, 10.0);
  SectionPlot p = plot_of(s);
  p.names = {"tongue", "palate"};
  const Image img = plot_section(p, {});
  EXPECT_EQ(img.width, 900);
  write_png(img, test::scratch_dir("section_plot") / "section.png");
  // The legend column on the right shows role swatches.
  EXPECT_TRUE(has_colour(img, role_color(Role::tongue).to8(), 3, 650, 0, 900, 900));
  SectionPlot none;
  EXPECT_THROW(plot_section(none, {}), InputError);
  PlotOptions zero;
  zero.width = 0;
  EXPECT_THROW(plot_section(p, zero), InputError);
}

TEST(PlotSection, ContactSheetUsesOneScale) {
  std::vector<Section> sections;
  for (int i = 0; i < 5; ++i) sections.push_back(rectangle_section(i, 10.0 * i, 0.5 + 0.25 * i));
  std::vector<SectionPlot> plots;
  for (const Section& s : sections) plots.push_back(plot_of(s));
  const Image sheet = plot_contact_sheet(plots, 3, 200, 150);
  EXPECT_EQ(sheet.width, 600);
  write_png(sheet, test::scratch_dir("contact_sheet") / "sheet.png");
  EXPECT_GT(sheet.height, 300);  // two rows plus the legend strip
  // One scale: the smallest section's tongue cut is shorter in pixels than the largest's.
  auto span_of = [&](int tile) {
    const int x0 = (tile % 3) * 200, y0 = (tile / 3) * 150;
    int lo = 10000, hi = -1;
    const Rgb8 t = role_color(Role::tongue).to8();
    for (int y = y0; y < y0 + 150; ++y)
      for (int x = x0; x < x0 + 200; ++x)
        if (sheet.at(x, y) == t) lo = std::min(lo, x), hi = std::max(hi, x);
    return hi - lo;
  };
  EXPECT_LT(span_of(0), span_of(4));
  EXPECT_NEAR(static_cast<double>(span_of(4)) / span_of(0), (1.5 * 20 + 5) / (0.5 * 20 + 5), 0.2);
  EXPECT_THROW(plot_contact_sheet({}, 0), InputError);
  EXPECT_THROW(plot_contact_sheet(plots, 1, 4000, 4000), InputError);  // 5 rows of 4000 px
}

TEST(PlotAreaFunction, DrawsCurvesAndRejectsBadCurves) {
  std::vector<Section> sections;
  for (int i = 0; i < 20; ++i) {
    Section s = rectangle_section(i, 8.0 * i, 0.4 + 0.05 * i);
    sections.push_back(s);
  }
  const AreaCurve measured = area_curve_from_sections(sections);
  ASSERT_EQ(measured.s_mm.size(), 20u);
  EXPECT_NEAR(measured.area_mm2[0], 200.0 * 0.16, 1e-9);
  AreaCurve truth = measured;
  truth.label = "ground truth";
  for (double& a : truth.area_mm2) a *= 1.2;
  const Image img = plot_area_function(measured, &truth, {});
  EXPECT_EQ(img.width, 1000);
  EXPECT_TRUE(has_colour(img, palette::cavity.to8(), 3));
  EXPECT_TRUE(has_colour(img, palette::reference.to8(), 3));
  // Rising curve: the measured colour appears further up on the right than on the left.
  auto top_row = [&](int x0, int x1) {
    for (int y = 0; y < img.height; ++y)
      for (int x = x0; x < x1; ++x)
        if (img.at(x, y) == palette::cavity.to8()) return y;
    return img.height;
  };
  EXPECT_LT(top_row(800, 950), top_row(200, 300));
  AreaCurve bad = measured;
  bad.area_mm2.pop_back();
  EXPECT_THROW(plot_area_function(bad), InputError);
  AreaCurve nan = measured;
  nan.s_mm[3] = std::nan("");
  EXPECT_THROW(plot_area_function(nan), InputError);
  EXPECT_THROW(plot_area_function(AreaCurve{}), InputError);
  const auto dir = test::scratch_dir("area_plot");
  write_png(img, dir / "area.png");
  EXPECT_TRUE(std::filesystem::file_size(dir / "area.png") > 1000);
}
