#pragma once
// A rigid placement (rotation, then translation) as a 4x4 homogeneous matrix, from angles in degrees.
#include <Eigen/Core>

namespace vtrecon {

// The matrix M with M * [p; 1] = [R p + t; 1], R = Rz(rz) * Ry(ry) * Rx(rx): the rotation about x is applied
// first, then y, then z (fixed axes), angles in degrees (right-hand rule); t = translation_mm. A zero rotation
// gives the exact identity block, so an unrotated placement moves no coordinate by a rounding error.
Eigen::Matrix4d rigid_transform(const Eigen::Vector3d& rotation_xyz_deg, const Eigen::Vector3d& translation_mm);

}  // namespace vtrecon
