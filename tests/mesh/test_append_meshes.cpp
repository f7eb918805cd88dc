// append_meshes and is_closed_manifold (issue 14: the reconstruct tool's stretch union and closedness test).
#include <gtest/gtest.h>

#include <vtrecon/mesh/append_meshes.hpp>
#include <vtrecon/mesh/is_closed_manifold.hpp>
#include <vtrecon/mesh/signed_volume.hpp>

using namespace vtrecon;

namespace {
TriMesh box(double s, const Eigen::Vector3d& at) {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    m.V.row(i) = (at + s * Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1)).transpose();
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return m;
}
}  // namespace

TEST(AppendMeshes, ShiftsIndicesAndKeepsLabels) {
  TriMesh a = box(1, Eigen::Vector3d::Zero()), b = box(2, Eigen::Vector3d(5, 0, 0));
  a.labels = Eigen::VectorXi::Constant(12, 7);  // b unlabelled: its faces get label 0
  const TriMesh all = append_meshes({&a, &b}, "both");
  EXPECT_EQ(all.name, "both");
  ASSERT_EQ(all.num_vertices(), 16);
  ASSERT_EQ(all.num_faces(), 24);
  EXPECT_EQ(all.F(12, 0), b.F(0, 0) + 8);
  EXPECT_EQ(all.V.row(15), b.V.row(7));
  EXPECT_EQ(all.labels(11), 7);
  EXPECT_EQ(all.labels(12), 0);
  EXPECT_NEAR(signed_volume(all), 1.0 + 8.0, 1e-12);  // two components, volumes add
  EXPECT_TRUE(is_closed_manifold(all));
  EXPECT_EQ(append_meshes({}, "none").num_faces(), 0);
}

TEST(IsClosedManifold, OpenAndNonManifoldMeshesFail) {
  TriMesh m = box(1, Eigen::Vector3d::Zero());
  EXPECT_TRUE(is_closed_manifold(m));
  TriMesh open = m;
  open.F.conservativeResize(11, 3);  // one face missing: three boundary edges
  EXPECT_FALSE(is_closed_manifold(open));
  TriMesh doubled = m;  // a face repeated: its edges are shared by three faces
  doubled.F.conservativeResize(13, 3);
  doubled.F.row(12) = m.F.row(0);
  EXPECT_FALSE(is_closed_manifold(doubled));
  EXPECT_FALSE(is_closed_manifold(TriMesh{}));
}
