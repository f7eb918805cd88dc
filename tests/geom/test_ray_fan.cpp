// fan_directions and ray_fan (issue 14: the fan LoS casts, shared with `vtrecon bench`'s ray floor).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vtrecon/geom/ray_fan.hpp>

using namespace vtrecon;

TEST(RayFan, DirectionsEvenlySpreadAndQuarterTurnsExact) {
  for (int n : {8, 12, 1024, 7}) {
    const std::vector<Point2> d = fan_directions(n);
    ASSERT_EQ(static_cast<int>(d.size()), n);
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * i / n;
      EXPECT_NEAR(d[i].x(), std::cos(a), 1e-15) << n << " " << i;
      EXPECT_NEAR(d[i].y(), std::sin(a), 1e-15) << n << " " << i;
    }
    if (n % 4 == 0)
      for (int i = n / 4; i < n; ++i) {  // exactly the direction a quarter of the fan earlier, turned by 90 degrees
        EXPECT_EQ(d[i].x(), -d[i - n / 4].y());
        EXPECT_EQ(d[i].y(), d[i - n / 4].x());
      }
  }
  EXPECT_EQ(fan_directions(4)[0], Point2(1, 0));
}

TEST(RayFan, RaysStartAtTheCentreInThePlane) {
  Plane p;  // z = 0 frame moved and turned: u = y, v = -x, normal = z
  p.origin = {1, 2, 3};
  p.u = Eigen::Vector3d::UnitY();
  p.v = -Eigen::Vector3d::UnitX();
  const std::vector<Ray> rays = ray_fan(p, Point2(2, 1), fan_directions(4), 50.0);
  ASSERT_EQ(rays.size(), 4u);
  for (const Ray& r : rays) {
    EXPECT_EQ(r.origin, Eigen::Vector3d(0, 4, 3));  // origin + 2 u + 1 v
    EXPECT_EQ(r.t_near, 0.0);
    EXPECT_EQ(r.t_far, 50.0);
    EXPECT_NEAR(r.direction.norm(), 1.0, 1e-15);
    EXPECT_NEAR(r.direction.z(), 0.0, 1e-15);
  }
  EXPECT_EQ(rays[0].direction, Eigen::Vector3d::UnitY());                   // direction (1, 0) is u
  EXPECT_LT((rays[1].direction + Eigen::Vector3d::UnitX()).norm(), 1e-15);  // (0, 1) is v
}
