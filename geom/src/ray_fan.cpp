#include <vtrecon/geom/ray_fan.hpp>

#include <cmath>
#include <numbers>

namespace vtrecon {

std::vector<Point2> fan_directions(int n) {
  std::vector<Point2> dir2(n);
  const int q = n % 4 == 0 ? n / 4 : n;
  for (int i = 0; i < q; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    dir2[i] = Point2(std::cos(a), std::sin(a));
  }
  for (int i = q; i < n; ++i) {
    const Point2& d = dir2[i - q];
    dir2[i] = Point2(-d.y(), d.x());
  }
  return dir2;
}

std::vector<Ray> ray_fan(const Plane& plane, const Point2& centre, const std::vector<Point2>& directions,
                         double t_far) {
  const Eigen::Vector3d origin = plane.to_3d(centre);
  std::vector<Ray> rays(directions.size());
  for (std::size_t i = 0; i < directions.size(); ++i) {
    rays[i].origin = origin;
    rays[i].direction = directions[i].x() * plane.u + directions[i].y() * plane.v;
    rays[i].t_near = 0.0;
    rays[i].t_far = t_far;
  }
  return rays;
}

}  // namespace vtrecon
