#pragma once
// A plane given in point-normal form (as plane files and users write it), with its in-plane frame chosen for them.
#include <Eigen/Core>
#include <optional>
#include <vtrecon/geom/plane.hpp>

namespace vtrecon {

// The plane through `point` with normal direction `normal` (any non-zero length; it is normalised). Its u axis is
// `u_hint` projected into the plane when given, else the coordinate axis least aligned with the normal: x, or y
// when |x component of the unit normal| >= 0.9. InputError (from Plane::from_normal) for a zero or non-finite
// normal.
Plane plane_from_point_normal(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                              const std::optional<Eigen::Vector3d>& u_hint = std::nullopt);

}  // namespace vtrecon
