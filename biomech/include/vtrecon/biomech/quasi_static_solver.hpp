#pragma once
// Quasi-static equilibrium of a hexahedral hyperelastic body (hex_mooney_rivlin.hpp) under point-to-point line
// forces (muscle fibres), constant nodal loads and one-sided penalty contact, with prescribed node positions.
// Every load has a potential, so equilibrium is a stationary point of one total energy
//   E(x) = sum_e W_e(x) + sum_s T_s |x_a - x_b| - sum_n f_n . x_n + sum_c k/2 g_c(x)^2,
// and Newton's method with a backtracking (Armijo) line search on E finds it. The Hessian is assembled sparse
// (Eigen triplets) and factored by SuiteSparse CHOLMOD (supernodal Cholesky, through Eigen's CholmodSupport). When
// the Hessian is not positive definite (Cholesky fails) or the step does not descend, the step is recomputed with
// every element Hessian projected onto its positive semi-definite part (projected Newton), then with a diagonal
// shift as a last resort.
#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <vector>

#include <vtrecon/biomech/hex_mooney_rivlin.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

// A constant-tension segment between node a and node b, or between node a and the fixed point `anchor` (b < 0).
// Its energy T |x_a - x_b| pulls the two ends together with force T (N) along the segment.
struct LineForce {
  int a = -1, b = -1;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // mm, used when b < 0
  double tension = 0;                                // N, >= 0
};

// A contact plane of node `node`: the obstacle's tangent plane through `point` with outward unit `normal`. The
// node's penetration is gap(x) = (point - x) . normal - offset; energy k/2 max(0, gap)^2, force k gap along normal.
// Planes are detected once per Newton iteration and frozen during its line search (an active-set linearisation),
// so the energy the line search sees is smooth.
struct Contact {
  int node = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();
  double offset = 0;  // mm, penetration that is not penalised (rest overlap of the meshes)
  double gap = 0;     // mm, at the positions it was detected at
};
// Returns the candidate contact planes (penetrating or within a margin) of the current node positions.
using ContactFunction = std::function<std::vector<Contact>(const MatrixX3d& positions)>;

struct QuasiStaticProblem {
  MatrixX3d rest;                               // reference node positions, mm
  std::vector<std::array<int, 8>> hexes;        // positive-volume ANSYS order
  MooneyRivlin material;
  std::vector<double> element_scale;            // deviatoric stiffening per element (empty: all 1)
  std::vector<int> fixed_nodes;                 // prescribed nodes
  MatrixX3d fixed_positions;                    // their positions, one row per fixed node, mm
  std::vector<std::array<bool, 3>> fixed_axes;  // empty: all three coordinates of a fixed node are prescribed;
                                                // else per fixed node, which of x, y, z are (sliding supports)
  std::vector<LineForce> line_forces;
  MatrixX3d nodal_loads;                        // empty, or n x 3 constant forces, N
  ContactFunction contact;                      // empty: no contact
  double contact_stiffness = 0;                 // k, N/mm per node
};

struct NewtonOptions {
  int max_iterations = 30;            // the bound for one frame
  double relative_tolerance = 1e-8;   // converged when |r| <= relative_tolerance * max(|r0|, force_scale)
  double absolute_tolerance = 1e-12;  // N; floor for a problem without loads
  // The residual cannot be computed more exactly than its rounding error, about eps |x|_inf |K|_F (a relative error
  // eps in the coordinates changes the forces by K dx); the tolerance is never below roundoff_factor times that.
  // 16: above the measured rounding error of an unloaded body at rest (Badin tongue: 2.0e-12 N, 0.15 of the
  // estimate), and far below a loaded problem's relative tolerance (the tongue: a 2.2e-10 N floor at rest against
  // 2.4e-8 N for SL at 0.2).
  double roundoff_factor = 16;
  double armijo = 1e-4;               // sufficient-decrease constant of the line search (Nocedal & Wright)
  int max_line_search_halvings = 30;  // then the smallest step is taken
  // Largest node displacement of one step, mm (0: no cap). A few mm: an element is ~5 mm, contact margins 1 mm.
  double max_step_mm = 3;
  // When the prescribed nodes move from the start, the free nodes first follow by the linear response (the tangent
  // predictor of incremental Dirichlet loading) rather than staying: moving only the prescribed nodes can invert
  // the elements next to them (the tongue's jaw attachment at a 3 degree opening). On by default: without it such a
  // frame needs continuation.
  bool predict_prescribed = true;
};

struct NewtonResult {
  MatrixX3d positions;                // mm
  bool converged = false;
  int iterations = 0;
  double initial_residual = 0;        // N, 2-norm over free dofs
  double residual = 0;                // N
  double reference_residual = 0;      // N, max(|r0|, force scale): the tolerance is relative to this
  double roundoff_residual = 0;       // N, eps |x|_inf |K|_F at the start: the residual's rounding error
  double tolerance = 0;               // N, the residual it had to reach
  bool predicted_start = false;       // Newton started from the linear prediction of the prescribed motion
  double energy = 0;                  // N mm
  int line_search_halvings = 0;       // total over the iterations
  int regularised_steps = 0;          // steps that needed the projected Hessian
  int contacts = 0;                   // active contacts at the solution
  double max_gap = 0;                 // mm, largest penetration among them
  std::vector<double> residual_history;  // N, per iteration (first = initial)
};

// A reusable solver for one mesh: element reference data and the sparsity pattern are computed once.
class QuasiStaticSolver {
 public:
  explicit QuasiStaticSolver(const MatrixX3d& rest, const std::vector<std::array<int, 8>>& hexes);
  ~QuasiStaticSolver();
  QuasiStaticSolver(QuasiStaticSolver&&) noexcept;
  QuasiStaticSolver& operator=(QuasiStaticSolver&&) noexcept;

  // Starts from `start` (fixed nodes are moved to their prescribed positions first).
  NewtonResult solve(const QuasiStaticProblem& problem, const MatrixX3d& start, const NewtonOptions& options) const;

  // Total energy and the free-dof residual norm at x (for tests).
  double energy(const QuasiStaticProblem& problem, const MatrixX3d& x) const;
  // Full gradient (n x 3, N) of the energy at x, including fixed nodes (reaction forces there).
  MatrixX3d gradient(const QuasiStaticProblem& problem, const MatrixX3d& x) const;
  // Current volume of the mesh, mm^3.
  double volume(const MatrixX3d& x) const;
  double rest_volume() const;
  const std::vector<HexReference>& references() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtrecon
