#pragma once
// Frequency-domain 3D Helmholtz solver (SI units, time convention e^{j w t}):
//   laplacian(p) + k^2 p = 0 in the cavity, k = w / c,
//   inlet (glottis):  dp/dn = j w rho u_in   (n outward; a uniform normal velocity u_in = U_in / A_inlet INTO the
//                     cavity, U_in = 1 m^3/s, so every response is per unit glottal volume velocity),
//   walls:            rigid (dp/dn = 0) or locally reacting, dp/dn = -j w rho p / Z_w with
//                     Z_w = r_w + j w m_w + k_w / (j w) (WallConstants of the 1D model, per unit area),
//   outlet (lips):    zero:   p = 0 (the thesis' variant A);
//                     baffle: dp/dn = -j w rho p / (A_out Z_rad(w)), Z_rad the 1D model's piston in an infinite
//                             baffle (Pa s/m^3, from radiation_impedance) applied as a local specific impedance;
//                     rigid:  dp/dn = 0 (a closed-closed tube; for verification);
//                     radiation: the mesh continues into a half-ball beyond an infinite rigid baffle through the
//                             outlet plane (build_radiation_domain.hpp); on its hemisphere r = R the second-order
//                             Bayliss-Turkel condition (BGT2; abc_order 1: Sommerfeld-BGT1)
//                               dp/dr = -(jk + 1/R) p + lap_s p / (2 (1/R + jk)),   lap_s the surface Laplacian,
//                             exact for the outgoing monopole and dipole terms of the multipole expansion. The rim
//                             term of the surface integration by parts vanishes (dp/dn = 0 on the baffle).
// Weak form: (K - k^2 M + j w rho / Z_w W + j w rho / (A_out Z_rad) O + (jk + 1/R) F + S_F / (2 (1/R + jk))) p
//            = j w rho u_in L_in, F and S_F the hemisphere's mass and surface-stiffness matrices.
// Responses: U_out (volume velocity through the outlet: for `zero` the consistent boundary flux of the Dirichlet
// rows, for `radiation` the consistent flux of the cavity elements' rows at the outlet nodes, else int p / z dA),
// P_out = mean outlet pressure (zero for `zero`; for `radiation` the mean over the lips' interface face), P_in = mean inlet pressure (input
// impedance), P_rad = j w rho U_out / (4 pi r) (the 1D model's simple-source radiated pressure).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include <vtrecon/acoustics/acoustic_mesh.hpp>
#include <vtrecon/acoustics/helmholtz_assembly.hpp>
#include <vtrecon/acoustics/tube_model.hpp>

namespace vtrecon::acoustics {

enum class OutletCondition { zero, baffle, rigid, radiation };
enum class WallCondition { rigid, impedance };
enum class LinearSolverKind { umfpack, sparse_lu };
std::string to_string(OutletCondition);
std::string to_string(WallCondition);
std::string to_string(LinearSolverKind);
OutletCondition parse_outlet_condition(const std::string& s, const std::string& what = "outlet");
WallCondition parse_wall_condition(const std::string& s, const std::string& what = "wall");
LinearSolverKind parse_linear_solver(const std::string& s, const std::string& what = "solver");

struct Helmholtz3dOptions {
  OutletCondition outlet = OutletCondition::zero;    // the thesis' reference variant A
  WallCondition wall = WallCondition::impedance;     // thesis variant B: the 1D model's yielding wall
  AirConstants air;                                  // rho = 1.14 kg/m^3, c = 350 m/s: the 1D model's
  WallConstants wall_constants;                      // 24 kg/m^2, 5e4 Pa s/m, 1e6 Pa/m: the 1D model's
  double radiation_distance = 1.0;                   // m, for P_rad (as the 1D model)
  LinearSolverKind solver = LinearSolverKind::umfpack;  // SuiteSparse UMFPACK; sparse_lu: Eigen's own
  int threads = 0;                                   // TBB threads for a sweep; 0: TBB's default (all cores)
  int abc_order = 2;  // radiation outlet: 2 (BGT2, exact for monopole + dipole terms) or 1 (BGT1, monopole)
};

// Everything a frequency solve needs, assembled once per mesh (plain data).
struct HelmholtzSystem {
  AcousticMesh mesh;
  HelmholtzMatrices matrices;
  Helmholtz3dOptions options;
  std::vector<char> dirichlet;  // per node: 1 on a p = 0 outlet
  std::vector<int> interface_nodes;  // radiation outlet: the nodes of the outlet faces (the lips' interface)
};

HelmholtzSystem build_helmholtz_system(AcousticMesh mesh, const Helmholtz3dOptions& options);

struct Response3d {
  double frequency = 0;  // Hz
  cplx u_out;            // U_out / U_in
  cplx p_out;            // mean outlet pressure / U_in, Pa s/m^3
  cplx p_in;             // mean inlet pressure / U_in (input impedance), Pa s/m^3
  cplx p_radiated;       // j w rho U_out / (4 pi r) / U_in, Pa s/m^3
};

// The scalar coefficients of a frequency's system: A = K - k2 M + wall W + outlet O, b = source L_in.
struct HelmholtzCoefficients {
  cplx k2 = 0.0;      // k^2, 1/m^2
  cplx wall = 0.0;    // j w rho / Z_w (0 for rigid walls)
  cplx outlet = 0.0;  // j w rho / (A_out Z_rad) (baffle only)
  cplx far = 0.0;     // jk + 1/R, on the far-field mass matrix (radiation only), 1/m
  cplx far_surface = 0.0;  // 1 / (2 (1/R + jk)), on the far-field surface stiffness (radiation, BGT2), m
  cplx source = 0.0;  // j w rho u_in, u_in = 1 / A_inlet
};
// At a (possibly complex) frequency f (Hz); the baffle impedance is evaluated at Re f.
HelmholtzCoefficients coefficients_at(const HelmholtzSystem& s, cplx f);
// A for given coefficients (Dirichlet rows/columns identity).
void system_matrix(const HelmholtzSystem& s, const HelmholtzCoefficients& c, Eigen::SparseMatrix<cplx>& A);
// T v = (K - k2 M + wall W + outlet O + far F + far_surface S_F) v without the Dirichlet treatment.
Eigen::VectorXcd apply_operator(const HelmholtzSystem& s, const HelmholtzCoefficients& c, const Eigen::VectorXcd& v);

// A sparse direct solver (UMFPACK or Eigen SparseLU) that analyses the pattern on its first solve and only
// factorises afterwards; one per thread.
class DirectSolver {
 public:
  explicit DirectSolver(LinearSolverKind kind);
  ~DirectSolver();
  DirectSolver(DirectSolver&&) noexcept;
  Eigen::VectorXcd solve(const Eigen::SparseMatrix<cplx>& A, const Eigen::VectorXcd& b);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The system matrix and right-hand side at f (Dirichlet rows/columns replaced by identity, same pattern at every f).
void system_at(const HelmholtzSystem& s, double f, Eigen::SparseMatrix<cplx>& A, Eigen::VectorXcd& b);
// Pressure (Pa per m^3/s of U_in) at every node at f; RunError if the factorisation fails.
Eigen::VectorXcd solve_pressure(const HelmholtzSystem& s, double f);
Response3d response_of(const HelmholtzSystem& s, double f, const Eigen::VectorXcd& p);

struct Sweep3d {
  std::vector<Response3d> response;  // ascending frequency
  double seconds = 0;                // wall time of the sweep
};
// Solves every frequency (Hz, > 0), spread over TBB threads (one factorisation object per thread, symbolic analysis
// once per thread).
Sweep3d sweep_frequencies(const HelmholtzSystem& s, const std::vector<double>& frequencies);

// The responses as the 1D model's TransferFunction (u_lips = U_out/U_in, p_lips = P_out, p_radiated, z_in = P_in),
// so find_formants-style plotting and CSV code applies.
TransferFunction to_transfer_function(const Sweep3d& sweep);

}  // namespace vtrecon::acoustics
