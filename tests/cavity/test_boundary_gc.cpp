// GC on the thesis' 2D situations: gaps below 2*r_min_mm closed, side cavities above it found, holes and several
// polygons per plane, region within 0.5% of the exact area.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/error.hpp>

#include "test_boundary_shapes.hpp"

using namespace vtrecon;
using namespace vtrecon::test;

namespace {
GcOptions gc_options(Point2 c = {10, 10}, double r = 30) {
  GcOptions o;
  o.window.center = c;
  o.window.radius_mm = r;
  o.r_min_mm = 0.5;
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
  const Situation s = side_cavity(2.0);  // channel 2 mm > 2 * r_min_mm
  const Section sec = detect_boundary_gc(s.slice(), s.seed, gc_options({14, 10}, 30));
  ASSERT_FALSE(sec.diagnostics.leaked) << sec.diagnostics.message;
  ASSERT_EQ(sec.polygons.size(), 1u);
  EXPECT_NEAR(sec.area, s.expected_area, 0.005 * s.expected_area);  // 524
}

TEST(BoundaryGC, NarrowChannelClosedAndEnclosedCavitySeparate) {
  const Situation s = side_cavity(0.6);  // channel 0.6 mm < 2 * r_min_mm = 1 mm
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
  o.r_min_mm = 1.2;  // 2 * r_min_mm = 2.4 > 2 mm
  const Section sec = detect_boundary_gc(s.slice(), s.seed, o);
  ASSERT_EQ(sec.polygons.size(), 1u);
  EXPECT_NEAR(sec.area, 400.0, 0.005 * 400.0);
}

TEST(BoundaryGC, LeakReportsTheNarrowestPassage) {
  // The gap situation with r_min_mm small enough to pass the 0.5 mm slits: the leak is reported at a slit.
  const Situation s = gap();
  GcOptions o = gc_options();
  o.r_min_mm = 0.2;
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
  EXPECT_THROW(detect_boundary_gc(s.slice(), {0.2, 5}, gc_options()), RunError);     // no r_min_mm disk fits
  EXPECT_THROW(detect_boundary_gc(s.slice(), {100, 5}, gc_options()), InputError);   // outside the window
  GcOptions o = gc_options();
  o.r_min_mm = -1;
  EXPECT_THROW(detect_boundary_gc(s.slice(), s.seed, o), InputError);
  const Section empty = detect_boundary_gc(PlaneSlice{}, s.seed, gc_options());
  EXPECT_TRUE(empty.diagnostics.leaked);
  EXPECT_NE(empty.diagnostics.message.find("cuts no articulator"), std::string::npos);
  // seed in the air outside every cavity: leaks, reported
  const Section out = detect_boundary_gc(s.slice(), {30, 30}, gc_options({10, 10}, 40));
  EXPECT_TRUE(out.diagnostics.leaked);
  EXPECT_TRUE(out.polygons.empty());
}

// ---- Validity of GC's output on the default phantom ----------------------------------------------------------------
// Snapping the traced contour onto the articulators must never make rings cross: the branching loft triangulates
// the sections with exact predicates and rejects anything but simple, disjoint, correctly nested rings.

namespace {

double point_segment_distance(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

// 0 for a proper crossing, else the smallest endpoint-to-segment distance (independent of the library's helper).
double segment_distance(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  auto orient = [](const Point2& p, const Point2& q, const Point2& r) {
    return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
  };
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d), point_segment_distance(c, a, b),
                   point_segment_distance(d, a, b)});
}

// Empty when the section's rings are simple, disjoint, oriented and nested correctly; else what is wrong.
std::string section_defect(const Section& sec, double tol) {
  struct R {
    const Ring2* ring;
    int poly;
    bool hole;
  };
  std::vector<R> rings;
  for (size_t p = 0; p < sec.polygons.size(); ++p) {
    const PolygonWithHoles2& sh = sec.polygons[p].shape;
    if (sh.outer_labels.size() != sh.outer.size()) return "outer labels size";
    rings.push_back({&sh.outer, static_cast<int>(p), false});
    if (sh.hole_labels.size() != sh.holes.size()) return "hole label count";
    for (size_t h = 0; h < sh.holes.size(); ++h) {
      if (sh.hole_labels[h].size() != sh.holes[h].size()) return "hole labels size";
      rings.push_back({&sh.holes[h], static_cast<int>(p), true});
    }
  }
  for (size_t a = 0; a < rings.size(); ++a) {
    const Ring2& ra = *rings[a].ring;
    const int na = static_cast<int>(ra.size());
    if (na < 3) return "ring with fewer than 3 vertices";
    const double sa = signed_area(ra);
    if (rings[a].hole ? sa >= 0 : sa <= 0) return "ring orientation (outer CCW, holes CW expected)";
    for (size_t b = a; b < rings.size(); ++b) {
      const Ring2& rb = *rings[b].ring;
      const int nb = static_cast<int>(rb.size());
      for (int i = 0; i < na; ++i) {
        const Point2 &p0 = ra[i], &p1 = ra[(i + 1) % na];
        if ((p1 - p0).norm() <= tol) return "zero-length edge or repeated vertex";
        for (int j = (a == b ? i + 1 : 0); j < nb; ++j) {
          const Point2 &q0 = rb[j], &q1 = rb[(j + 1) % nb];
          if (std::max(p0.x(), p1.x()) + tol < std::min(q0.x(), q1.x()) ||
              std::max(q0.x(), q1.x()) + tol < std::min(p0.x(), p1.x()) ||
              std::max(p0.y(), p1.y()) + tol < std::min(q0.y(), q1.y()) ||
              std::max(q0.y(), q1.y()) + tol < std::min(p0.y(), p1.y()))
            continue;
          double d;
          if (a == b && j == (i + 1) % na)
            d = std::min(point_segment_distance(p0, q0, q1), point_segment_distance(q1, p0, p1));  // spike
          else if (a == b && i == (j + 1) % nb)
            d = std::min(point_segment_distance(q0, p0, p1), point_segment_distance(p1, q0, q1));
          else
            d = segment_distance(p0, p1, q0, q1);
          if (d <= tol) {
            std::ostringstream s;
            s << "edges touch or cross: ring " << a << " edge " << i << " (" << p0.transpose() << ") and ring " << b
              << " edge " << j << " (" << q0.transpose() << ")";
            return s.str();
          }
        }
      }
    }
  }
  // With no crossings, one vertex decides nesting: a hole inside its own outer, no ring of one polygon inside
  // another polygon's area.
  for (const R& r : rings) {
    const Point2& q = (*r.ring)[0];
    if (r.hole && !contains(sec.polygons[r.poly].shape.outer, q)) return "hole outside its outer ring";
    for (size_t p = 0; p < sec.polygons.size(); ++p) {
      if (static_cast<int>(p) == r.poly) continue;
      const PolygonWithHoles2& sh = sec.polygons[p].shape;
      bool in = contains(sh.outer, q);
      for (const Ring2& h : sh.holes) in = in && !contains(h, q);
      if (in) return "polygons overlap";
    }
  }
  return {};
}

}  // namespace

TEST(BoundaryGC, DefaultPhantomSectionsAreSimpleDisjointRings) {
  PhantomOptions po;
  po.branches = phantom_branch_names();
  po.gap_mm = 0.5;
  po.overlap_mm = 1.0;
  const PhantomResult ph = make_phantom(po);
  const EmbreeScene bvh = build_scene_bvh(ph.scene);
  // The pipeline's own planes (2 mm), and a second, offset set of planes to cut other places of the same tract.
  for (double spacing : {2.0, 1.3}) {
    SCOPED_TRACE("spacing " + std::to_string(spacing));
    ReconstructOptions ro;
    ro.loft = LoftMethod::none;
    ro.spacing_mm = spacing;
    const FrameResult fr = reconstruct_frame(ph.scene, bvh, ro);
    int reconstructed = 0, polygons = 0;
    for (const Section& sec : fr.sections) {
      if (sec.polygons.empty()) continue;
      ++reconstructed;
      polygons += static_cast<int>(sec.polygons.size());
      EXPECT_EQ(sec.diagnostics.message.find("not simple"), std::string::npos) << sec.diagnostics.message;
      const std::string defect = section_defect(sec, 1e-7);
      EXPECT_TRUE(defect.empty()) << "plane " << sec.index << " (s = " << sec.s << " mm): " << defect;
      // No thin antennas or notches: before the fix, snapping left 2-4 degree spikes here that made the branching
      // loft's walls intersect.
      for (const SectionPolygon& p : sec.polygons) {
        std::vector<const Ring2*> rs{&p.shape.outer};
        for (const Ring2& h : p.shape.holes) rs.push_back(&h);
        for (const Ring2* r : rs)
          for (size_t v = 0; v < r->size(); ++v) {
            const Point2 e1 = (*r)[(v + r->size() - 1) % r->size()] - (*r)[v], e2 = (*r)[(v + 1) % r->size()] - (*r)[v];
            const double deg = std::atan2(std::abs(e1.x() * e2.y() - e1.y() * e2.x()), e1.dot(e2)) * 180 / std::numbers::pi;
            EXPECT_GE(deg, 10.0) << "plane " << sec.index << " vertex " << (*r)[v].transpose();
          }
      }
    }
    EXPECT_GE(reconstructed, static_cast<int>(0.95 * fr.sections.size()));
    EXPECT_GT(polygons, reconstructed);  // the side branches appear as separate polygons in some planes
  }
}
