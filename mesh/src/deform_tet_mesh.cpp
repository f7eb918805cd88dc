#include <vtrecon/mesh/deform_tet_mesh.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>
#include <sstream>
#include <vector>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/signed_volume.hpp>

namespace vtrecon {

namespace {

using SpMat = Eigen::SparseMatrix<double>;

double tet_volume(const TetMesh& m, int t) {
  const Eigen::Vector3d a = m.V.row(m.T(t, 0)), b = m.V.row(m.T(t, 1)), c = m.V.row(m.T(t, 2)),
                        d = m.V.row(m.T(t, 3));
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

// Gradients of the four P1 basis functions of tetrahedron t (rows).
Eigen::Matrix<double, 4, 3> p1_gradients(const TetMesh& m, int t) {
  Eigen::Matrix3d D;
  for (int k = 0; k < 3; ++k) D.col(k) = (m.V.row(m.T(t, k + 1)) - m.V.row(m.T(t, 0))).transpose();
  const Eigen::Matrix3d Dinv = D.inverse();  // rows: gradients of lambda_1..3
  Eigen::Matrix<double, 4, 3> G;
  G.block<3, 3>(1, 0) = Dinv;
  G.row(0) = -Dinv.colwise().sum();
  return G;
}

// Measures the deformed mesh and records which part of the remesh bound it violates, with the numbers.
void apply_quality_bound(TetDeformResult& r, const TetDeformOptions& o, double reference_volume_error) {
  r.quality = tet_quality(r.mesh);
  r.volume_error = r.surface_volume_mm3 > 0 ? (r.quality.volume_mm3 - r.surface_volume_mm3) / r.surface_volume_mm3 : 0;
  std::ostringstream why;
  if (r.quality.inverted > 0) why << r.quality.inverted << " inverted elements; ";
  if (r.quality.min_dihedral_min_deg < o.remesh_min_dihedral_deg)
    why << "min dihedral " << r.quality.min_dihedral_min_deg << " < " << o.remesh_min_dihedral_deg << " degrees; ";
  if (r.quality.radius_edge_max > o.remesh_max_radius_edge)
    why << "radius-edge " << r.quality.radius_edge_max << " > " << o.remesh_max_radius_edge << "; ";
  if (o.remesh_max_volume_error > 0 && std::abs(r.volume_error) > o.remesh_max_volume_error &&
      std::abs(r.volume_error) > std::abs(reference_volume_error) + 1e-4)
    why << "volume " << 100 * r.volume_error << " % off the surface's (bound " << 100 * o.remesh_max_volume_error
        << " %); ";
  r.bound_reason = why.str();
  r.below_bound = !r.bound_reason.empty();
  if (r.below_bound) r.bound_reason.resize(r.bound_reason.size() - 2);
}

}  // namespace

struct TetDeformer::Impl {
  TetMesh reference;
  BoundaryNodeMap map;
  TetDeformOptions options;
  Eigen::MatrixXi faces;             // reference surface faces, to check a frame's surface
  std::vector<int> free_index;       // node -> row of the interior system, -1 for boundary nodes
  std::vector<int> free_nodes;       // interior nodes in row order
  SpMat K_ib;                        // interior x boundary coupling (columns in map.nodes order)
  Eigen::SimplicialLDLT<SpMat> solver;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> affine_fit;  // of [x_b 1] over the reference boundary nodes
  double reference_volume_error = 0;  // the reference mesh's own, against the reference surface

  void assemble();
  void prepare_affine_fit();
  Eigen::Matrix<double, 4, 3> affine_part(const Eigen::MatrixXd& d_b) const;
};

// The least-squares affine fit d(x) ~ [x 1] M of the boundary displacement is factorised once: the boundary nodes of
// a volume mesh are never coplanar, so [x_b 1] has full column rank.
void TetDeformer::Impl::prepare_affine_fit() {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(map.nodes.size()), 4);
  for (size_t k = 0; k < map.nodes.size(); ++k)
    X.row(static_cast<Eigen::Index>(k)) << reference.V.row(map.nodes[k]), 1.0;
  affine_fit.compute(X);
}

Eigen::Matrix<double, 4, 3> TetDeformer::Impl::affine_part(const Eigen::MatrixXd& d_b) const {
  return affine_fit.solve(d_b);
}

void TetDeformer::Impl::assemble() {
  const int n = reference.num_nodes();
  std::vector<int> boundary_col(static_cast<size_t>(n), -1);
  for (size_t k = 0; k < map.nodes.size(); ++k) boundary_col[static_cast<size_t>(map.nodes[k])] = static_cast<int>(k);
  free_index.assign(static_cast<size_t>(n), -1);
  for (int v = 0; v < n; ++v)
    if (boundary_col[static_cast<size_t>(v)] < 0) {
      free_index[static_cast<size_t>(v)] = static_cast<int>(free_nodes.size());
      free_nodes.push_back(v);
    }
  double mean_volume = 0;
  for (int t = 0; t < reference.num_tets(); ++t) mean_volume += tet_volume(reference, t);
  mean_volume /= reference.num_tets();
  std::vector<Eigen::Triplet<double>> ii, ib;
  for (int t = 0; t < reference.num_tets(); ++t) {
    const double vol = tet_volume(reference, t);
    if (!(vol > 0)) throw RunError("deform_tet_mesh: reference tetrahedron " + std::to_string(t) + " has volume " +
                                   std::to_string(vol) + " mm^3 (expected > 0)");
    const double w = std::pow(mean_volume / vol, options.stiffening);
    const Eigen::Matrix<double, 4, 3> G = p1_gradients(reference, t);
    const Eigen::Matrix4d Ke = w * vol * G * G.transpose();
    for (int a = 0; a < 4; ++a) {
      const int ra = free_index[static_cast<size_t>(reference.T(t, a))];
      if (ra < 0) continue;
      for (int b = 0; b < 4; ++b) {
        const int vb = reference.T(t, b);
        const int rb = free_index[static_cast<size_t>(vb)];
        if (rb >= 0) ii.emplace_back(ra, rb, Ke(a, b));
        else ib.emplace_back(ra, boundary_col[static_cast<size_t>(vb)], Ke(a, b));
      }
    }
  }
  const int nf = static_cast<int>(free_nodes.size());
  SpMat K_ii(nf, nf);
  K_ii.setFromTriplets(ii.begin(), ii.end());
  K_ib.resize(nf, static_cast<int>(map.nodes.size()));
  K_ib.setFromTriplets(ib.begin(), ib.end());
  if (nf > 0) {
    solver.compute(K_ii);
    if (solver.info() != Eigen::Success)
      throw RunError("deform_tet_mesh: the Cholesky factorisation of the extension system failed");
  }
}

TetDeformer::TetDeformer(const TetMesh& reference, const TriMesh& reference_surface, const TetDeformOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (reference.num_tets() == 0) throw InputError("deform_tet_mesh: the reference mesh has no tetrahedra");
  if (!(options.stiffening >= 0 && options.stiffening <= 4))
    throw InputError("deform_tet_mesh: stiffening " + std::to_string(options.stiffening) + ", expected 0..4");
  if (!(options.remesh_min_dihedral_deg >= 0 && options.remesh_min_dihedral_deg < 70) ||
      !(options.remesh_max_radius_edge > 0.6) || options.untangle_sweeps < 0 ||
      !(options.remesh_max_volume_error >= 0 && options.remesh_max_volume_error < 1))
    throw InputError("deform_tet_mesh: remesh bounds out of range (min dihedral 0..70 degrees, radius-edge > 0.6, untangle sweeps >= 0, volume error 0..1)");
  impl_->reference = reference;
  impl_->options = options;
  impl_->faces = reference_surface.F;
  impl_->map = map_boundary_nodes(reference, reference_surface);
  impl_->assemble();
  impl_->prepare_affine_fit();
  const Eigen::Vector3d c =
      0.5 * (reference_surface.V.colwise().minCoeff() + reference_surface.V.colwise().maxCoeff()).transpose();
  const double sv = signed_volume(reference_surface, c);
  if (sv > 0) impl_->reference_volume_error = (tet_quality(reference).volume_mm3 - sv) / sv;
}

TetDeformer::~TetDeformer() = default;
TetDeformer::TetDeformer(TetDeformer&&) noexcept = default;
TetDeformer& TetDeformer::operator=(TetDeformer&&) noexcept = default;

const TetMesh& TetDeformer::reference() const { return impl_->reference; }
const BoundaryNodeMap& TetDeformer::boundary_map() const { return impl_->map; }
const TetDeformOptions& TetDeformer::options() const { return impl_->options; }

TetDeformResult TetDeformer::deform(const TriMesh& surface) const {
  const Impl& m = *impl_;
  if (surface.F.rows() != m.faces.rows() || surface.F != m.faces)
    throw InputError("deform_tet_mesh: the frame's surface has other faces than the reference surface (" +
                     std::to_string(surface.num_faces()) + " vs " + std::to_string(m.faces.rows()) +
                     "): the deforming mesh needs fixed surface connectivity");
  const MatrixX3d boundary = mapped_positions(m.map, surface);
  Eigen::MatrixXd d_b(boundary.rows(), 3);
  for (Eigen::Index k = 0; k < boundary.rows(); ++k)
    d_b.row(k) = boundary.row(k) - m.reference.V.row(m.map.nodes[static_cast<size_t>(k)]);
  TetDeformResult r;
  r.mesh = m.reference;
  r.displacement = MatrixX3d::Zero(m.reference.num_nodes(), 3);
  for (Eigen::Index k = 0; k < boundary.rows(); ++k) {
    const int v = m.map.nodes[static_cast<size_t>(k)];
    r.mesh.V.row(v) = boundary.row(k);
    r.displacement.row(v) = d_b.row(k);
  }
  if (!m.free_nodes.empty()) {
    // The affine part of the boundary motion moves every interior node exactly; only the rest is extended by the
    // stiffened Laplacian, whose element weights would otherwise bend an affine field (header).
    const Eigen::Matrix<double, 4, 3> M = m.affine_part(d_b);
    Eigen::MatrixXd residual_b = d_b;
    for (size_t k = 0; k < m.map.nodes.size(); ++k)
      residual_b.row(static_cast<Eigen::Index>(k)) -=
          m.reference.V.row(m.map.nodes[k]) * M.topRows<3>() + M.row(3);
    const Eigen::MatrixXd d_i = m.solver.solve(-(m.K_ib * residual_b));
    for (size_t k = 0; k < m.free_nodes.size(); ++k) {
      const int v = m.free_nodes[k];
      const Eigen::RowVector3d d =
          d_i.row(static_cast<Eigen::Index>(k)) + m.reference.V.row(v) * M.topRows<3>() + M.row(3);
      r.displacement.row(v) = d;
      r.mesh.V.row(v) = m.reference.V.row(v) + d;
    }
  }
  const Eigen::Vector3d centre = 0.5 * (surface.V.colwise().minCoeff() + surface.V.colwise().maxCoeff()).transpose();
  r.surface_volume_mm3 = signed_volume(surface, centre);
  apply_quality_bound(r, m.options, m.reference_volume_error);
  if (r.below_bound && m.options.untangle_sweeps > 0) {
    const MatrixX3d extended = r.mesh.V;
    UntangleOptions uo;
    uo.max_sweeps = m.options.untangle_sweeps;
    uo.bad_dihedral_deg = m.options.remesh_min_dihedral_deg + 1.0;
    r.untangled = true;
    r.bound_reason_before_untangle = r.bound_reason;
    r.untangle = untangle_tet_mesh(r.mesh, surface, m.map, uo);
    for (int v = 0; v < r.mesh.num_nodes(); ++v)
      if (r.mesh.V.row(v) != extended.row(v)) r.displacement.row(v) = r.mesh.V.row(v) - m.reference.V.row(v);
    apply_quality_bound(r, m.options, m.reference_volume_error);
  }
  return r;
}

}  // namespace vtrecon
