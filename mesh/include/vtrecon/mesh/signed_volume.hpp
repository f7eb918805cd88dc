#pragma once
// The volume a closed surface encloses, by the divergence theorem. One home for it (issue 14).
#include <Eigen/Core>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

// Sum over the faces (a, b, c) of (a - o) . ((b - o) x (c - o)) / 6, in mm^3: positive for a closed surface with
// outward normals, negative when it is inside out; meaningless for an open one. The reference point o changes
// only the rounding: pass one near the mesh (its bounding-box centre, say) when the mesh lies far from the origin.
double signed_volume(const TriMesh& mesh, const Eigen::Vector3d& reference = Eigen::Vector3d::Zero());

}  // namespace vtrecon
