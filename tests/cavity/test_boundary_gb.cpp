// GB on the thesis' 2D situations: exact where the region is closed, a reported leak (never a result) where not.
#include <gtest/gtest.h>

#include <cmath>

#include <vtrecon/cavity/detect_boundary_gb.hpp>
#include <vtrecon/error.hpp>

#include "test_boundary_shapes.hpp"

using namespace vtrecon;
using namespace vtrecon::test;

namespace {
GbOptions window_around(Point2 c = {10, 10}, double r = 30) {
  GbOptions o;
  o.window.center = c;
  o.window.radius_mm = r;
  return o;
}
}  // namespace

TEST(BoundaryGB, AlignedRegionIsExactWithArticulatorLabels) {
  const Situation s = aligned();
  const Section sec = detect_boundary_gb(s.slice(), s.seed, window_around());
  ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
  ASSERT_EQ(sec.polygons.size(), 1u);
  EXPECT_NEAR(sec.area, 400.0, 1e-9);
  EXPECT_NEAR(sec.polygons[0].perimeter, 80.0, 1e-9);
  EXPECT_NEAR(sec.polygons[0].centroid.x(), 10.0, 1e-9);
  EXPECT_NEAR(sec.polygons[0].centroid.y(), 10.0, 1e-9);
  const PolygonWithHoles2& p = sec.polygons[0].shape;
  ASSERT_EQ(p.outer.size(), 4u);  // collinear split points merged
  ASSERT_EQ(p.outer_labels.size(), 4u);
  EXPECT_GT(signed_area(p.outer), 0.0);  // CCW
  for (size_t i = 0; i < p.outer.size(); ++i) {
    const Point2 m = 0.5 * (p.outer[i] + p.outer[(i + 1) % p.outer.size()]);
    EXPECT_EQ(p.outer_labels[i], std::abs(m.y() - 20.0) < 1e-9 ? 1 : 0) << "edge " << i;
  }
  EXPECT_EQ(sec.diagnostics.method, "GB");
}

TEST(BoundaryGB, OverlapIsHarmless) {
  const Situation s = overlap();
  const Section sec = detect_boundary_gb(s.slice(), s.seed, window_around());
  ASSERT_FALSE(sec.diagnostics.leaked);
  ASSERT_EQ(sec.polygons.size(), 1u);
  EXPECT_NEAR(sec.area, 400.0, 1e-9);
}

TEST(BoundaryGB, GapLeaksLoudly) {
  for (const Situation& s : {gap(), gap_and_overlap(), concave_three_circles()}) {
    const Section sec = detect_boundary_gb(s.slice(), s.seed, window_around());
    EXPECT_TRUE(sec.diagnostics.leaked);
    EXPECT_TRUE(sec.polygons.empty());
    EXPECT_EQ(sec.area, 0.0);
    EXPECT_NE(sec.diagnostics.message.find("window border"), std::string::npos) << sec.diagnostics.message;
    // the leak point is on the window border
    EXPECT_NEAR((sec.diagnostics.leak_point - Point2(10, 10)).norm(), 30.0, 0.1);
  }
}

TEST(BoundaryGB, TailsButNoSlivers) {
  // Only the seed's component is returned, so the closed lenses (slivers) never appear; the wedges that open into
  // the region (tails) do: GB's result reaches over the wall tops (x < 0).
  const Situation s = tails_and_slivers();
  const Section sec = detect_boundary_gb(s.slice(), s.seed, window_around());
  ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
  ASSERT_EQ(sec.polygons.size(), 1u);
  double min_x = 1e9;
  for (const Point2& p : sec.polygons[0].shape.outer) min_x = std::min(min_x, p.x());
  EXPECT_NEAR(min_x, -0.25, 1e-9);  // the tail ends at the first crossing
  // region + two tail triangles (0.25 x 0.05 / 2 each)
  EXPECT_NEAR(sec.area, 400.025 + 2 * 0.00625, 1e-9);
}

TEST(BoundaryGB, IslandGivesAHole) {
  const Situation s = island();
  const Section sec = detect_boundary_gb(s.slice(), s.seed, window_around());
  ASSERT_EQ(sec.polygons.size(), 1u);
  ASSERT_EQ(sec.polygons[0].shape.holes.size(), 1u);
  EXPECT_LT(signed_area(sec.polygons[0].shape.holes[0]), 0.0);  // CW
  EXPECT_NEAR(sec.area, 384.0, 1e-9);
  for (int l : sec.polygons[0].shape.hole_labels[0]) EXPECT_EQ(l, 2);
}

TEST(BoundaryGB, SquareWindowAndOpenChainNote) {
  Situation s = aligned();
  PlaneSlice slice = s.slice();
  slice.chains.push_back({{{5, 5}, {6, 6}}, false, 3});
  GbOptions o = window_around();
  o.window.square = true;
  const Section sec = detect_boundary_gb(slice, s.seed, o);
  EXPECT_NEAR(sec.area, 400.0, 1e-9);
  EXPECT_NE(sec.diagnostics.message.find("open chain"), std::string::npos);
}

TEST(BoundaryGB, BadInput) {
  const Situation s = aligned();
  // seed inside an articulator
  try {
    detect_boundary_gb(s.slice(), {-1, 10}, window_around());
    FAIL() << "no throw";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("inside articulator 0"), std::string::npos) << e.what();
  }
  // seed outside the window, non-finite seed, bad window
  EXPECT_THROW(detect_boundary_gb(s.slice(), {100, 10}, window_around()), InputError);
  EXPECT_THROW(detect_boundary_gb(s.slice(), {NAN, 10}, window_around()), InputError);
  EXPECT_THROW(detect_boundary_gb(s.slice(), s.seed, window_around({10, 10}, -1)), InputError);
  // seed in the air outside every cavity: a leak, not a result
  const Section out = detect_boundary_gb(s.slice(), {30, 30}, window_around({10, 10}, 40));
  EXPECT_TRUE(out.diagnostics.leaked);
  EXPECT_TRUE(out.polygons.empty());
  // a plane that misses all articulators
  const Section empty = detect_boundary_gb(PlaneSlice{}, s.seed, window_around());
  EXPECT_TRUE(empty.diagnostics.leaked);
  EXPECT_NE(empty.diagnostics.message.find("cuts no closed articulator"), std::string::npos);
  // a negative articulator index is rejected with the field named
  PlaneSlice bad = s.slice();
  bad.chains[0].articulator = -4;
  try {
    detect_boundary_gb(bad, s.seed, window_around());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("chains[0].articulator"), std::string::npos);
  }
}
