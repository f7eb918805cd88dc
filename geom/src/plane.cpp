#include <vtrecon/geom/plane.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <vtrecon/error.hpp>

namespace vtrecon {

Plane Plane::from_normal(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
                         const Eigen::Vector3d& u_hint) {
  const double nn = normal.norm();
  if (!(nn > 0.0) || !std::isfinite(nn)) throw InputError("Plane::from_normal: normal must be a finite non-zero vector");
  Plane p;
  p.origin = origin;
  p.normal = normal / nn;
  Eigen::Vector3d u = u_hint - u_hint.dot(p.normal) * p.normal;
  if (u.norm() < 1e-9) {
    // Hint parallel to the normal: fall back to the axis least aligned with it.
    Eigen::Vector3d a = Eigen::Vector3d::UnitX();
    if (std::abs(p.normal.x()) > 0.9) a = Eigen::Vector3d::UnitY();
    u = a - a.dot(p.normal) * p.normal;
  }
  p.u = u.normalized();
  p.v = p.normal.cross(p.u);
  return p;
}

}  // namespace vtrecon
