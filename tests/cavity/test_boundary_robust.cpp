// Properties shared by the 2D methods: invariance under rigid motions of the plane coordinates, and no crash or
// hang on arbitrary (self-intersecting, degenerate, duplicated) chains: only InputError/RunError or a result.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <vtrecon/cavity/detect_boundary_cf.hpp>
#include <vtrecon/cavity/detect_boundary_gb.hpp>
#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/error.hpp>

#include "test_boundary_shapes.hpp"

using namespace vtrecon;
using namespace vtrecon::test;

namespace {
Situation moved(const Situation& s, double angle, const Point2& shift) {
  const Eigen::Rotation2Dd R(angle);
  Situation m = s;
  for (Ring2& r : m.rings)
    for (Point2& p : r) p = R * p + shift;
  m.seed = R * s.seed + shift;
  return m;
}
}  // namespace

TEST(BoundaryRobust, RigidMotionKeepsAreas) {
  for (const Situation& s0 : {gap_and_overlap(), concave_three_circles(), tails_and_slivers()}) {
    const Situation s1 = moved(s0, 0.64, {137.5, -52.25});
    CfOptions cf;
    cf.window.radius_mm = 30;
    GcOptions gc;
    gc.window.radius_mm = 30;
    cf.window.center = gc.window.center = {10, 10};
    const double a0 = detect_boundary_cf(s0.slice(), s0.seed, cf).area;
    const double g0 = detect_boundary_gc(s0.slice(), s0.seed, gc).area;
    cf.window.center = gc.window.center = Eigen::Rotation2Dd(0.64) * Point2(10, 10) + Point2(137.5, -52.25);
    const double a1 = detect_boundary_cf(s1.slice(), s1.seed, cf).area;
    const double g1 = detect_boundary_gc(s1.slice(), s1.seed, gc).area;
    EXPECT_NEAR(a1, a0, 1e-6 * a0);  // CF is exact up to the bridges' rounding
    EXPECT_NEAR(g1, s0.expected_area, 0.005 * s0.expected_area);
    EXPECT_NEAR(g0, s0.expected_area, 0.005 * s0.expected_area);
  }
}

TEST(BoundaryRobust, ArbitraryChainsNeverCrash) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> U(-10, 10);
  int results = 0, errors = 0, mismatches = 0;
  for (int trial = 0; trial < 40; ++trial) {
    PlaneSlice s;
    const int chains = 1 + trial % 4;
    for (int c = 0; c < chains; ++c) {
      SlicePolyline ch;
      const int n = 1 + static_cast<int>(rng() % 12);
      for (int i = 0; i < n; ++i) ch.points.push_back({U(rng), U(rng)});
      if (n > 2 && trial % 3 == 0) ch.points.push_back(ch.points[1]);  // repeated vertex
      if (n > 1 && trial % 5 == 0) ch.points[1] = ch.points[0];       // zero-length edge
      ch.closed = (rng() % 3) != 0;
      ch.articulator = static_cast<int>(rng() % 3);
      s.chains.push_back(ch);
    }
    const Point2 seed(U(rng) * 0.5, U(rng) * 0.5);
    GbOptions gb;
    gb.window.radius_mm = 15;
    CfOptions cf;
    cf.window.radius_mm = 15;
    GcOptions gc;
    gc.window.radius_mm = 15;
    gc.r_min_mm = 0.3;
    gc.find_enclosed = trial % 2 == 0;
    const double window_area = M_PI * 15 * 15;
    // One outcome of a run: its area and leak flag, or "RunError".
    auto outcome = [&](auto&& f) -> std::string {
      try {
        const Section sec = f();
        EXPECT_GE(sec.area, 0.0);
        EXPECT_LE(sec.area, window_area * 1.01);
        if (sec.diagnostics.leaked) {
          EXPECT_TRUE(sec.polygons.empty());
        }
        ++results;
        char text[64];
        std::snprintf(text, sizeof text, "%.17g %d %zu", sec.area, int(sec.diagnostics.leaked), sec.polygons.size());
        return text;
      } catch (const RunError&) {
        ++errors;
        return "RunError";
      }
    };
    // Each input twice: the outcome must not depend on anything but the input (no hidden state).
    auto check = [&](auto&& f) {
      const std::string first = outcome(f), second = outcome(f);
      if (first != second) ++mismatches;
    };
    check([&] { return detect_boundary_gb(s, seed, gb); });
    check([&] { return detect_boundary_cf(s, seed, cf); });
    check([&] { return detect_boundary_gc(s, seed, gc); });
  }
  EXPECT_GT(results, 120);  // most runs give a result or a reported leak; the rest a RunError (seed in a solid)
  EXPECT_EQ(mismatches, 0);  // the same input, the same outcome
}

#include <vtrecon/cavity/detect_boundary_los.hpp>
#include <vtrecon/geom/slice_mesh.hpp>

TEST(BoundaryRobust, SlicerOutputFeedsEveryMethod) {
  // The contract between slicing and boundary detection: the prisms cut by the mid-plane with slice_scene give the
  // chains GB/CF/GC consume; LoS casts in the same plane. All four agree on the region.
  const Situation s = gap_and_overlap();
  PrismScene prisms(s);
  EmbreeScene scene(prisms.views);
  const SliceResult cut = slice_scene(scene, Plane{});
  ASSERT_EQ(cut.slice.chains.size(), 2u);
  for (const SlicePolyline& c : cut.slice.chains) EXPECT_TRUE(c.closed);
  GbOptions gb;
  gb.window.center = {10, 10};
  gb.window.radius_mm = 30;
  CfOptions cf;
  cf.window = gb.window;
  GcOptions gc;
  gc.window = gb.window;
  EXPECT_TRUE(detect_boundary_gb(cut.slice, s.seed, gb).diagnostics.leaked);
  const double a_cf = detect_boundary_cf(cut.slice, s.seed, cf).area;
  const double a_gc = detect_boundary_gc(cut.slice, s.seed, gc).area;
  const double a_los = detect_boundary_los(scene, Plane{}, s.seed, {}).area;
  for (double a : {a_cf, a_gc, a_los}) EXPECT_NEAR(a, 400.0, 0.005 * 400.0);
}

TEST(BoundaryRobust, RingShapedArticulator) {
  // One articulator cut as a ring (outer chain CCW around the material, inner chain CW: the slicer's convention),
  // e.g. the lips around the mouth opening: the air inside the ring is not inside the articulator.
  PlaneSlice s;
  s.chains.push_back({rect(-2, -2, 22, 22), true, 0});
  Ring2 inner = rect(0, 0, 20, 20);
  std::reverse(inner.begin(), inner.end());
  s.chains.push_back({inner, true, 0});
  GbOptions gb;
  gb.window.center = {10, 10};
  gb.window.radius_mm = 30;
  CfOptions cf;
  cf.window = gb.window;
  GcOptions gc;
  gc.window = gb.window;
  gc.find_enclosed = true;
  EXPECT_NEAR(detect_boundary_gb(s, {10, 10}, gb).area, 400.0, 1e-9);
  EXPECT_NEAR(detect_boundary_cf(s, {10, 10}, cf).area, 400.0, 1e-9);
  const Section g = detect_boundary_gc(s, {10, 10}, gc);
  ASSERT_EQ(g.polygons.size(), 1u);
  EXPECT_NEAR(g.area, 400.0, 0.005 * 400);
  EXPECT_THROW(detect_boundary_gc(s, {-1, 10}, gc), RunError);  // in the ring's material
}
