#pragma once
// A slicing plane with an in-plane orthonormal frame, so 2D polygons have a well-defined embedding in 3D.
#include <Eigen/Core>

namespace vtrecon {

struct Plane {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // mm
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();       // unit, in plane
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();       // unit, in plane; (u, v, normal) is right-handed

  // Builds a right-handed frame from an origin and a normal; `u_hint` (projected into the plane) fixes the
  // in-plane rotation so consecutive planes of a grid have consistent 2D axes (no twist between sections).
  static Plane from_normal(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal,
                           const Eigen::Vector3d& u_hint);

  double signed_distance(const Eigen::Vector3d& p) const { return normal.dot(p - origin); }
  Eigen::Vector2d to_2d(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin;
    return {d.dot(u), d.dot(v)};
  }
  Eigen::Vector3d to_3d(const Eigen::Vector2d& q) const { return origin + q.x() * u + q.y() * v; }
};

}  // namespace vtrecon
