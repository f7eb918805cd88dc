#include <vtrecon/acoustics/helmholtz_assembly.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {
namespace {

constexpr int kTetEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
constexpr int kTriEdges[3][2] = {{0, 1}, {1, 2}, {2, 0}};

struct QuadPoint {
  Eigen::Vector3d x;  // reference coordinates (xi, eta, zeta) or (s, t, 0)
  double w;           // weight, sums to the reference measure (1/6 or 1/2)
};

// 4-point Gauss-Legendre on [0, 1].
constexpr double kGaussX[4] = {0.5 - 0.4305681557970263, 0.5 - 0.1699905217924281, 0.5 + 0.1699905217924281,
                               0.5 + 0.4305681557970263};
constexpr double kGaussW[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269};

// Collapsed (Duffy) product rule on the reference tetrahedron: xi = u, eta = v(1-u), zeta = w(1-u)(1-v).
std::vector<QuadPoint> tet_rule() {
  std::vector<QuadPoint> q;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        const double u = kGaussX[i], v = kGaussX[j], w = kGaussX[k];
        q.push_back({{u, v * (1 - u), w * (1 - u) * (1 - v)},
                     kGaussW[i] * kGaussW[j] * kGaussW[k] * (1 - u) * (1 - u) * (1 - v)});
      }
  return q;
}
std::vector<QuadPoint> tri_rule() {
  std::vector<QuadPoint> q;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double u = kGaussX[i], v = kGaussX[j];
      q.push_back({{u, v * (1 - u), 0.0}, kGaussW[i] * kGaussW[j] * (1 - u)});
    }
  return q;
}

// Shape functions and reference gradients (rows: nodes, columns: d/dxi, d/deta, d/dzeta).
void tet_shape(int order, const Eigen::Vector3d& r, Eigen::VectorXd& N, Eigen::MatrixX3d& dN) {
  const double l[4] = {1 - r[0] - r[1] - r[2], r[0], r[1], r[2]};
  const Eigen::Vector3d dl[4] = {{-1, -1, -1}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int n = order == 1 ? 4 : 10;
  N.resize(n);
  dN.resize(n, 3);
  for (int i = 0; i < 4; ++i) {
    N[i] = order == 1 ? l[i] : l[i] * (2 * l[i] - 1);
    dN.row(i) = (order == 1 ? 1.0 : 4 * l[i] - 1) * dl[i].transpose();
  }
  if (order == 1) return;
  for (int e = 0; e < 6; ++e) {
    const int a = kTetEdges[e][0], b = kTetEdges[e][1];
    N[4 + e] = 4 * l[a] * l[b];
    dN.row(4 + e) = 4 * (l[a] * dl[b] + l[b] * dl[a]).transpose();
  }
}
void tri_shape(int order, double s, double t, Eigen::VectorXd& N, Eigen::MatrixX2d& dN) {
  const double l[3] = {1 - s - t, s, t};
  const Eigen::Vector2d dl[3] = {{-1, -1}, {1, 0}, {0, 1}};
  const int n = order == 1 ? 3 : 6;
  N.resize(n);
  dN.resize(n, 2);
  for (int i = 0; i < 3; ++i) {
    N[i] = order == 1 ? l[i] : l[i] * (2 * l[i] - 1);
    dN.row(i) = (order == 1 ? 1.0 : 4 * l[i] - 1) * dl[i].transpose();
  }
  if (order == 1) return;
  for (int e = 0; e < 3; ++e) {
    const int a = kTriEdges[e][0], b = kTriEdges[e][1];
    N[3 + e] = 4 * l[a] * l[b];
    dN.row(3 + e) = 4 * (l[a] * dl[b] + l[b] * dl[a]).transpose();
  }
}

// Reference integrals of an affine element: M_ref = int N N^T, R[a][b] = int dN_a dN_b^T over the reference tet.
struct ReferenceIntegrals {
  Eigen::MatrixXd mass;
  std::array<std::array<Eigen::MatrixXd, 3>, 3> grad;
};
ReferenceIntegrals reference_integrals(int order, const std::vector<QuadPoint>& rule) {
  const int n = order == 1 ? 4 : 10;
  ReferenceIntegrals ref;
  ref.mass = Eigen::MatrixXd::Zero(n, n);
  for (auto& row : ref.grad)
    for (auto& m : row) m = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd N;
  Eigen::MatrixX3d dN;
  for (const auto& q : rule) {
    tet_shape(order, q.x, N, dN);
    ref.mass += q.w * N * N.transpose();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) ref.grad[a][b] += q.w * dN.col(a) * dN.col(b).transpose();
  }
  return ref;
}

// The node graph of the elements as a compressed column-major pattern with zero values.
Eigen::SparseMatrix<double> node_pattern(const AcousticMesh& mesh) {
  const int n = mesh.num_nodes(), ne = static_cast<int>(mesh.elements.cols());
  std::vector<std::vector<int>> adj(static_cast<size_t>(n));
  for (int t = 0; t < mesh.num_elements(); ++t)
    for (int i = 0; i < ne; ++i)
      for (int j = 0; j < ne; ++j) adj[static_cast<size_t>(mesh.elements(t, j))].push_back(mesh.elements(t, i));
  Eigen::SparseMatrix<double> P(n, n);
  std::vector<int> outer(static_cast<size_t>(n) + 1, 0);
  for (int c = 0; c < n; ++c) {
    auto& a = adj[static_cast<size_t>(c)];
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    outer[static_cast<size_t>(c) + 1] = outer[static_cast<size_t>(c)] + static_cast<int>(a.size());
  }
  P.resizeNonZeros(outer.back());
  for (int c = 0; c <= n; ++c) P.outerIndexPtr()[c] = outer[static_cast<size_t>(c)];
  for (int c = 0; c < n; ++c)
    std::copy(adj[static_cast<size_t>(c)].begin(), adj[static_cast<size_t>(c)].end(),
              P.innerIndexPtr() + outer[static_cast<size_t>(c)]);
  std::fill(P.valuePtr(), P.valuePtr() + P.nonZeros(), 0.0);
  return P;
}

// Index of entry (row, col) in the value array of the pattern.
int slot(const Eigen::SparseMatrix<double>& P, int row, int col) {
  const int* begin = P.innerIndexPtr() + P.outerIndexPtr()[col];
  const int* end = P.innerIndexPtr() + P.outerIndexPtr()[col + 1];
  return static_cast<int>(std::lower_bound(begin, end, row) - P.innerIndexPtr());
}

void scatter(Eigen::SparseMatrix<double>& A, const int* dofs, int n, const Eigen::MatrixXd& local) {
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) A.valuePtr()[slot(A, dofs[i], dofs[j])] += local(i, j);
}

bool is_affine(const AcousticMesh& mesh, int t) {
  if (mesh.order == 1) return true;
  const auto& E = mesh.elements;
  const double h = (mesh.nodes.row(E(t, 1)) - mesh.nodes.row(E(t, 0))).norm();
  for (int e = 0; e < 6; ++e) {
    const Eigen::RowVector3d mid = 0.5 * (mesh.nodes.row(E(t, kTetEdges[e][0])) + mesh.nodes.row(E(t, kTetEdges[e][1])));
    if ((mesh.nodes.row(E(t, 4 + e)) - mid).norm() > 1e-9 * h) return false;
  }
  return true;
}

Eigen::MatrixXd element_coords(const AcousticMesh& mesh, int t) {
  Eigen::MatrixXd X(mesh.elements.cols(), 3);
  for (int i = 0; i < X.rows(); ++i) X.row(i) = mesh.nodes.row(mesh.elements(t, i));
  return X;
}

// Affine element: J = [x1-x0, x2-x0, x3-x0]; grad N = J^-T dN_ref.
double affine_element(const AcousticMesh& mesh, int t, const ReferenceIntegrals& ref, Eigen::MatrixXd& Ke,
                      Eigen::MatrixXd& Me) {
  const Eigen::MatrixXd X = element_coords(mesh, t);
  Eigen::Matrix3d J;
  for (int a = 0; a < 3; ++a) J.col(a) = (X.row(a + 1) - X.row(0)).transpose();
  const double det = J.determinant();
  const Eigen::Matrix3d Ji = J.inverse();
  const Eigen::Matrix3d G = det * Ji * Ji.transpose();
  Ke.setZero(ref.mass.rows(), ref.mass.cols());
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) Ke += G(a, b) * ref.grad[a][b];
  Me = det * ref.mass;
  return det / 6.0;
}

double curved_element(const AcousticMesh& mesh, int t, const std::vector<QuadPoint>& rule, Eigen::MatrixXd& Ke,
                      Eigen::MatrixXd& Me) {
  const Eigen::MatrixXd X = element_coords(mesh, t);
  Ke.setZero(10, 10);
  Me.setZero(10, 10);
  Eigen::VectorXd N;
  Eigen::MatrixX3d dN;
  double volume = 0.0;
  for (const auto& q : rule) {
    tet_shape(2, q.x, N, dN);
    const Eigen::Matrix3d J = X.transpose() * dN;  // J(k, a) = d x_k / d xi_a
    const double det = J.determinant();
    if (!(det > 0))
      throw InputError("acoustics3d: mesh '" + mesh.name + "': quadratic element " + std::to_string(t) +
                       " is inverted at a quadrature point (Jacobian " + std::to_string(det) +
                       "); expected mid-edge nodes that keep every element positive");
    const Eigen::MatrixX3d g = dN * J.inverse();  // rows: physical gradients
    Ke += (q.w * det) * g * g.transpose();
    Me += (q.w * det) * N * N.transpose();
    volume += q.w * det;
  }
  return volume;
}

// Surface mass matrix and load of one boundary triangle (isoparametric for quadratic faces).
double face_integrals(const AcousticMesh& mesh, int f, const std::vector<QuadPoint>& rule, Eigen::MatrixXd& Mf,
                      Eigen::VectorXd& Lf) {
  const int n = static_cast<int>(mesh.faces.cols());
  Eigen::MatrixXd X(n, 3);
  for (int i = 0; i < n; ++i) X.row(i) = mesh.nodes.row(mesh.faces(f, i));
  Mf.setZero(n, n);
  Lf.setZero(n);
  Eigen::VectorXd N;
  Eigen::MatrixX2d dN;
  double area = 0.0;
  for (const auto& q : rule) {
    tri_shape(mesh.order, q.x[0], q.x[1], N, dN);
    const Eigen::MatrixXd T = X.transpose() * dN;  // 3 x 2 tangents
    const double dA = Eigen::Vector3d(T.col(0)).cross(Eigen::Vector3d(T.col(1))).norm();
    Mf += (q.w * dA) * N * N.transpose();
    Lf += (q.w * dA) * N;
    area += q.w * dA;
  }
  return area;
}

// int grad_s N_i . grad_s N_j dA of one boundary triangle: with tangents T (3 x 2) and metric g = T^T T, the
// surface gradient of N_i is T g^-1 dN_i, so the integrand is dN_i g^-1 dN_j^T.
Eigen::MatrixXd face_surface_stiffness(const AcousticMesh& mesh, int f, const std::vector<QuadPoint>& rule) {
  const int n = static_cast<int>(mesh.faces.cols());
  Eigen::MatrixXd X(n, 3);
  for (int i = 0; i < n; ++i) X.row(i) = mesh.nodes.row(mesh.faces(f, i));
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd N;
  Eigen::MatrixX2d dN;
  for (const auto& q : rule) {
    tri_shape(mesh.order, q.x[0], q.x[1], N, dN);
    const Eigen::MatrixXd T = X.transpose() * dN;
    const Eigen::Matrix2d g = T.transpose() * T;
    const double dA = std::sqrt(g.determinant());
    S += (q.w * dA) * dN * g.inverse() * dN.transpose();
  }
  return S;
}

// Per node: 1 on an outlet face of a mesh with a radiation domain (the lips' interface), else 0.
std::vector<char> interface_nodes(const AcousticMesh& mesh) {
  std::vector<char> on(static_cast<size_t>(mesh.num_nodes()), 0);
  if (mesh.radiation_first_element < 0) return on;
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (mesh.face_group[static_cast<size_t>(f)] == BoundaryGroup::outlet)
      for (int k = 0; k < mesh.faces.cols(); ++k) on[static_cast<size_t>(mesh.faces(f, k))] = 1;
  return on;
}
bool touches(const std::vector<char>& on, const std::vector<int>& dofs) {
  for (int i : dofs)
    if (on[static_cast<size_t>(i)]) return true;
  return false;
}

void assemble_faces(const AcousticMesh& mesh, HelmholtzMatrices& H) {
  const auto rule = tri_rule();
  H.inlet_load = Eigen::VectorXd::Zero(mesh.num_nodes());
  H.outlet_load = Eigen::VectorXd::Zero(mesh.num_nodes());
  Eigen::MatrixXd Mf;
  Eigen::VectorXd Lf;
  const int n = static_cast<int>(mesh.faces.cols());
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const double area = face_integrals(mesh, f, rule, Mf, Lf);
    std::vector<int> d(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) d[static_cast<size_t>(i)] = mesh.faces(f, i);
    switch (mesh.face_group[static_cast<size_t>(f)]) {
      case BoundaryGroup::inlet:
        H.inlet_area += area;
        for (int i = 0; i < n; ++i) H.inlet_load[d[static_cast<size_t>(i)]] += Lf[i];
        break;
      case BoundaryGroup::outlet:
        H.outlet_area += area;
        for (int i = 0; i < n; ++i) H.outlet_load[d[static_cast<size_t>(i)]] += Lf[i];
        scatter(H.outlet_mass, d.data(), n, Mf);
        break;
      case BoundaryGroup::wall:
        H.wall_area += area;
        scatter(H.wall_mass, d.data(), n, Mf);
        break;
      case BoundaryGroup::baffle_plane:  // rigid: dp/dn = 0
        H.baffle_area += area;
        break;
      case BoundaryGroup::far_field:
        H.far_area += area;
        scatter(H.far_mass, d.data(), n, Mf);
        scatter(H.far_stiffness, d.data(), n, face_surface_stiffness(mesh, f, rule));
        break;
    }
  }
}

}  // namespace

HelmholtzMatrices assemble_helmholtz(const AcousticMesh& mesh) {
  HelmholtzMatrices H;
  H.stiffness = node_pattern(mesh);
  H.mass = H.wall_mass = H.outlet_mass = H.far_mass = H.far_stiffness = H.stiffness;
  H.interface_stiffness = H.interface_mass = H.stiffness;
  const std::vector<char> interface = interface_nodes(mesh);
  const auto rule = tet_rule();
  const ReferenceIntegrals ref = reference_integrals(mesh.order, rule);
  const int n = static_cast<int>(mesh.elements.cols());
  Eigen::MatrixXd Ke, Me;
  std::vector<int> d(static_cast<size_t>(n));
  for (int t = 0; t < mesh.num_elements(); ++t) {
    const bool affine = is_affine(mesh, t);
    H.volume += affine ? affine_element(mesh, t, ref, Ke, Me) : curved_element(mesh, t, rule, Ke, Me);
    H.curved_elements += affine ? 0 : 1;
    for (int i = 0; i < n; ++i) d[static_cast<size_t>(i)] = mesh.elements(t, i);
    scatter(H.stiffness, d.data(), n, Ke);
    scatter(H.mass, d.data(), n, Me);
    if (mesh.radiation_first_element >= 0 && t >= mesh.radiation_first_element)
      H.radiation_volume += Me.sum();  // sum of M_e = element volume
    else if (touches(interface, d))
      scatter(H.interface_stiffness, d.data(), n, Ke), scatter(H.interface_mass, d.data(), n, Me);
  }
  assemble_faces(mesh, H);
  return H;
}

}  // namespace vtrecon::acoustics
