// signed_volume: the one divergence-theorem volume (issue 14).
#include <gtest/gtest.h>

#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/signed_volume.hpp>

using namespace vtrecon;

namespace {
TriMesh box(double sx, double sy, double sz, const Eigen::Vector3d& at) {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    m.V.row(i) = (at + Eigen::Vector3d((i & 1) * sx, ((i >> 1) & 1) * sy, ((i >> 2) & 1) * sz)).transpose();
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return m;
}
}  // namespace

TEST(SignedVolume, BoxInsideOutAndFarAway) {
  TriMesh m = box(2, 3, 4, Eigen::Vector3d::Zero());
  EXPECT_NEAR(signed_volume(m), 24.0, 1e-12);
  EXPECT_NEAR(check_mesh(m, {false}).volume, 24.0, 1e-12);  // check_mesh uses it
  const Eigen::Vector3d far(1e7, -2e7, 3e7);
  TriMesh moved = box(2, 3, 4, far);
  EXPECT_NEAR(signed_volume(moved, far), 24.0, 1e-6);  // a reference near the mesh keeps the digits
  m.F.col(1).swap(m.F.col(2));
  EXPECT_NEAR(signed_volume(m), -24.0, 1e-12);
}
