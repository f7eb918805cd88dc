// Tetrahedron quality measures against closed-form values.
#include <gtest/gtest.h>

#include <cmath>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/tet_quality.hpp>

namespace vtrecon {
namespace {

TetMesh single(const Eigen::Matrix<double, 4, 3>& p) {
  TetMesh m;
  m.V = p;
  m.T.resize(1, 4);
  m.T << 0, 1, 2, 3;
  m.subdomains = Eigen::VectorXi::Ones(1);
  return m;
}

TEST(TetQuality, RegularTetrahedron) {
  // Alternate corners of the cube [0,2]^3: edge 2 sqrt(2), positively oriented.
  Eigen::Matrix<double, 4, 3> p;
  p << 0, 0, 0, 2, 2, 0, 0, 2, 2, 2, 0, 2;
  TetMesh m = single(p);
  m.B.resize(1, 3);
  m.B << 0, 2, 1;
  m.boundary_labels = Eigen::VectorXi::Constant(1, surface_label::inlet);
  const TetQuality q = tet_quality(m);
  const double a = 2 * std::sqrt(2.0);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_NEAR(q.volume_mm3, a * a * a / (6 * std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(q.min_dihedral_min_deg, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-9);  // 70.5288
  EXPECT_NEAR(q.max_dihedral_max_deg, std::acos(1.0 / 3.0) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(q.radius_edge_max, std::sqrt(6.0) / 4, 1e-12);
  EXPECT_NEAR(q.aspect_ratio_max, 1.0, 1e-12);
  EXPECT_EQ(q.slivers, 0);
  EXPECT_EQ(q.boundary_faces_per_label.at(surface_label::inlet), 1);
  EXPECT_NEAR(q.boundary_area_per_label.at(surface_label::inlet), std::sqrt(3.0) / 4 * a * a, 1e-12);
  const auto j = to_json(q);
  EXPECT_EQ(j["boundary"][0]["name"], "inlet");
}

TEST(TetQuality, RightCornerTetrahedron) {
  // Corner of the unit cube: dihedral angles 90 (three at the corner) and acos(1/sqrt(3)) = 54.74 degrees.
  Eigen::Matrix<double, 4, 3> p;
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  const TetQuality q = tet_quality(single(p));
  EXPECT_NEAR(q.min_dihedral_min_deg, std::acos(1.0 / std::sqrt(3.0)) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(q.max_dihedral_max_deg, 90.0, 1e-9);
  EXPECT_NEAR(q.radius_edge_max, std::sqrt(3.0) / 2, 1e-12);  // circumradius sqrt(3)/2, shortest edge 1
  EXPECT_NEAR(q.volume_mm3, 1.0 / 6, 1e-15);
}

TEST(TetQuality, InvertedAndSliverElementsAreCounted) {
  Eigen::Matrix<double, 4, 3> p;
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  TetMesh inverted = single(p);
  inverted.T << 0, 2, 1, 3;
  const TetQuality qi = tet_quality(inverted);
  EXPECT_EQ(qi.inverted, 1);
  EXPECT_LT(qi.volume_mm3, 0);
  EXPECT_TRUE(to_json(qi)["radius_edge_ratio"]["max"].is_null());
  // A sliver: the four corners of a square, one lifted slightly. Well-shaped faces' edges, zero-ish volume.
  Eigen::Matrix<double, 4, 3> s;
  s << 0, 0, 0, 1, 0, 0, 1, 1, 0.05, 0, 1, 0;
  TetMesh sliver = single(s);
  if (tet_quality(sliver).inverted) sliver.T << 0, 2, 1, 3;
  const TetQuality qs = tet_quality(sliver);
  EXPECT_EQ(qs.inverted, 0);
  EXPECT_EQ(qs.slivers, 1);
  EXPECT_LT(qs.min_dihedral_min_deg, 10.0);
  EXPECT_GT(qs.max_dihedral_max_deg, 170.0);
  TetQualityOptions o;
  o.sliver_angle_deg = 2.0;
  EXPECT_EQ(tet_quality(sliver, o).slivers, 0);
}

TEST(TetQuality, PercentilesOverManyElements) {
  // 50 copies of the corner tetrahedron, one of them a sliver: p1 sees the sliver, the median does not.
  TetMesh m;
  m.V.resize(4 * 50, 3);
  m.T.resize(50, 4);
  for (int t = 0; t < 50; ++t) {
    Eigen::Matrix<double, 4, 3> p;
    if (t == 0)
      p << 0, 0, 0, 1, 0, 0, 1, 1, 0.05, 0, 1, 0;
    else
      p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
    m.V.block(4 * t, 0, 4, 3) = p.rowwise() + Eigen::RowVector3d(3.0 * t, 0, 0);
    m.T.row(t) << 4 * t, 4 * t + 1, 4 * t + 2, 4 * t + 3;
  }
  if (tet_quality(m).inverted) m.T.row(0) << 0, 2, 1, 3;
  const TetQuality q = tet_quality(m);
  EXPECT_EQ(q.slivers, 1);
  EXPECT_LT(q.min_dihedral_min_deg, 10.0);
  EXPECT_LT(q.min_dihedral_p1_deg, 10.0);
  EXPECT_NEAR(q.min_dihedral_median_deg, 54.7356, 1e-3);
}

TEST(TetQuality, BadIndicesAreRefused) {
  Eigen::Matrix<double, 4, 3> p;
  p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  TetMesh m = single(p);
  m.T(0, 3) = 7;
  EXPECT_THROW(tet_quality(m), InputError);
}

}  // namespace
}  // namespace vtrecon
