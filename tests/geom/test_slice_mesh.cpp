#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vtrecon/error.hpp>
#include <vtrecon/geom/polygon.hpp>
#include <vtrecon/geom/slice_mesh.hpp>

#include "slicing_test_shapes.hpp"

using namespace vtrecon;
using vtrecon::test::Shape;

namespace {

Ring2 ring(const SlicePolyline& c) { return Ring2(c.points.begin(), c.points.end()); }

}  // namespace

TEST(SliceMesh, SphereGivesACircleOfTheRightRadiusAndArea) {
  const double R = 20.0;
  const Shape s = test::icosphere(R, 5, {1.5, -2.0, 3.0});  // 20480 triangles
  for (double h : {0.0, 7.3, -15.0}) {
    const Plane pl = Plane::from_normal({1.5, -2.0, 3.0 + h}, {0, 0, 1}, {1, 0, 0});
    const SliceResult r = slice_mesh(s.view(), pl);
    ASSERT_EQ(r.slice.chains.size(), 1u) << "h = " << h;
    const SlicePolyline& c = r.slice.chains[0];
    EXPECT_TRUE(c.closed);
    EXPECT_EQ(c.articulator, 0);
    const double rho = std::sqrt(R * R - h * h);
    double rmin = 1e9, rmax = 0;
    for (const auto& p : c.points) {
      rmin = std::min(rmin, p.norm());
      rmax = std::max(rmax, p.norm());
    }
    // Every point lies on a triangle of the faceted sphere: between the inscribed and the true radius.
    EXPECT_LE(rmax, rho + 1e-9);
    EXPECT_GT(rmin, rho - 0.02 * R);
    const double a = signed_area(ring(c));
    EXPECT_GT(a, 0.0);  // counter-clockwise around the material
    EXPECT_NEAR(a, M_PI * rho * rho, 0.01 * M_PI * rho * rho);
  }
}

TEST(SliceMesh, CubeSectionAreaIsExactEvenThroughVerticesAndEdges) {
  const Shape s = test::box({-1, -2, -3}, {4, 5, 6});  // 5 x 7 x 9
  // Through the middle, exactly through the bottom vertices' edge ring (z = -3 is a face: touch, not cut), and a
  // diagonal plane through two opposite edges.
  {
    const SliceResult r = slice_mesh(s.view(), Plane::from_normal({0, 0, 1.25}, {0, 0, 1}, {1, 0, 0}));
    ASSERT_EQ(r.slice.chains.size(), 1u);
    EXPECT_DOUBLE_EQ(signed_area(ring(r.slice.chains[0])), 35.0);
    EXPECT_EQ(r.slice.chains[0].points.size(), 8u);  // 4 side faces x 2 triangles
  }
  {
    // z = 6 is the top face. Zero counts as positive, i.e. the plane is taken at 6 - epsilon: the side triangles
    // (bottom vertices negative, top vertices at 0) are cut along their top edges, giving the full 5 x 7 square;
    // at z = -3 all vertices are >= 0 and nothing is cut. Either way: a valid closed section or none, never a
    // broken chain.
    const SliceResult top = slice_mesh(s.view(), Plane::from_normal({0, 0, 6}, {0, 0, 1}, {1, 0, 0}));
    ASSERT_EQ(top.slice.chains.size(), 1u);
    EXPECT_TRUE(top.slice.chains[0].closed);
    EXPECT_DOUBLE_EQ(signed_area(ring(top.slice.chains[0])), 35.0);
    EXPECT_TRUE(slice_mesh(s.view(), Plane::from_normal({0, 0, -3}, {0, 0, 1}, {1, 0, 0})).slice.chains.empty());
  }
  {
    // A vertical plane through two opposite vertical edges, (-1, -2, z) and (4, 5, z): a rectangle sqrt(74) x 9.
    const Plane pl = Plane::from_normal({-1, -2, 0}, Eigen::Vector3d(7, -5, 0).normalized(), {0, 0, 1});
    const SliceResult r = slice_mesh(s.view(), pl);
    ASSERT_EQ(r.slice.chains.size(), 1u);
    EXPECT_TRUE(r.slice.chains[0].closed);
    EXPECT_NEAR(signed_area(ring(r.slice.chains[0])), std::sqrt(74.0) * 9.0, 1e-9);
  }
}

TEST(SliceMesh, PlanesThroughVerticesStillGiveClosedChains) {
  // An icosphere cut at the exact height of many of its vertices: the chains must still close, and the area must
  // match a plane shifted by 1e-9.
  const Shape s = test::icosphere(10.0, 3);
  int tested = 0;
  for (int v = 0; v < s.num_vertices(); v += 7) {
    const double z = s.vertex(v).z();
    if (std::abs(z) > 9.5) continue;
    const SliceResult r = slice_mesh(s.view(), Plane::from_normal({0, 0, z}, {0, 0, 1}, {1, 0, 0}));
    const SliceResult q = slice_mesh(s.view(), Plane::from_normal({0, 0, z - 1e-9}, {0, 0, 1}, {1, 0, 0}));
    ASSERT_EQ(r.slice.chains.size(), 1u) << "vertex " << v;
    EXPECT_TRUE(r.slice.chains[0].closed);
    EXPECT_EQ(r.diagnostics.open_chains, 0);
    EXPECT_NEAR(signed_area(ring(r.slice.chains[0])), signed_area(ring(q.slice.chains[0])), 1e-6);
    ++tested;
  }
  EXPECT_GT(tested, 50);
}

TEST(SliceMesh, OpenMeshGivesAnOpenChain) {
  // A flat sheet standing in the x-z plane cut by z = 0.5: one open straight chain across it.
  Shape s = test::sheet(-3, 3, -2, 2, 0.0, 6, 4);
  // Rotate the sheet so it stands up: (x, y, 0) -> (x, 0, y).
  for (int i = 0; i < s.num_vertices(); ++i) std::swap(s.V[3 * i + 1], s.V[3 * i + 2]);
  const SliceResult r = slice_mesh(s.view(), Plane::from_normal({0, 0, 0.5}, {0, 0, 1}, {1, 0, 0}), 4);
  ASSERT_EQ(r.slice.chains.size(), 1u);
  const SlicePolyline& c = r.slice.chains[0];
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.articulator, 4);
  EXPECT_EQ(r.diagnostics.open_chains, 1);
  double len = 0;
  for (size_t i = 1; i < c.points.size(); ++i) len += (c.points[i] - c.points[i - 1]).norm();
  EXPECT_NEAR(len, 6.0, 1e-12);
  EXPECT_NEAR(std::abs(c.points.front().x() - c.points.back().x()), 6.0, 1e-12);
  // Cut exactly through a row of vertices (z = 1): still one open chain of the full width.
  const SliceResult e = slice_mesh(s.view(), Plane::from_normal({0, 0, 1.0}, {0, 0, 1}, {1, 0, 0}));
  ASSERT_EQ(e.slice.chains.size(), 1u);
  EXPECT_NEAR(std::abs(e.slice.chains[0].points.front().x() - e.slice.chains[0].points.back().x()), 6.0, 1e-12);
}

TEST(SliceMesh, UnweldedMeshIsJoinedAtCoincidentEnds) {
  // A cube as a triangle soup (every triangle has its own vertices): chains break at every triangle unless the
  // coincident ends are joined.
  const Shape c = test::box({0, 0, 0}, {2, 2, 2});
  Shape soup;
  for (int f = 0; f < c.num_faces(); ++f) {
    const int a = soup.add(c.vertex(c.F[3 * f])), b = soup.add(c.vertex(c.F[3 * f + 1]));
    soup.tri(a, b, soup.add(c.vertex(c.F[3 * f + 2])));
  }
  const SliceResult r = slice_mesh(soup.view(), Plane::from_normal({0, 0, 0.7}, {0, 0, 1}, {1, 0, 0}));
  ASSERT_EQ(r.slice.chains.size(), 1u);
  EXPECT_TRUE(r.slice.chains[0].closed);
  EXPECT_NEAR(signed_area(ring(r.slice.chains[0])), 4.0, 1e-12);
  EXPECT_GT(r.diagnostics.joined_ends, 0);
}

TEST(SliceScene, MatchesPerMeshSlicingAndLabelsArticulators) {
  std::vector<Shape> shapes = {test::icosphere(10.0, 4), test::box({15, -5, -5}, {25, 5, 5}),
                               test::icosphere(4.0, 3, {-20, 0, 0})};
  std::vector<MeshView> views;
  for (const Shape& s : shapes) views.push_back(s.view());
  const EmbreeScene scene(views);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d n = Eigen::Vector3d(0.05 * U(rng), 0.05 * U(rng), 1.0).normalized();
    const Plane pl = Plane::from_normal({0, 0, 2.0 * U(rng)}, n, {1, 0, 0});
    const SliceResult r = slice_scene(scene, pl);
    double area_scene[3] = {0, 0, 0}, area_mesh[3] = {0, 0, 0};
    for (const auto& c : r.slice.chains) area_scene[c.articulator] += signed_area(ring(c));
    int total_tris = 0;
    for (int g = 0; g < 3; ++g) {
      const SliceResult m = slice_mesh(views[g], pl, g);
      for (const auto& c : m.slice.chains) area_mesh[g] += signed_area(ring(c));
      EXPECT_NEAR(area_scene[g], area_mesh[g], 1e-12);
      total_tris += shapes[g].num_faces();
    }
    EXPECT_EQ(r.slice.chains.size(), 3u);
    EXPECT_GT(area_scene[1], 99.9);  // the box is 10 x 10 across, tilted a little
    // Only the triangles near the plane were looked at.
    EXPECT_LT(r.diagnostics.triangles_tested, total_tris / 5);
  }
}

TEST(SliceScene, PlaneMissingEverythingGivesNoChains) {
  const Shape s = test::box({0, 0, 0}, {1, 1, 1});
  const std::vector<MeshView> views = {s.view()};
  const EmbreeScene scene(views);
  const SliceResult r = slice_scene(scene, Plane::from_normal({0, 0, 5}, {0, 0, 1}, {1, 0, 0}));
  EXPECT_TRUE(r.slice.chains.empty());
  EXPECT_EQ(r.diagnostics.triangles_tested, 0);
  Plane bad;
  bad.normal = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(slice_scene(scene, bad), InputError);
}
