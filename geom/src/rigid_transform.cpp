#include <vtrecon/geom/rigid_transform.hpp>

#include <Eigen/Geometry>

namespace vtrecon {

Eigen::Matrix4d rigid_transform(const Eigen::Vector3d& rotation_xyz_deg, const Eigen::Vector3d& translation_mm) {
  const Eigen::Vector3d r = rotation_xyz_deg * (3.14159265358979323846 / 180.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() =
      (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  m.topRightCorner<3, 1>() = translation_mm;
  return m;
}

}  // namespace vtrecon
