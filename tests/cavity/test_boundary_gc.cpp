// GC on the thesis' 2D situations: gaps below 2*r_min closed, side cavities above it found, holes and several
// polygons per plane, region within 0.5% of the exact area.
#include <gtest/gtest.h>

#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/error.hpp>

#include "test_boundary_shapes.hpp"

using namespace vtrecon;
using namespace vtrecon::test;

namespace {
GcOptions gc_options(Point2 c = {10, 10}, double r = 30) {
  GcOptions o;
  o.window.center = c;
  o.window.radius = r;
  o.r_min = 0.5;
  return o;
}
}  // namespace

TEST(BoundaryGC, RecoversEveryThesisSituation) {
  struct Case {
    const char* name;
    Situation s;
  };
  for (const Case& c : {Case{"aligned", aligned()}, Case{"gap", gap()}, Case{"overlap", overlap()},
                        Case{"gap_and_overlap", gap_and_overlap()}, Case{"tails_and_slivers", tails_and_slivers()},
                        Case{"concave", concave_three_circles()}}) {
    SCOPED_TRACE(c.name);
    const Section sec = detect_boundary_gc(c.s.slice(), c.s.seed, gc_options());
    ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
    ASSERT_EQ(sec.polygons.size(), 1u);
    EXPECT_TRUE(sec.polygons[0].shape.holes.empty());
    EXPECT_NEAR(sec.area, c.s.expected_area, 0.005 * c.s.expected_area);
    EXPECT_GE(sec.diagnostics.disks, 3);
    EXPECT_EQ(sec.diagnostics.method, "GC");
    // no tails: the result stays inside the region's box (GB's tails reach 0.25 mm beyond it; a bridge end may
    // sit inside a tail's 0.05 mm mouth)
    for (const Point2& p : sec.polygons[0].shape.outer) {
      EXPECT_GT(p.x(), -0.1);
      EXPECT_LT(p.x(), 20.1);
    }
  }
}

TEST(BoundaryGC, ConcaveRegionNeedsSeveralCircles) {
  const Situation s = concave_three_circles();
  const Section sec = detect_boundary_gc(s.slice(), s.seed, gc_options());
  ASSERT_EQ(sec.polygons.size(), 1u);
  EXPECT_NEAR(sec.area, 204.0, 0.005 * 204.0);
  // both arms are reached
  const Eigen::AlignedBox2d b = [&] {
    Eigen::AlignedBox2d bb;
    for (const Point2& p : sec.polygons[0].shape.outer) bb.extend(p);
    return bb;
  }();
  EXPECT_NEAR(b.max().x(), 20.0, 0.05);
  EXPECT_NEAR(b.max().y(), 20.0, 0.05);
  // the 0.3 mm slit at (20, 0..0.3) is crossed by one straight bridge between the two articulators
  ASSERT_EQ(sec.diagnostics.bridges.size(), 1u);
  EXPECT_NEAR(sec.diagnostics.bridges[0].width, 0.3, 0.02);
  EXPECT_NEAR(sec.diagnostics.bridges[0].a.x(), 20.0, 1e-6);
}

TEST(BoundaryGC, GapBridgedStraightWithLabels) {
  const Situation s = gap();
  const Section sec = detect_boundary_gc(s.slice(), s.seed, gc_options());
  ASSERT_EQ(sec.polygons.size(), 1u);
  EXPECT_NEAR(sec.area, 400.0, 0.1);  // corners and gap mouths are snapped to the walls: 0.025%
  ASSERT_EQ(sec.diagnostics.bridges.size(), 2u);
  for (const GapBridge& b : sec.diagnostics.bridges) {
    EXPECT_NEAR(b.width, 0.5, 1e-6);
    EXPECT_NE(b.articulator_a, b.articulator_b);
  }
  // every non-bridge edge lies on the articulator it is labelled with
  const PolygonWithHoles2& p = sec.polygons[0].shape;
  for (size_t i = 0; i < p.outer.size(); ++i) {
    const Point2 m = 0.5 * (p.outer[i] + p.outer[(i + 1) % p.outer.size()]);
    if (p.outer_labels[i] == kBridgeEdge) continue;
    const bool on_lid = std::abs(m.y() - 20.0) < 1e-6;
    EXPECT_EQ(p.outer_labels[i], on_lid ? 1 : 0) << m.transpose();
  }
}

TEST(BoundaryGC, IslandGivesAPolygonWithAHole) {
  const Situation s = island();
  const Section sec = detect_boundary_gc(s.slice(), s.seed, gc_options());
  ASSERT_EQ(sec.polygons.size(), 1u);
  ASSERT_EQ(sec.polygons[0].shape.holes.size(), 1u);
  EXPECT_NEAR(sec.area, 384.0, 0.005 * 384.0);
  for (int l : sec.polygons[0].shape.hole_labels[0]) EXPECT_EQ(l, 2);
}

TEST(BoundaryGC, SideCavityThroughWideChannelIsFound) {
  const Situation s = side_cavity(2.0);  // channel 2 mm > 2 * r_min
  const Section sec = detect_boundary_gc(s.slice(), s.seed, gc_options({14, 10}, 30));
  ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
  ASSERT_EQ(sec.polygons.size(), 1u);
  EXPECT_NEAR(sec.area, s.expected_area, 0.005 * s.expected_area);  // 524
}

TEST(BoundaryGC, NarrowChannelClosedAndEnclosedCavitySeparate) {
  const Situation s = side_cavity(0.6);  // channel 0.6 mm < 2 * r_min = 1 mm
  GcOptions o = gc_options({14, 10}, 30);
  const Section main_only = detect_boundary_gc(s.slice(), s.seed, o);
  ASSERT_EQ(main_only.polygons.size(), 1u);
  EXPECT_NEAR(main_only.area, 400.0, 0.005 * 400.0);
  ASSERT_EQ(main_only.diagnostics.bridges.size(), 1u);
  EXPECT_NEAR(main_only.diagnostics.bridges[0].width, 0.6, 0.02);
  o.find_enclosed = true;
  const Section both = detect_boundary_gc(s.slice(), s.seed, o);
  ASSERT_EQ(both.polygons.size(), 2u);
  EXPECT_NEAR(both.polygons[0].area, 400.0, 0.005 * 400.0);
  EXPECT_NEAR(both.polygons[1].area, 120.0, 0.005 * 120.0);
  EXPECT_NEAR(both.polygons[1].centroid.x(), 25.0, 0.1);
}

TEST(BoundaryGC, LargerRminClosesTheWideChannelToo) {
  const Situation s = side_cavity(2.0);
  GcOptions o = gc_options({14, 10}, 30);
  o.r_min = 1.2;  // 2 * r_min = 2.4 > 2 mm
  const Section sec = detect_boundary_gc(s.slice(), s.seed, o);
  ASSERT_EQ(sec.polygons.size(), 1u);
  EXPECT_NEAR(sec.area, 400.0, 0.005 * 400.0);
}

TEST(BoundaryGC, LeakReportsTheNarrowestPassage) {
  // The gap situation with r_min small enough to pass the 0.5 mm slits: the leak is reported at a slit.
  const Situation s = gap();
  GcOptions o = gc_options();
  o.r_min = 0.2;
  const Section sec = detect_boundary_gc(s.slice(), s.seed, o);
  ASSERT_TRUE(sec.diagnostics.leaked);
  EXPECT_TRUE(sec.polygons.empty());
  const Point2 p = sec.diagnostics.leak_point;
  const double to_slit = std::min((p - Point2(0, 19.75)).norm(), (p - Point2(20, 19.75)).norm());
  EXPECT_LT(to_slit, 0.5) << p.transpose();
  EXPECT_NE(sec.diagnostics.message.find("narrowest point"), std::string::npos);
}

TEST(BoundaryGC, BadInput) {
  const Situation s = gap();
  EXPECT_THROW(detect_boundary_gc(s.slice(), {-1, 5}, gc_options()), RunError);      // inside the wall
  EXPECT_THROW(detect_boundary_gc(s.slice(), {0.2, 5}, gc_options()), RunError);     // no r_min disk fits
  EXPECT_THROW(detect_boundary_gc(s.slice(), {100, 5}, gc_options()), InputError);   // outside the window
  GcOptions o = gc_options();
  o.r_min = -1;
  EXPECT_THROW(detect_boundary_gc(s.slice(), s.seed, o), InputError);
  const Section empty = detect_boundary_gc(PlaneSlice{}, s.seed, gc_options());
  EXPECT_TRUE(empty.diagnostics.leaked);
  EXPECT_NE(empty.diagnostics.message.find("cuts no articulator"), std::string::npos);
  // seed in the air outside every cavity: leaks, reported
  const Section out = detect_boundary_gc(s.slice(), {30, 30}, gc_options({10, 10}, 40));
  EXPECT_TRUE(out.diagnostics.leaked);
  EXPECT_TRUE(out.polygons.empty());
}
