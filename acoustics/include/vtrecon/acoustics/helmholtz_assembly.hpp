#pragma once
// Finite-element matrices of the Helmholtz equation on an AcousticMesh (SI units):
//   K_ij = int grad N_i . grad N_j dV,  M_ij = int N_i N_j dV,  and the boundary mass matrices and load vectors
//   int_wall N_i N_j dA, int_outlet N_i N_j dA, int_inlet N_i dA, int_outlet N_i dA.
// Every matrix shares one sparsity pattern (the node graph of the elements), so a frequency's system matrix is a
// sum over value arrays and a direct solver's symbolic analysis is done once. Affine elements (all linear ones,
// quadratic ones with straight edges) use exact reference integrals; curved quadratic elements a collapsed
// 4x4x4 Gauss-Legendre rule (exact for the mass matrix of affine elements). Re-assembling after nodes moved
// (a deforming mesh) reuses nothing but is a single pass over the elements.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <vtrecon/acoustics/acoustic_mesh.hpp>

namespace vtrecon::acoustics {

struct HelmholtzMatrices {
  Eigen::SparseMatrix<double> stiffness;    // K, m (compressed, column-major, symmetric, full pattern)
  Eigen::SparseMatrix<double> mass;         // M, m^3
  Eigen::SparseMatrix<double> wall_mass;    // m^2, over wall faces
  Eigen::SparseMatrix<double> outlet_mass;  // m^2, over outlet faces
  // Radiation domain only (zero-valued otherwise, same pattern):
  Eigen::SparseMatrix<double> far_mass;     // m^2, int_far N_i N_j dA over the absorbing hemisphere
  Eigen::SparseMatrix<double> far_stiffness;  // m^0, int_far grad_s N_i . grad_s N_j dA (surface gradients)
  Eigen::SparseMatrix<double> interface_stiffness;  // m, K of the cavity elements touching an outlet node
  Eigen::SparseMatrix<double> interface_mass;       // m^3, M of the same elements (the lips' consistent flux)
  Eigen::VectorXd inlet_load;               // m^2, int_inlet N_i dA
  Eigen::VectorXd outlet_load;              // m^2, int_outlet N_i dA
  double volume = 0, inlet_area = 0, outlet_area = 0, wall_area = 0;  // m^3, m^2
  double baffle_area = 0, far_area = 0, radiation_volume = 0;          // m^2, m^3 (radiation domain)
  int curved_elements = 0;                  // elements integrated with the full quadrature
};

// Throws InputError when a curved quadratic element's Jacobian is not positive at a quadrature point.
HelmholtzMatrices assemble_helmholtz(const AcousticMesh& mesh);

}  // namespace vtrecon::acoustics
