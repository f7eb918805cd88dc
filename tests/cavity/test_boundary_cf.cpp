// CF on the thesis' 2D situations: gaps closed by bridges, slivers filled, tails removed, region within 0.5%.
#include <gtest/gtest.h>

#include <vtrecon/cavity/detect_boundary_cf.hpp>
#include <vtrecon/error.hpp>

#include "test_boundary_shapes.hpp"

using namespace vtrecon;
using namespace vtrecon::test;

namespace {
CfOptions cf_options() {
  CfOptions o;
  o.window.center = {10, 10};
  o.window.radius_mm = 30;
  o.max_gap_mm = 1.0;
  return o;
}
Eigen::AlignedBox2d bbox(const Section& sec) {
  Eigen::AlignedBox2d b;
  for (const SectionPolygon& p : sec.polygons)
    for (const Point2& q : p.shape.outer) b.extend(q);
  return b;
}
}  // namespace

TEST(BoundaryCF, RecoversEveryThesisSituation) {
  struct Case {
    const char* name;
    Situation s;
    size_t bridges;
  };
  for (const Case& c : {Case{"aligned", aligned(), 0}, Case{"gap", gap(), 2}, Case{"overlap", overlap(), 0},
                        Case{"gap_and_overlap", gap_and_overlap(), 1}, Case{"tails_and_slivers", tails_and_slivers(), 2},
                        Case{"concave", concave_three_circles(), 1}, Case{"island", island(), 0}}) {
    SCOPED_TRACE(c.name);
    const Section sec = detect_boundary_cf(c.s.slice(), c.s.seed, cf_options());
    ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
    ASSERT_EQ(sec.polygons.size(), 1u);
    EXPECT_NEAR(sec.area, c.s.expected_area, 0.005 * c.s.expected_area);
    EXPECT_NEAR(sec.area, c.s.expected_area, 0.05);  // in fact much closer: the bridges are 0.04 mm wide
    EXPECT_EQ(sec.diagnostics.bridges.size(), c.bridges);
    EXPECT_EQ(sec.diagnostics.method, "CF");
  }
}

TEST(BoundaryCF, GapBridgesHavePositionAndWidth) {
  const Situation s = gap();
  const Section sec = detect_boundary_cf(s.slice(), s.seed, cf_options());
  ASSERT_EQ(sec.diagnostics.bridges.size(), 2u);
  for (const GapBridge& b : sec.diagnostics.bridges) {
    EXPECT_NEAR(b.width, 0.5, 1e-9);
    EXPECT_NEAR(std::min(b.a.y(), b.b.y()), 19.5, 1e-9);
    EXPECT_TRUE(std::abs(b.a.x()) < 1e-9 || std::abs(b.a.x() - 20) < 1e-9);
    EXPECT_NE(b.articulator_a, b.articulator_b);
  }
  // the region's boundary carries bridge labels across the gaps and articulator labels elsewhere
  int bridge_edges = 0;
  for (int l : sec.polygons[0].shape.outer_labels) bridge_edges += l == kBridgeEdge;
  EXPECT_GE(bridge_edges, 2);
}

TEST(BoundaryCF, TailsRemovedAndSliversFilled) {
  const Situation s = tails_and_slivers();
  const Section sec = detect_boundary_cf(s.slice(), s.seed, cf_options());
  ASSERT_EQ(sec.polygons.size(), 1u);
  const Eigen::AlignedBox2d b = bbox(sec);
  EXPECT_GT(b.min().x(), -0.05);  // GB reaches -0.25 here (the tail)
  EXPECT_LT(b.max().x(), 20.05);
  EXPECT_NE(sec.diagnostics.message.find("lens"), std::string::npos) << sec.diagnostics.message;
}

TEST(BoundaryCF, GapWiderThanMaxGapStillLeaks) {
  const Situation s = gap();
  CfOptions o = cf_options();
  o.max_gap_mm = 0.4;  // the gap is 0.5
  const Section sec = detect_boundary_cf(s.slice(), s.seed, o);
  EXPECT_TRUE(sec.diagnostics.leaked);
  EXPECT_TRUE(sec.polygons.empty());
}

TEST(BoundaryCF, OpenSheetActsAsWall) {
  // The lid of the gap situation replaced by an open sheet (a polyline) 0.3 mm above the wall tops.
  Situation s = gap();
  PlaneSlice slice;
  slice.chains.push_back({s.rings[0], true, 0});
  slice.chains.push_back({{{-1, 19.8}, {21, 19.8}}, false, 1});
  const Section sec = detect_boundary_cf(slice, s.seed, cf_options());
  ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
  // region under the sheet (minus its 0.01 mm half thickness): 20 x 19.79
  EXPECT_NEAR(sec.area, 20 * 19.79, 0.005 * 400);
}

TEST(BoundaryCF, BadInput) {
  const Situation s = gap();
  EXPECT_THROW(detect_boundary_cf(s.slice(), {-1, 5}, cf_options()), RunError);
  CfOptions o = cf_options();
  o.max_gap_mm = 0;
  EXPECT_THROW(detect_boundary_cf(s.slice(), s.seed, o), InputError);
  const Section empty = detect_boundary_cf(PlaneSlice{}, s.seed, cf_options());
  EXPECT_TRUE(empty.diagnostics.leaked);
}
