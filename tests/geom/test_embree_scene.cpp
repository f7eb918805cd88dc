#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <vtrecon/error.hpp>
#include <vtrecon/geom/embree_scene.hpp>

#include "slicing_test_shapes.hpp"

using namespace vtrecon;
using vtrecon::test::Shape;

namespace {

double signed_volume(const Shape& s) {
  double v = 0.0;
  for (int f = 0; f < s.num_faces(); ++f)
    v += s.vertex(s.F[3 * f]).dot(s.vertex(s.F[3 * f + 1]).cross(s.vertex(s.F[3 * f + 2]))) / 6.0;
  return v;
}

}  // namespace

TEST(EmbreeScene, ShapesAreOutwardOriented) {
  EXPECT_NEAR(signed_volume(test::box({0, 0, 0}, {2, 3, 4})), 24.0, 1e-12);
  EXPECT_GT(signed_volume(test::icosphere(1.0, 2)), 4.0);
}

TEST(EmbreeScene, CubeHitsAreExactAndKnowTheirGeometry) {
  // Two boxes far from the origin: ids must follow mesh order, t must be exact in double despite float Embree.
  const Eigen::Vector3d off(1000.25, -2000.5, 3000.125);
  Shape a = test::box({-10, -10, -10}, {10, 10, 10});
  Shape b = test::box({30, -5, -5}, {40, 5, 5});
  a.translate(off);
  b.translate(off);
  const std::vector<MeshView> views = {a.view(), MeshView{}, b.view()};  // an empty mesh keeps its id reserved
  EmbreeScene scene(views);
  EXPECT_EQ(scene.num_geometries(), 3);
  EXPECT_EQ(scene.num_triangles(), 24);

  Ray r;
  r.origin = off + Eigen::Vector3d(0.1234567, 0.3, -0.7);
  r.direction = Eigen::Vector3d(1, 0, 0);
  RayHit h = scene.intersect(r);
  ASSERT_TRUE(h.hit());
  EXPECT_EQ(h.geometry, 0);
  EXPECT_NEAR(h.t, 10.0 - 0.1234567, 1e-9);
  EXPECT_NEAR(h.point.x(), off.x() + 10.0, 1e-9);
  EXPECT_GT(h.normal.dot(r.direction), 0.0);  // from inside: the back of an outward face

  r.t_near = 11.0;  // skip box a's wall: next is box b's front face at x = 30
  h = scene.intersect(r);
  ASSERT_TRUE(h.hit());
  EXPECT_EQ(h.geometry, 2);
  EXPECT_NEAR(h.t, 30.0 - 0.1234567, 1e-9);
  EXPECT_LT(h.normal.dot(r.direction), 0.0);

  r.t_far = 20.0;  // b lies beyond t_far
  EXPECT_FALSE(scene.intersect(r).hit());
  r.t_near = 0.0;
  r.t_far = std::numeric_limits<double>::infinity();
  r.direction = Eigen::Vector3d(0, 0, 2.0);  // t is in units of |direction|
  h = scene.intersect(r);
  EXPECT_NEAR(h.t, (10.0 + 0.7) / 2.0, 1e-9);

  r.direction = Eigen::Vector3d(-1, 0, 0);
  r.origin = off + Eigen::Vector3d(-20, 0, 0);
  EXPECT_FALSE(scene.intersect(r).hit());

  const Eigen::AlignedBox3d bb = scene.bounds();
  EXPECT_NEAR(bb.min().x(), off.x() - 10, 1e-12);
  EXPECT_NEAR(bb.max().x(), off.x() + 40, 1e-12);
}

TEST(EmbreeScene, SphereHitDistanceIsTheChordInDouble) {
  const Shape s = test::icosphere(25.0, 4);
  const std::vector<MeshView> views = {s.view()};
  EmbreeScene scene(views);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int i = 0; i < 200; ++i) {
    Ray r;
    r.origin = Eigen::Vector3d(U(rng), U(rng), U(rng)) * 5.0;
    r.direction = Eigen::Vector3d(U(rng), U(rng), U(rng));
    const RayHit h = scene.intersect(r);
    ASSERT_TRUE(h.hit());
    // The hit lies on the hit triangle's plane to double precision.
    const Eigen::Matrix3d t = scene.triangle(h.geometry, h.primitive);
    const Eigen::Vector3d n = (t.row(1) - t.row(0)).cross(t.row(2) - t.row(0)).transpose().normalized();
    EXPECT_NEAR(n.dot(h.point - t.row(0).transpose()), 0.0, 1e-10);
    EXPECT_NEAR(h.point.norm(), 25.0, 0.05);  // faceted sphere: within the sagitta of a level-4 triangle
  }
}

TEST(EmbreeScene, RobustRaysThroughVerticesAndEdgesNeverMiss) {
  // 10^4 rays from random interior points aimed exactly at vertices and edge midpoints of a closed icosphere:
  // without watertight traversal some slip between the triangles sharing that vertex or edge.
  const Shape s = test::icosphere(10.0, 3);
  const std::vector<MeshView> views = {s.view()};
  EmbreeScene scene(views);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(-1, 1);
  std::uniform_int_distribution<int> V(0, s.num_vertices() - 1), F(0, s.num_faces() - 1), E(0, 2);
  std::vector<Ray> rays(10000);
  for (size_t i = 0; i < rays.size(); ++i) {
    Eigen::Vector3d target;
    if (i % 2 == 0) {
      target = s.vertex(V(rng));
    } else {
      const int f = F(rng), e = E(rng);
      target = 0.5 * (s.vertex(s.F[3 * f + e]) + s.vertex(s.F[3 * f + (e + 1) % 3]));
    }
    rays[i].origin = Eigen::Vector3d(U(rng), U(rng), U(rng)) * 3.0;
    if (i % 5 == 0) rays[i].origin.setZero();
    rays[i].direction = target - rays[i].origin;
  }
  std::vector<RayHit> hits(rays.size());
  scene.intersect(rays, hits);
  int misses = 0, single_mismatch = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    if (!hits[i].hit()) {
      ++misses;
      ADD_FAILURE() << "ray " << i << " from " << rays[i].origin.transpose() << " dir " << rays[i].direction.transpose()
                    << " single query hit: " << scene.intersect(rays[i]).hit();
    }
    else EXPECT_NEAR(hits[i].t, 1.0, 1e-6);  // the target is on the surface at t = 1
    // At a vertex or an edge any adjacent triangle is a correct answer; the distance must agree.
    if (i % 97 == 0 && std::abs(scene.intersect(rays[i]).t - hits[i].t) > 1e-9) ++single_mismatch;
  }
  EXPECT_EQ(misses, 0);
  EXPECT_EQ(single_mismatch, 0);  // stream and single queries agree
}

TEST(EmbreeScene, RefitMovesHits) {
  Shape s = test::box({-1, -1, -1}, {1, 1, 1});
  const std::vector<MeshView> views = {s.view()};
  EmbreeScene scene(views);
  Ray r;
  r.origin = Eigen::Vector3d(-5, 0.2, 0.3);
  r.direction = Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(scene.intersect(r).t, 4.0, 1e-12);
  s.translate({2.5, 0, 0});
  scene.refit(0, s.V.data(), s.num_vertices());
  // triangles_near_plane follows at once; rays after commit().
  EXPECT_TRUE(scene.triangles_near_plane({1, 0, 0}, 0.0).empty());
  EXPECT_EQ(scene.triangles_near_plane({1, 0, 0}, 2.0).size(), 8u);  // the 4 side faces straddle x = 2
  scene.commit();
  EXPECT_NEAR(scene.intersect(r).t, 6.5, 1e-12);
  EXPECT_NEAR(scene.bounds().min().x(), 1.5, 1e-12);
  std::vector<double> wrong(3 * 7, 0.0);
  EXPECT_THROW(scene.refit(0, wrong.data(), 7), InputError);
}

TEST(EmbreeScene, TrianglesNearPlaneEqualBruteForce) {
  std::vector<Shape> shapes = {test::icosphere(20.0, 5), test::box({-30, -5, -5}, {30, 5, 5}),
                               test::sheet(-40, 40, -40, 40, 3.0, 40, 40)};
  std::vector<MeshView> views;
  for (const Shape& s : shapes) views.push_back(s.view());
  EmbreeScene scene(views);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  auto brute = [&](const Eigen::Vector3d& n, double d) {
    std::vector<EmbreeScene::TriangleRef> out;
    for (int g = 0; g < static_cast<int>(shapes.size()); ++g)
      for (int p = 0; p < shapes[g].num_faces(); ++p) {
        double lo = 1e300, hi = -1e300;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d v = shapes[g].vertex(shapes[g].F[3 * p + k]);
          const double sd = n.x() * v.x() + n.y() * v.y() + n.z() * v.z() - d;
          lo = std::min(lo, sd);
          hi = std::max(hi, sd);
        }
        if (lo <= 0.0 && hi >= 0.0) out.push_back({g, p});
      }
    return out;
  };
  size_t total = 0;
  for (int i = 0; i < 60; ++i) {
    Eigen::Vector3d n(U(rng), U(rng), U(rng));
    double d = 15.0 * U(rng);
    if (i < 10) {
      // Axis planes exactly through sphere vertices (z = vertex z) and through the sheet itself (z = 3).
      n = Eigen::Vector3d::UnitZ();
      d = i == 0 ? 3.0 : shapes[0].vertex(i * 37).z();
    }
    const auto fast = scene.triangles_near_plane(n, d);
    const auto slow = brute(n, d);
    EXPECT_EQ(fast, slow) << "plane " << i;
    total += fast.size();
  }
  EXPECT_GT(total, 1000u);
  int on_sheet = 0;  // a triangle lying in the plane touches it: all of the sheet is returned
  for (const auto& t : scene.triangles_near_plane({0, 0, 1}, 3.0)) on_sheet += t.geometry == 2;
  EXPECT_EQ(on_sheet, shapes[2].num_faces());
}

TEST(EmbreeScene, BadInputIsRejectedWithAMessage) {
  Shape s = test::box({0, 0, 0}, {1, 1, 1});
  s.F[5] = 99;
  std::vector<MeshView> views = {s.view()};
  try {
    EmbreeScene scene(views);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("face 1 refers to vertex 99"), std::string::npos) << e.what();
  }
  Shape ok = test::box({0, 0, 0}, {1, 1, 1});
  views = {ok.view()};
  EmbreeScene scene(views);
  EXPECT_THROW(scene.triangles_near_plane({0, 0, 0}, 1.0), InputError);
  Ray r;
  r.direction = Eigen::Vector3d::Zero();
  EXPECT_THROW(scene.intersect(r), InputError);
  EmbreeScene empty(std::span<const MeshView>{});
  EXPECT_FALSE(empty.intersect(Ray{}).hit());
  EXPECT_TRUE(empty.triangles_near_plane({0, 0, 1}, 0).empty());
}

namespace {

// Distance from p to triangle (a, b, c), written independently of the library: the plane when p projects inside
// (barycentric coordinates all >= 0), else the nearest of the three edges.
double brute_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  auto seg = [&](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const Eigen::Vector3d d = v - u;
    const double t = std::clamp((p - u).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (u + t * d - p).norm();
  };
  double best = std::min({seg(a, b), seg(b, c), seg(c, a)});
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const Eigen::Vector3d q = p - n.dot(p - a) / n.squaredNorm() * n;
  const double w0 = (b - q).cross(c - q).dot(n), w1 = (c - q).cross(a - q).dot(n), w2 = (a - q).cross(b - q).dot(n);
  if (w0 >= 0 && w1 >= 0 && w2 >= 0) best = std::min(best, (q - p).norm());
  return best;
}

}  // namespace

TEST(EmbreeScene, ClosestPointMatchesBruteForce) {
  // Two geometries of random triangles; random query points around them, with and without a search radius.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-10, 10);
  std::vector<std::vector<double>> V(2);
  std::vector<std::vector<int>> F(2);
  for (int g = 0; g < 2; ++g)
    for (int t = 0; t < 150; ++t) {
      const Eigen::Vector3d c(U(rng), U(rng), U(rng));
      for (int k = 0; k < 3; ++k) {
        V[g].insert(V[g].end(), {c.x() + 0.3 * U(rng), c.y() + 0.3 * U(rng), c.z() + 0.3 * U(rng)});
        F[g].push_back(static_cast<int>(V[g].size() / 3) - 1);
      }
    }
  std::vector<MeshView> views;
  for (int g = 0; g < 2; ++g)
    views.push_back({V[g].data(), static_cast<int>(V[g].size() / 3), F[g].data(), static_cast<int>(F[g].size() / 3)});
  const EmbreeScene scene(views);
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3d p(1.3 * U(rng), 1.3 * U(rng), 1.3 * U(rng));
    double best = std::numeric_limits<double>::infinity();
    int best_g = -1;
    for (int g = 0; g < 2; ++g)
      for (size_t t = 0; t < F[g].size() / 3; ++t) {
        auto v = [&](int k) {
          const int i = F[g][3 * t + k];
          return Eigen::Vector3d(V[g][3 * i], V[g][3 * i + 1], V[g][3 * i + 2]);
        };
        const double d = brute_triangle_distance(p, v(0), v(1), v(2));
        if (d < best) {
          best = d;
          best_g = g;
        }
      }
    const auto c = scene.closest_point(p);
    ASSERT_NEAR(c.distance, best, 1e-9) << "query " << q;
    EXPECT_NEAR((c.point - p).norm(), c.distance, 1e-12);
    if (std::abs(c.distance - best) < 1e-12) EXPECT_GE(c.geometry, 0);
    (void)best_g;
    // With a radius below the answer nothing is found; above it, the same answer.
    EXPECT_EQ(scene.closest_point(p, 0.5 * best).geometry, -1);
    EXPECT_NEAR(scene.closest_point(p, 2.0 * best + 1e-9).distance, best, 1e-9);
  }
}
