#include <vtrecon/acoustics/acoustic_mesh.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <unordered_map>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>

namespace vtrecon::acoustics {
namespace {

constexpr int kTetEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
constexpr int kTriEdges[3][2] = {{0, 1}, {1, 2}, {2, 0}};

std::string mesh_name(const TetMesh& m) { return m.name.empty() ? std::string("(unnamed)") : m.name; }

void require_inlet_outlet(const TetMesh& mesh) {
  bool inlet = false, outlet = false;
  std::set<std::string> found;
  for (int f = 0; f < mesh.num_boundary_faces(); ++f) {
    const int l = mesh.boundary_labels[f];
    inlet |= l == surface_label::inlet;
    outlet |= l == surface_label::outlet;
    found.insert(surface_label_name(l));
  }
  if (inlet && outlet) return;
  std::string list;
  for (const auto& s : found) list += (list.empty() ? "" : ", ") + s;
  throw InputError("acoustics3d: mesh '" + mesh_name(mesh) + "' has no boundary group named " +
                   (inlet ? "outlet" : (outlet ? "inlet" : "inlet or outlet")) + " (groups found: " +
                   (list.empty() ? "none" : list) + "); expected physical groups named inlet and outlet");
}

double signed_volume(const TetMesh& m, int t) {
  const Eigen::Vector3d a = m.V.row(m.T(t, 0)), b = m.V.row(m.T(t, 1)), c = m.V.row(m.T(t, 2)),
                        d = m.V.row(m.T(t, 3));
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

void require_positive_tets(const TetMesh& mesh) {
  double total = 0.0;
  for (int t = 0; t < mesh.num_tets(); ++t) total += std::abs(signed_volume(mesh, t));
  const double tiny = 1e-12 * total / std::max(1, mesh.num_tets());
  int bad = 0, first = -1;
  double first_volume = 0.0;
  for (int t = 0; t < mesh.num_tets(); ++t) {
    const double v = signed_volume(mesh, t);
    if (v <= tiny) {
      if (bad++ == 0) first = t, first_volume = v;
    }
  }
  if (bad > 0)
    throw InputError("acoustics3d: mesh '" + mesh_name(mesh) + "': " + std::to_string(bad) + " of " +
                     std::to_string(mesh.num_tets()) + " tetrahedra are inverted or flat (first: element " +
                     std::to_string(first) + ", signed volume " + std::to_string(first_volume) +
                     " mm^3); expected positively oriented tetrahedra");
}

BoundaryGroup group_of(int label) {
  if (label == surface_label::inlet) return BoundaryGroup::inlet;
  if (label == surface_label::outlet) return BoundaryGroup::outlet;
  if (label == radiation_baffle_label) return BoundaryGroup::baffle_plane;
  if (label == radiation_far_label) return BoundaryGroup::far_field;
  return BoundaryGroup::wall;
}

// Mid-edge nodes shared between elements and faces: edge (i, j) -> new node index.
class MidNodes {
 public:
  explicit MidNodes(std::vector<Eigen::Vector3d>& nodes) : nodes_(nodes) {}
  int operator()(int i, int j) {
    const auto key = (static_cast<unsigned long long>(std::min(i, j)) << 32) | static_cast<unsigned>(std::max(i, j));
    auto [it, inserted] = index_.emplace(key, static_cast<int>(nodes_.size()));
    if (inserted) nodes_.push_back(0.5 * (nodes_[i] + nodes_[j]));
    return it->second;
  }

 private:
  std::vector<Eigen::Vector3d>& nodes_;
  std::unordered_map<unsigned long long, int> index_;
};

}  // namespace

AcousticMesh make_acoustic_mesh(const TetMesh& mesh, const AcousticMeshOptions& options) {
  if (options.order != 1 && options.order != 2)
    throw InputError("acoustics3d: element order " + std::to_string(options.order) + "; expected 1 or 2");
  if (mesh.num_tets() == 0) throw InputError("acoustics3d: mesh '" + mesh_name(mesh) + "' has no tetrahedra");
  require_inlet_outlet(mesh);
  require_positive_tets(mesh);

  // Compact the used nodes (geometry points a reader keeps would make the matrices singular), mm -> m.
  std::vector<int> index(static_cast<size_t>(mesh.num_nodes()), -1);
  std::vector<Eigen::Vector3d> nodes;
  auto use = [&](int v) {
    if (index[static_cast<size_t>(v)] < 0) {
      index[static_cast<size_t>(v)] = static_cast<int>(nodes.size());
      nodes.push_back(mesh.V.row(v).transpose() * 1e-3);
    }
    return index[static_cast<size_t>(v)];
  };
  AcousticMesh out;
  out.order = options.order;
  out.name = mesh_name(mesh);
  const int nt = mesh.num_tets(), nf = mesh.num_boundary_faces();
  out.elements.resize(nt, options.order == 1 ? 4 : 10);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) out.elements(t, k) = use(mesh.T(t, k));
  out.faces.resize(nf, options.order == 1 ? 3 : 6);
  out.face_label.resize(nf);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      if (index[static_cast<size_t>(mesh.B(f, k))] < 0)
        throw InputError("acoustics3d: mesh '" + out.name + "': boundary triangle " + std::to_string(f) +
                         " uses node " + std::to_string(mesh.B(f, k)) + ", which no tetrahedron uses");
      out.faces(f, k) = index[static_cast<size_t>(mesh.B(f, k))];
    }
    out.face_label[f] = mesh.boundary_labels[f];
    out.face_group.push_back(group_of(mesh.boundary_labels[f]));
  }
  if (options.order == 2) {
    MidNodes mid(nodes);
    for (int t = 0; t < nt; ++t)
      for (int e = 0; e < 6; ++e)
        out.elements(t, 4 + e) = mid(out.elements(t, kTetEdges[e][0]), out.elements(t, kTetEdges[e][1]));
    for (int f = 0; f < nf; ++f)
      for (int e = 0; e < 3; ++e) out.faces(f, 3 + e) = mid(out.faces(f, kTriEdges[e][0]), out.faces(f, kTriEdges[e][1]));
  }
  out.nodes.resize(static_cast<Eigen::Index>(nodes.size()), 3);
  for (size_t i = 0; i < nodes.size(); ++i) out.nodes.row(static_cast<Eigen::Index>(i)) = nodes[i].transpose();
  return out;
}

MeshResolution mesh_resolution(const AcousticMesh& mesh, double c, double nodes_per_wavelength) {
  MeshResolution r;
  double sum = 0.0;
  long count = 0;
  for (int t = 0; t < mesh.num_elements(); ++t)
    for (const auto& e : kTetEdges) {
      const double h = (mesh.nodes.row(mesh.elements(t, e[0])) - mesh.nodes.row(mesh.elements(t, e[1]))).norm();
      r.longest_edge = std::max(r.longest_edge, h);
      sum += h;
      ++count;
    }
  r.mean_edge = count ? sum / static_cast<double>(count) : 0.0;
  if (r.longest_edge > 0) r.f_max_resolved = c * mesh.order / (nodes_per_wavelength * r.longest_edge);
  return r;
}

std::string resolution_warning(const AcousticMesh& mesh, double c, double f_max, double nodes_per_wavelength) {
  const MeshResolution r = mesh_resolution(mesh, c, nodes_per_wavelength);
  if (f_max <= r.f_max_resolved) return "";
  char line[400];
  std::snprintf(line, sizeof line,
                "acoustics3d: mesh '%s' resolves only up to %.0f Hz with %s elements (%.0f nodes per wavelength "
                "along its longest edge, %.2f mm); f_max = %.0f Hz is beyond it: refine the mesh%s or lower f_max",
                mesh.name.c_str(), r.f_max_resolved, mesh.order == 1 ? "linear" : "quadratic", nodes_per_wavelength,
                r.longest_edge * 1e3, f_max, mesh.order == 1 ? ", use quadratic elements (--order 2)" : "");
  return line;
}

}  // namespace vtrecon::acoustics
