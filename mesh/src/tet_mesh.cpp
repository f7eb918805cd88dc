#include <vtrecon/mesh/tet_mesh.hpp>

namespace vtrecon {

TriMesh boundary_surface(const TetMesh& m) {
  TriMesh s;
  s.V = m.V;
  s.F = m.B;
  s.labels = m.boundary_labels.size() == m.B.rows() ? m.boundary_labels
                                                    : Eigen::VectorXi::Zero(m.B.rows()).eval();
  s.name = m.name;
  return s;
}

}  // namespace vtrecon
