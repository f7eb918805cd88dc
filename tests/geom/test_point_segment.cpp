// The one point-to-segment helper (issue 14), 2D and 3D.
#include <gtest/gtest.h>

#include <vtrecon/geom/point_segment.hpp>

using namespace vtrecon;

TEST(PointSegment, InteriorEndsAndDegenerate) {
  const Eigen::Vector2d a(0, 0), b(4, 0);
  double t = -1;
  EXPECT_DOUBLE_EQ(point_segment_distance(Eigen::Vector2d(1, 3), a, b, &t), 3.0);
  EXPECT_DOUBLE_EQ(t, 0.25);
  EXPECT_DOUBLE_EQ(point_segment_distance(Eigen::Vector2d(7, 4), a, b, &t), 5.0);  // beyond b: to b
  EXPECT_DOUBLE_EQ(t, 1.0);
  EXPECT_DOUBLE_EQ(point_segment_distance(Eigen::Vector2d(-3, -4), a, b, &t), 5.0);  // before a: to a
  EXPECT_DOUBLE_EQ(t, 0.0);
  EXPECT_DOUBLE_EQ(point_segment_distance(Eigen::Vector2d(3, 4), a, a), 5.0);  // degenerate: to the point
  const Eigen::Vector3d p = closest_point_on_segment(Eigen::Vector3d(1, 1, 5), Eigen::Vector3d(0, 0, 0),
                                                     Eigen::Vector3d(0, 0, 2));
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(0, 0, 2)));
  EXPECT_DOUBLE_EQ(closest_segment_parameter(Eigen::Vector3d(0, 2, 1), Eigen::Vector3d(0, 0, 0),
                                             Eigen::Vector3d(0, 0, 2)),
                   0.5);
}
