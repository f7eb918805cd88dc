#pragma once
// Internal to cavity/: small helpers for validating and quoting 3D points in error messages.
#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <string>

namespace vtrecon::detail {

inline bool finite(const Eigen::Vector3d& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

inline std::string str(const Eigen::Vector3d& v) {
  std::ostringstream o;
  o << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return o.str();
}

}  // namespace vtrecon::detail
