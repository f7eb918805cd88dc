// Leak sealing (detect_boundary_sealed) and 3D clearances in GC, on extruded and sheared prisms whose exact answer is
// known: a missing wall closed by the chord between its ends, an outside pocket behind a slit left out, a seam
// cut at a grazing angle never entered, a passage wider than max_bridge_mm reported with its width.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_boundary_shapes.hpp"
#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/cavity/detect_boundary_sealed.hpp>

using namespace vtrecon;
using namespace vtrecon::test;

namespace {

// Prisms over the rings, sheared: a ring vertex (x, y) sits at (x, y + shear * z, z) for z = -5, 5. The cut by
// z = 0 is the rings themselves; every wall not parallel to y then meets that plane at atan(1 / shear).
struct ShearedScene {
  std::vector<std::vector<double>> V;
  std::vector<std::vector<int>> F;
  std::vector<MeshView> views;
  ShearedScene(const Situation& s, double shear) {
    const int na = *std::max_element(s.articulator.begin(), s.articulator.end()) + 1;
    V.resize(na);
    F.resize(na);
    for (size_t k = 0; k < s.rings.size(); ++k) {
      std::vector<double>& v = V[s.articulator[k]];
      std::vector<int>& f = F[s.articulator[k]];
      const Ring2& r = s.rings[k];
      const int base = static_cast<int>(v.size() / 3), n = static_cast<int>(r.size());
      for (const Point2& p : r) v.insert(v.end(), {p.x(), p.y() - 5.0 * shear, -5.0});
      for (const Point2& p : r) v.insert(v.end(), {p.x(), p.y() + 5.0 * shear, 5.0});
      for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        f.insert(f.end(), {base + i, base + j, base + n + j});
        f.insert(f.end(), {base + i, base + n + j, base + n + i});
      }
    }
    for (int a = 0; a < na; ++a)
      views.push_back({V[a].data(), static_cast<int>(V[a].size() / 3), F[a].data(), static_cast<int>(F[a].size() / 3)});
  }
};

GcOptions gc(double radius = 40) {
  GcOptions g;
  g.window = {{10, 10}, radius, false};
  g.clearance_3d = true;
  return g;
}

double bridge_length(const Section& s) {
  double len = 0;
  for (const SectionPolygon& p : s.polygons)
    for (size_t i = 0; i < p.shape.outer.size(); ++i)
      if (p.shape.outer_labels[i] == kBridgeEdge)
        len += (p.shape.outer[(i + 1) % p.shape.outer.size()] - p.shape.outer[i]).norm();
  return len;
}

// A U of walls (articulator 0), inner faces x = 0, x = 20, y = 0, up to y = 20, and no lid: one wall missing.
Situation open_u() {
  Situation s;
  s.add(u_shape(20), 0);
  return s;
}

}  // namespace

TEST(Sealed, MissingWallIsClosedByTheChordBetweenItsEnds) {
  const Situation s = open_u();
  const PrismScene prisms(s);
  const EmbreeScene scene(prisms.views);
  const Section plain = detect_boundary_gc(s.slice(), s.seed, gc(), scene);
  EXPECT_TRUE(plain.diagnostics.leaked);
  const Section sec = detect_boundary_sealed(s.slice(), s.seed, scene, gc());
  ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
  ASSERT_EQ(sec.polygons.size(), 1u);
  ASSERT_EQ(sec.diagnostics.seals.size(), 1u);
  // The chord from wall top to wall top: 20 mm across at y = 20, so the region is the 20 x 20 square.
  EXPECT_NEAR(sec.diagnostics.seals[0].width, 20.0, 0.3);
  EXPECT_NEAR(sec.area, 400.0, 6.0);
  EXPECT_NEAR(bridge_length(sec), 20.0, 0.5);
  EXPECT_NEAR(wall_fraction(sec), 60.0 / 80.0, 0.02);
}

TEST(Sealed, PassageWiderThanMaxBridgeIsReportedWithItsWidth) {
  const Situation s = open_u();
  const PrismScene prisms(s);
  const EmbreeScene scene(prisms.views);
  SealOptions o;
  o.max_bridge_mm = 15.0;
  const Section sec = detect_boundary_sealed(s.slice(), s.seed, scene, gc(), o);
  EXPECT_TRUE(sec.diagnostics.leaked);
  EXPECT_TRUE(sec.polygons.empty());
  EXPECT_NEAR(sec.diagnostics.leak_width, 20.0, 1.0);
  EXPECT_NE(sec.diagnostics.message.find("max_bridge_mm"), std::string::npos) << sec.diagnostics.message;
}

TEST(Sealed, OutsidePocketBehindASlitIsLeftOut) {
  // The square's right wall has a 1.5 mm slit (y = 9.25..10.75) into an outside pocket x = 22..30 that opens to
  // the window at its far end: the region must stop at the slit.
  Situation s;
  s.add(u_shape(20), 0);
  s.add(rect(-2, 20, 22, 22), 1);
  // Right wall replaced: the u_shape's right wall is x = 20..22; cut the slit by adding the pocket's walls and
  // making the u-shape's right wall two pieces.
  s.rings.clear();
  s.articulator.clear();
  s.add({{-2, -2}, {22, -2}, {22, 9.25}, {20, 9.25}, {20, 0}, {0, 0}, {0, 20}, {-2, 20}}, 0);
  s.add(rect(20, 10.75, 22, 20), 2);
  s.add(rect(-2, 20, 22, 22), 1);
  s.add(rect(22, 2, 30, 4), 3);    // pocket floor
  s.add(rect(22, 16, 30, 18), 3);  // pocket roof; the pocket is open at x = 30
  const PrismScene prisms(s);
  const EmbreeScene scene(prisms.views);
  const Section sec = detect_boundary_sealed(s.slice(), s.seed, scene, gc());
  ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
  ASSERT_GE(sec.diagnostics.seals.size(), 1u);
  for (const GapBridge& g : sec.diagnostics.seals) EXPECT_LT(g.width, 4.0);
  // The square (400) plus at most the slit's 2 x 1.5 mm stub: never the pocket's 8 x 12 mm.
  EXPECT_NEAR(sec.area, 400.0, 5.0);
}

TEST(Sealed, GrazingSeamIsNeverEnteredWithThreeDimensionalClearance) {
  // Closed square, but its right wall is two blocks 0.5 mm apart in 3D across a seam that meets the plane at 10
  // degrees (walls sheared by cot 10 deg along y): in the cut the seam looks 0.5 / sin 10 deg = 2.88 mm wide, wider
  // than 2 * r_min_mm, and leads outside.
  const double deg = std::numbers::pi / 180.0, shear = 1.0 / std::tan(10 * deg);
  const double w = 0.5 / std::sin(10 * deg);
  Situation s;
  s.add({{-2, -2}, {22, -2}, {22, 10 - w / 2}, {20, 10 - w / 2}, {20, 0}, {0, 0}, {0, 20}, {-2, 20}}, 0);
  s.add(rect(20, 10 + w / 2, 22, 20), 2);
  s.add(rect(-2, 20, 22, 22), 1);
  const ShearedScene sheared(s, shear);
  const EmbreeScene scene(sheared.views);
  // The seam's true width in 3D, measured by the scene itself at the seam's middle.
  EXPECT_NEAR(scene.closest_point({21, 10, 0}).distance, 0.25, 1e-6);
  GcOptions flat = gc();
  flat.clearance_3d = false;
  EXPECT_TRUE(detect_boundary_gc(s.slice(), s.seed, flat, scene).diagnostics.leaked);
  const Section sec = detect_boundary_gc(s.slice(), s.seed, gc(), scene);
  ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
  EXPECT_NEAR(sec.area, 400.0, 12.0);
}

namespace {

// The 20 x 20 square with a slit `width` wide through its 10 mm thick right wall (x = 20..30, centred on y = 10),
// open to the window at x = 30; everything turned by `deg` about the square's centre (the rule must not depend on
// the axes).
Situation square_with_slit(double width, double deg, bool closed_pocket) {
  const double a = deg * std::numbers::pi / 180.0;
  auto turn = [&](Ring2 r) {
    for (Point2& p : r) {
      const Point2 d = p - Point2(10, 10);
      p = Point2(10, 10) + Point2(std::cos(a) * d.x() - std::sin(a) * d.y(), std::sin(a) * d.x() + std::cos(a) * d.y());
    }
    return r;
  };
  const double lo = 10 - width / 2, hi = 10 + width / 2;
  Situation s;
  s.add(turn({{-2, -2}, {30, -2}, {30, lo}, {20, lo}, {20, 0}, {0, 0}, {0, 20}, {-2, 20}}), 0);
  s.add(turn(rect(20, hi, 30, 22)), 1);
  s.add(turn(rect(-2, 20, 20, 22)), 2);
  if (closed_pocket)  // a 12 x 8 mm pocket at the slit's far end, closed all round
    s.add(turn({{30, -2}, {44, -2}, {44, 22}, {30, 22}, {30, 14}, {42, 14}, {42, 6}, {30, 6}}), 3);
  const Point2 seed = Point2(5, 15) - Point2(10, 10);
  s.seed = Point2(10, 10) + Point2(std::cos(a) * seed.x() - std::sin(a) * seed.y(),
                                   std::sin(a) * seed.x() + std::cos(a) * seed.y());
  return s;
}

}  // namespace

TEST(Sealed, SlitIsSealedAtItsMouthNotAtItsFarEnd) {
  // Seen from an off-axis seed, the slit's view chord runs diagonally into it; the passage's neck is at its mouth.
  // Sealed at the far end the region would hold the slit too: 400 + 10 x 2 mm^2.
  for (double deg : {0.0, 37.0, 90.0}) {
    const Situation s = square_with_slit(2.0, deg, false);
    const PrismScene prisms(s);
    const EmbreeScene scene(prisms.views);
    const Section sec = detect_boundary_sealed(s.slice(), s.seed, scene, gc());
    ASSERT_FALSE(sec.diagnostics.leaked) << deg << ": " << sec.diagnostics.message;
    ASSERT_EQ(sec.diagnostics.seals.size(), 1u) << deg;
    EXPECT_EQ(sec.diagnostics.seals[0].kind, "neck") << deg;
    EXPECT_NEAR(sec.diagnostics.seals[0].width, 2.0, 0.3) << deg;
    EXPECT_LT(sec.area, 400.0 + 6.0) << deg;  // at most a stub of the slit's mouth
    EXPECT_GT(sec.area, 400.0 - 6.0) << deg;
  }
}

TEST(Sealed, PocketBehindANeckIsLeftOutOnlyWithThePocketRule) {
  // The slit now ends in a closed 12 x 8 mm pocket: nothing leaks, so no seal; GC's pocket rule leaves it out.
  const Situation s = square_with_slit(1.5, 23.0, true);
  const PrismScene prisms(s);
  const EmbreeScene scene(prisms.views);
  GcOptions g = gc();
  const Section taken = detect_boundary_gc(s.slice(), s.seed, g, scene);
  ASSERT_FALSE(taken.diagnostics.leaked) << taken.diagnostics.message;
  EXPECT_GT(taken.area, 400.0 + 0.8 * 96.0);  // square, slit and pocket
  g.pocket_neck_ratio = 0.5;
  const Section left = detect_boundary_gc(s.slice(), s.seed, g, scene);
  ASSERT_FALSE(left.diagnostics.leaked) << left.diagnostics.message;
  EXPECT_LT(left.area, 400.0 + 6.0);
  EXPECT_GT(left.area, 400.0 - 6.0);
  EXPECT_NE(left.diagnostics.message.find("pocket"), std::string::npos) << left.diagnostics.message;
}
