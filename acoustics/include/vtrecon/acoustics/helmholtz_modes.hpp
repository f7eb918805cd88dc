#pragma once
// The modal path: the lossless generalised eigenproblem K x = lambda M x (lambda = k^2, f = c sqrt(lambda) / 2 pi)
// with rigid walls, solved by Spectra's shift-invert Lanczos (SymGEigsShiftSolver) around a target frequency.
// Outlet: zero -> p = 0 on the outlet (Dirichlet nodes removed); rigid -> a closed-closed cavity; baffle -> p = 0
// (the baffle's inertive end correction makes the problem frequency-dependent; the sweep handles it).
#include <Eigen/Core>
#include <vector>

#include <vtrecon/acoustics/helmholtz_solver.hpp>

namespace vtrecon::acoustics {

struct ModalOptions {
  int count = 20;              // modes wanted (those nearest the target)
  double target_hz = 0.0;      // shift; 0 -> the lowest modes (shift slightly below zero, below the constant mode)
  int max_iterations = 1000;   // Lanczos restarts (Spectra default)
  double tolerance = 1e-10;    // relative eigenvalue tolerance (Spectra default)
};

struct ModalResult {
  std::vector<double> frequency;  // Hz, ascending
  Eigen::MatrixXd shapes;         // num_nodes x count, M-normalised mode shapes (0 on Dirichlet nodes)
  int iterations = 0;
  int converged = 0;
  double seconds = 0;
};

// Throws RunError when Spectra does not converge; InputError for count < 1 or a non-finite target.
ModalResult compute_modes(const HelmholtzSystem& system, const ModalOptions& options = {});

}  // namespace vtrecon::acoustics
