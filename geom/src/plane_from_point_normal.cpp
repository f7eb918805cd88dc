#include <vtrecon/geom/plane_from_point_normal.hpp>

#include <cmath>

namespace vtrecon {

Plane plane_from_point_normal(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                              const std::optional<Eigen::Vector3d>& u_hint) {
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d least_aligned_axis =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return Plane::from_normal(point, n, u_hint.value_or(least_aligned_axis));
}

}  // namespace vtrecon
