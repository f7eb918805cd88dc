#include <vtrecon/acoustics/wall_pressure.hpp>

#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {

WallPressure wall_pressure(const AcousticMesh& mesh, const Eigen::VectorXcd& p) {
  if (p.size() != mesh.num_nodes())
    throw RunError("wall_pressure: " + std::to_string(p.size()) + " values for " + std::to_string(mesh.num_nodes()) +
                   " nodes of '" + mesh.name + "'");
  std::vector<int> faces, vertex_of(mesh.num_nodes(), -1), node_of;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const BoundaryGroup g = mesh.face_group[f];
    if (g == BoundaryGroup::baffle_plane || g == BoundaryGroup::far_field) continue;
    faces.push_back(f);
    for (int k = 0; k < 3; ++k)
      if (int& v = vertex_of[mesh.faces(f, k)]; v < 0) {
        v = static_cast<int>(node_of.size());
        node_of.push_back(mesh.faces(f, k));
      }
  }
  WallPressure w;
  w.surface.name = mesh.name;
  w.surface.V.resize(static_cast<long>(node_of.size()), 3);
  w.abs_p.resize(node_of.size());
  for (size_t i = 0; i < node_of.size(); ++i) {
    w.surface.V.row(static_cast<long>(i)) = mesh.nodes.row(node_of[i]) * 1e3;  // m -> mm
    w.abs_p[i] = std::abs(p[node_of[i]]);
  }
  w.surface.F.resize(static_cast<long>(faces.size()), 3);
  w.surface.labels.resize(static_cast<long>(faces.size()));
  for (size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) w.surface.F(static_cast<long>(i), k) = vertex_of[mesh.faces(faces[i], k)];
    w.surface.labels[static_cast<long>(i)] = mesh.face_label.size() ? mesh.face_label[faces[i]] : 0;
  }
  return w;
}

}  // namespace vtrecon::acoustics
