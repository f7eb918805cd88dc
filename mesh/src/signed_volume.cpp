#include <vtrecon/mesh/signed_volume.hpp>

#include <Eigen/Geometry>

namespace vtrecon {

double signed_volume(const TriMesh& mesh, const Eigen::Vector3d& o) {
  double volume6 = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)).transpose() - o, b = mesh.V.row(mesh.F(f, 1)).transpose() - o,
                          c = mesh.V.row(mesh.F(f, 2)).transpose() - o;
    volume6 += a.dot(b.cross(c));
  }
  return volume6 / 6.0;
}

}  // namespace vtrecon
