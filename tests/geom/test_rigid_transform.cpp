// rigid_transform (issue 14: the placement `vtrecon phantom --rotate --translate` applies, out of the tool).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vtrecon/geom/rigid_transform.hpp>

using namespace vtrecon;

namespace {
Eigen::Vector3d apply(const Eigen::Matrix4d& m, const Eigen::Vector3d& p) { return (m * p.homogeneous()).head<3>(); }
}  // namespace

TEST(RigidTransform, NinetyDegreesAboutZMapsXToY) {
  const Eigen::Matrix4d m = rigid_transform({0, 0, 90}, Eigen::Vector3d::Zero());
  EXPECT_LT((apply(m, Eigen::Vector3d::UnitX()) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((apply(m, Eigen::Vector3d::UnitY()) + Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_LT((apply(m, Eigen::Vector3d::UnitZ()) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_EQ(m.row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(RigidTransform, XRotationIsAppliedBeforeZ) {
  // x then z: Rx(90) takes y to z, which Rz(90) leaves alone. z then x would give Rx(Rz y) = Rx(-x) = -x.
  const Eigen::Matrix4d m = rigid_transform({90, 0, 90}, Eigen::Vector3d::Zero());
  EXPECT_LT((apply(m, Eigen::Vector3d::UnitY()) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  // x maps: Rx leaves x, Rz(90) takes it to y.
  EXPECT_LT((apply(m, Eigen::Vector3d::UnitX()) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  // y rotation between them: Rx(90) y = z, Ry(90) z = x, Rz(90) x = y.
  const Eigen::Matrix4d xyz = rigid_transform({90, 90, 90}, Eigen::Vector3d::Zero());
  EXPECT_LT((apply(xyz, Eigen::Vector3d::UnitY()) - Eigen::Vector3d::UnitY()).norm(), 1e-15);
}

TEST(RigidTransform, TranslationAfterRotationAndExactIdentity) {
  const Eigen::Matrix4d m = rigid_transform({0, 0, 90}, {10, -2, 3.5});
  EXPECT_LT((apply(m, {1, 0, 0}) - Eigen::Vector3d(10, -1, 3.5)).norm(), 1e-14);
  // Zero rotation and translation: the identity to the bit (no -0, no rounding), so unplaced phantoms are unchanged.
  const Eigen::Matrix4d id = rigid_transform(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Matrix4d identity = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(id.data()[i], identity.data()[i]);
    EXPECT_FALSE(std::signbit(id.data()[i])) << "entry " << i;
  }
  // Orthonormal with determinant +1 for an arbitrary rotation.
  const Eigen::Matrix3d r = rigid_transform({17, -33, 121}, Eigen::Vector3d::Zero()).topLeftCorner<3, 3>();
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
}
