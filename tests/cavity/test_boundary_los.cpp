// LoS on the thesis' 2D situations extruded into prisms, cast in the mid-plane: escaped rays recognised and bridged,
// region within 0.5% of the exact area, edges labelled by the articulator hit.
#include <gtest/gtest.h>

#include <vtrecon/cavity/detect_boundary_los.hpp>
#include <vtrecon/error.hpp>

#include "test_boundary_shapes.hpp"

using namespace vtrecon;
using namespace vtrecon::test;

namespace {
Section run(const Situation& s, const Plane& plane = {}, LosOptions o = {}) {
  PrismScene prisms(s);
  EmbreeScene scene(prisms.views);
  return detect_boundary_los(scene, plane, s.seed, o);
}
}  // namespace

TEST(BoundaryLoS, RecoversStarShapedThesisSituations) {
  struct Case {
    const char* name;
    Situation s;
    bool bridged;
  };
  for (const Case& c : {Case{"aligned", aligned(), false}, Case{"gap", gap(), true}, Case{"overlap", overlap(), false},
                        Case{"gap_and_overlap", gap_and_overlap(), false},
                        Case{"tails_and_slivers", tails_and_slivers(), false},
                        Case{"concave", concave_three_circles(), true}}) {  // its 0.3 mm slit is entered at a grazing angle: closed by max_gap
    SCOPED_TRACE(c.name);
    const Section sec = run(c.s);
    ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
    ASSERT_EQ(sec.polygons.size(), 1u);
    EXPECT_NEAR(sec.area, c.s.expected_area, 0.005 * c.s.expected_area);
    EXPECT_EQ(sec.diagnostics.rays_cast, 1024);
    EXPECT_EQ(sec.diagnostics.rays_bridged > 0, c.bridged) << sec.diagnostics.rays_bridged;
    EXPECT_EQ(sec.diagnostics.method, "LoS");
  }
}

TEST(BoundaryLoS, EscapedRaysThroughGapAreBridged) {
  const Situation s = gap();
  const Section sec = run(s);
  ASSERT_EQ(sec.polygons.size(), 1u);
  // two gaps, each bridged once, between the wall (0) and the lid (1)
  ASSERT_EQ(sec.diagnostics.bridges.size(), 2u);
  for (const GapBridge& b : sec.diagnostics.bridges) {
    EXPECT_LT(b.width, 0.8);
    EXPECT_NEAR(std::max(b.a.y(), b.b.y()), 20.0, 0.1);
  }
  // labels: points on the lid (y = 20, x in 0..20) carry 1, others 0, except the bridges
  const PolygonWithHoles2& p = sec.polygons[0].shape;
  int lid = 0, wall = 0;
  for (size_t i = 0; i < p.outer.size(); ++i) {
    const Point2 m = 0.5 * (p.outer[i] + p.outer[(i + 1) % p.outer.size()]);
    if (p.outer_labels[i] == kBridgeEdge) continue;
    if (std::abs(m.y() - 20) < 1e-6) {
      EXPECT_EQ(p.outer_labels[i], 1);
      ++lid;
    } else {
      EXPECT_EQ(p.outer_labels[i], 0);
      ++wall;
    }
  }
  EXPECT_GT(lid, 0);
  EXPECT_GT(wall, 0);
}

TEST(BoundaryLoS, DiscontinuousRaysBehindGapAreBridged) {
  // Behind the left gap there is a far wall: the rays through the slit hit it (no escape) but their distance jumps
  // up and back down, so they are recognised and bridged like escaped rays.
  Situation s = gap();
  s.add(rect(-12, 10, -10, 40), 2);
  const Section sec = run(s);
  ASSERT_FALSE(sec.diagnostics.leaked);
  EXPECT_GT(sec.diagnostics.rays_bridged, 0);
  EXPECT_NEAR(sec.area, 400.0, 0.005 * 400.0);
  for (const Point2& p : sec.polygons[0].shape.outer) EXPECT_GT(p.x(), -1e-6);
  for (int l : sec.polygons[0].shape.outer_labels) EXPECT_NE(l, 2);  // the far wall is not part of the boundary
}

TEST(BoundaryLoS, TiltedAndMovedPlane) {
  // The same prisms seen through a plane frame rotated in-plane and shifted: areas do not change.
  const Situation s = gap();
  const Plane plane = Plane::from_normal({0, 0, 0}, {0, 0, 1}, {1, 1, 0});
  const Point2 view = plane.to_2d({10, 10, 0});
  PrismScene prisms(s);
  EmbreeScene scene(prisms.views);
  const Section sec = detect_boundary_los(scene, plane, view, {});
  ASSERT_EQ(sec.polygons.size(), 1u);
  EXPECT_NEAR(sec.area, 400.0, 0.005 * 400.0);
}

TEST(BoundaryLoS, BadInput) {
  const Situation s = aligned();
  PrismScene prisms(s);
  EmbreeScene scene(prisms.views);
  // a plane that misses all articulators
  Plane above;
  above.origin = {0, 0, 100};
  const Section miss = detect_boundary_los(scene, above, {10, 10}, {});
  EXPECT_TRUE(miss.diagnostics.leaked);
  EXPECT_TRUE(miss.polygons.empty());
  EXPECT_NE(miss.diagnostics.message.find("cuts no articulator"), std::string::npos);
  // a view point outside every cavity: most rays escape
  const Section out = detect_boundary_los(scene, Plane{}, {40, 40}, {});
  EXPECT_TRUE(out.diagnostics.leaked);
  EXPECT_TRUE(out.polygons.empty());
  // a view point inside the lid
  EXPECT_THROW(detect_boundary_los(scene, Plane{}, {10, 21}, {}), RunError);
  LosOptions o;
  o.rays = 2;
  EXPECT_THROW(detect_boundary_los(scene, Plane{}, {10, 10}, o), InputError);
  EXPECT_THROW(detect_boundary_los(scene, Plane{}, {NAN, 10}, {}), InputError);
}
