#include <vtrecon/biomech/jaw_kinematics.hpp>

#include <cmath>

#include <vtrecon/error.hpp>

namespace vtrecon {

namespace {

Eigen::Vector3d condyle(const TriMesh& m, double side, const CondylarAxisOptions& o) {
  double xmax = -INFINITY, zmax = -INFINITY;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (m.V(v, 1) * side > 0) xmax = std::max(xmax, m.V(v, 0));
  if (!std::isfinite(xmax))
    throw InputError("mandible mesh: no vertices with " + std::string(side > 0 ? "y > 0" : "y < 0") +
                     ", expected both condyles");
  for (int v = 0; v < m.num_vertices(); ++v)
    if (m.V(v, 1) * side > 0 && m.V(v, 0) > xmax - o.posterior_band_mm) zmax = std::max(zmax, m.V(v, 2));
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  int n = 0;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (m.V(v, 1) * side > 0 && m.V(v, 0) > xmax - o.posterior_band_mm && m.V(v, 2) > zmax - o.top_band_mm) {
      s += m.V.row(v).transpose();
      ++n;
    }
  return s / n;
}

}  // namespace

CondylarAxis estimate_condylar_axis(const TriMesh& mandible, const CondylarAxisOptions& o) {
  if (mandible.num_vertices() == 0) throw InputError("mandible mesh: no vertices");
  CondylarAxis a;
  a.left = condyle(mandible, 1, o);
  a.right = condyle(mandible, -1, o);
  a.point = 0.5 * (a.left + a.right);
  a.direction = (a.left - a.right).normalized();
  Eigen::Index i = 0;
  mandible.V.col(0).minCoeff(&i);
  a.incisor = mandible.V.row(i).transpose();
  // Orient so that a small positive rotation moves the incisor down.
  const Eigen::Vector3d r = a.incisor - a.point;
  if (a.direction.cross(r).z() > 0) a.direction = -a.direction;
  return a;
}

Eigen::Isometry3d jaw_opening(const CondylarAxis& axis, double degrees) {
  const double rad = degrees * M_PI / 180.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(axis.point);
  t.rotate(Eigen::AngleAxisd(rad, axis.direction));
  t.translate(-axis.point);
  return t;
}

}  // namespace vtrecon
