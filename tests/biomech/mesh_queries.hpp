#pragma once
// Test-only geometric queries on closed meshes (CGAL AABB trees, kept in one translation unit).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon::test {

class MeshQuery {
 public:
  explicit MeshQuery(const TriMesh& mesh);
  ~MeshQuery();
  MeshQuery(MeshQuery&&) noexcept;
  bool inside(const Eigen::Vector3d& p) const;      // bounded side (on the boundary counts as inside)
  double distance(const Eigen::Vector3d& p) const;  // to the surface
  Eigen::Vector3d bbox_min, bbox_max;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Cut of a closed mesh by a plane: total signed area of the section (outer loops positive) and number of loops,
// restricted to the segments within `radius` of `origin`.
struct PlaneCut {
  double area = 0;
  int loops = 0;
};
PlaneCut cut_mesh(const TriMesh& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& normal, double radius);

}  // namespace vtrecon::test
