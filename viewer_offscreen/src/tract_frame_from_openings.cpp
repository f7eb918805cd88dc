#include <vtrecon/viewer_offscreen/tract_frame_from_openings.hpp>

#include <Eigen/Geometry>

#include <vtrecon/mesh/labels.hpp>

namespace vtrecon {

AnatomicalFrame tract_frame_from_openings(const TriMesh& s) {
  AnatomicalFrame fr;
  if (!s.has_labels()) return fr;
  Eigen::Vector3d n_in = Eigen::Vector3d::Zero(), n_out = Eigen::Vector3d::Zero();
  for (int f = 0; f < s.num_faces(); ++f) {
    const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);  // 2 x area, outward
    if (s.labels[f] == surface_label::inlet) n_in += n;
    if (s.labels[f] == surface_label::outlet) n_out += n;
  }
  const Eigen::Vector3d sup = -n_in.normalized();
  const Eigen::Vector3d ant = n_out - n_out.dot(sup) * sup;
  if (n_in.norm() == 0 || n_out.norm() == 0 || ant.norm() < 0.1 * n_out.norm()) return fr;
  fr.superior = sup;
  fr.anterior = ant.normalized();
  fr.left = fr.superior.cross(fr.anterior);
  fr.from_landmarks = true;
  return fr;
}

}  // namespace vtrecon
