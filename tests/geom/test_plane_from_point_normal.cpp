// plane_from_point_normal (issue 14: the plane frames of `vtrecon render --planes`, out of the tool).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vtrecon/error.hpp>
#include <vtrecon/geom/plane_from_point_normal.hpp>

using namespace vtrecon;

namespace {
void expect_right_handed_orthonormal(const Plane& p) {
  EXPECT_NEAR(p.normal.norm(), 1.0, 1e-15);
  EXPECT_NEAR(p.u.norm(), 1.0, 1e-15);
  EXPECT_NEAR(p.u.dot(p.normal), 0.0, 1e-15);
  EXPECT_LT((p.u.cross(p.v) - p.normal).norm(), 1e-15);
}
}  // namespace

TEST(PlaneFromPointNormal, DefaultUIsTheAxisLeastAlignedWithTheNormal) {
  // Normal along z, given with length 5: u is x, v = n x u = y.
  const Plane a = plane_from_point_normal({1, 2, 3}, {0, 0, 5});
  EXPECT_EQ(a.origin, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(a.normal, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(a.u, Eigen::Vector3d::UnitX());
  EXPECT_EQ(a.v, Eigen::Vector3d::UnitY());
  // Normal nearly along x (|n.x| = 0.95 >= 0.9): x would be a poor hint, u follows y instead.
  const Eigen::Vector3d n(0.95, std::sqrt(1 - 0.95 * 0.95), 0);
  const Plane b = plane_from_point_normal({0, 0, 0}, 2.0 * n);
  expect_right_handed_orthonormal(b);
  EXPECT_NEAR(b.u.z(), 0.0, 1e-15);
  EXPECT_GT(b.u.y(), 0.9);  // y projected into the plane
  // Exactly the Plane::from_normal frame with that hint (the rule is the only thing added).
  const Plane c = Plane::from_normal({0, 0, 0}, n.normalized(), Eigen::Vector3d::UnitY());
  EXPECT_EQ(b.u, c.u);
  EXPECT_EQ(b.v, c.v);
}

TEST(PlaneFromPointNormal, HintAndBadNormal) {
  const Plane p = plane_from_point_normal({0, 0, 0}, {0, 0, 1}, Eigen::Vector3d(1, 1, 7));
  expect_right_handed_orthonormal(p);
  EXPECT_NEAR(p.u.x(), std::sqrt(0.5), 1e-15);  // the hint projected into z = 0
  EXPECT_NEAR(p.u.y(), std::sqrt(0.5), 1e-15);
  EXPECT_THROW(plane_from_point_normal({0, 0, 0}, Eigen::Vector3d::Zero()), InputError);
  EXPECT_THROW(plane_from_point_normal({0, 0, 0}, {std::nan(""), 0, 1}), InputError);
}
