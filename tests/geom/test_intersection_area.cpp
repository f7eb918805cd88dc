#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <limits>
#include <vtrecon/error.hpp>
#include <vtrecon/geom/intersection_area.hpp>

using namespace vtrecon;

namespace {

Ring2 rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }
PolygonWithHoles2 poly(Ring2 outer, std::vector<Ring2> holes = {}) {
  PolygonWithHoles2 p;
  p.outer = std::move(outer);
  p.holes = std::move(holes);
  return p;
}
Ring2 reversed(Ring2 r) { return Ring2(r.rbegin(), r.rend()); }

// A star-shaped polygon with n vertices and radii in [r0, r1] around c.
Ring2 star(std::mt19937& rng, const Point2& c, int n, double r0, double r1) {
  std::uniform_real_distribution<double> u(r0, r1);
  Ring2 r;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    r.push_back(c + u(rng) * Point2(std::cos(a), std::sin(a)));
  }
  return r;
}

// The intersection area by counting cell centres of a fine grid inside both (error ~ perimeter * h / 2 at most).
double grid_estimate(const PolygonWithHoles2& a, const PolygonWithHoles2& b, double lo, double hi, int n) {
  const double h = (hi - lo) / n;
  long count = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Point2 p(lo + (i + 0.5) * h, lo + (j + 0.5) * h);
      if (contains(a, p) && contains(b, p)) ++count;
    }
  return count * h * h;
}

}  // namespace

TEST(IntersectionArea, OverlappingSquares) {
  const auto a = poly(rect(0, 0, 1, 1)), b = poly(rect(0.5, 0.25, 1.5, 1.25));
  EXPECT_NEAR(intersection_area(a, b), 0.5 * 0.75, 1e-12);
  EXPECT_NEAR(intersection_area(b, a), 0.5 * 0.75, 1e-12);
}

TEST(IntersectionArea, DisjointContainedAndTouching) {
  const auto a = poly(rect(0, 0, 1, 1));
  EXPECT_EQ(intersection_area(a, poly(rect(2, 2, 3, 3))), 0.0);
  EXPECT_NEAR(intersection_area(a, poly(rect(0.2, 0.3, 0.6, 0.5))), 0.4 * 0.2, 1e-12);
  EXPECT_NEAR(intersection_area(poly(rect(0.2, 0.3, 0.6, 0.5)), a), 0.4 * 0.2, 1e-12);
  // Sharing an edge, running opposite ways: they touch, no area.
  EXPECT_NEAR(intersection_area(a, poly(rect(1, 0, 2, 1))), 0.0, 1e-12);
  // Sharing part of an edge and overlapping.
  EXPECT_NEAR(intersection_area(a, poly(rect(0, 0.5, 2, 2))), 0.5, 1e-12);
}

TEST(IntersectionArea, IdenticalPolygonsGiveTheirArea) {
  std::mt19937 rng(7);
  const auto a = poly(star(rng, {1, 2}, 40, 3, 5));
  EXPECT_NEAR(intersection_area(a, a), area(a), 1e-9 * area(a));
}

TEST(IntersectionArea, HolesAndOrientationDoNotMatter) {
  const auto ring_poly = poly(rect(0, 0, 4, 4), {reversed(rect(1, 1, 3, 3))});  // 16 - 4 = 12
  const auto bar = poly(rect(-1, 1.5, 5, 2.5));                                // 6 x 1, crosses the hole
  EXPECT_NEAR(intersection_area(ring_poly, bar), 4 * 1 - 2 * 1, 1e-12);
  // Same with every ring given the other way round.
  const auto flipped = poly(reversed(rect(0, 0, 4, 4)), {rect(1, 1, 3, 3)});
  EXPECT_NEAR(intersection_area(flipped, poly(reversed(bar.outer))), 2.0, 1e-12);
  // Two polygons with holes.
  const auto other = poly(rect(2, 2, 6, 6), {reversed(rect(2.5, 2.5, 3.5, 3.5))});
  // overlap of the outers [2,4]^2 = 4, minus the first hole's part [2,3]^2 = 1, minus the second hole inside the
  // overlap ([2.5,3.5]^2 = 1) but not double-counting the part also in the first hole ([2.5,3]^2 = 0.25)
  EXPECT_NEAR(intersection_area(ring_poly, other), 4 - 1 - 1 + 0.25, 1e-12);
}

TEST(IntersectionArea, RandomStarsMatchAFineGridCount) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 6; ++trial) {
    const auto a = poly(star(rng, {0, 0}, 60, 2, 6));
    const auto b = poly(star(rng, {2.5, 1.0}, 45, 1.5, 5), {reversed(star(rng, {2.5, 1.0}, 12, 0.5, 1.0))});
    const double exact = intersection_area(a, b);
    const double est = grid_estimate(a, b, -8, 10, 1500);
    EXPECT_GT(exact, 1.0);
    // Grid error bound: half the cells along both boundaries (perimeters < 80 mm, h = 0.012 mm).
    EXPECT_NEAR(exact, est, 0.5 * 80 * 0.012) << "trial " << trial;
    EXPECT_NEAR(intersection_area(b, a), exact, 1e-9 * exact);
  }
}

TEST(IntersectionArea, NonFiniteVertexIsAnInputError) {
  auto bad = poly(rect(0, 0, 1, 1));
  bad.outer[2].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(intersection_area(bad, poly(rect(0, 0, 1, 1))), InputError);
  EXPECT_THROW(intersection_area(poly(rect(0, 0, 1, 1)), bad), InputError);
}
