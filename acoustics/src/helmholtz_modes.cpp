#include <vtrecon/acoustics/helmholtz_modes.hpp>

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>

#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {
namespace {

// The rows/columns of the free (non-Dirichlet) nodes of A.
Eigen::SparseMatrix<double> free_block(const Eigen::SparseMatrix<double>& A, const std::vector<int>& free_of) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(A.nonZeros()));
  int n = 0;
  for (int v : free_of) n = std::max(n, v + 1);
  for (int col = 0; col < A.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, col); it; ++it) {
      const int i = free_of[static_cast<size_t>(it.row())], j = free_of[static_cast<size_t>(col)];
      if (i >= 0 && j >= 0) t.emplace_back(i, j, it.value());
    }
  Eigen::SparseMatrix<double> B(n, n);
  B.setFromTriplets(t.begin(), t.end());
  return B;
}

}  // namespace

ModalResult compute_modes(const HelmholtzSystem& s, const ModalOptions& o) {
  if (o.count < 1 || !std::isfinite(o.target_hz) || o.target_hz < 0)
    throw InputError("acoustics3d modes: count " + std::to_string(o.count) + ", target " +
                     std::to_string(o.target_hz) + " Hz; expected count >= 1 and a target >= 0 Hz");
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<int> free_of(s.dirichlet.size(), -1);
  int n = 0;
  for (size_t i = 0; i < s.dirichlet.size(); ++i)
    if (!s.dirichlet[i]) free_of[i] = n++;
  const Eigen::SparseMatrix<double> K = free_block(s.matrices.stiffness, free_of);
  const Eigen::SparseMatrix<double> M = free_block(s.matrices.mass, free_of);
  const int nev = std::min(o.count, n - 2);
  const int ncv = std::min(n, std::max(2 * nev + 1, 20));
  if (nev < 1) throw InputError("acoustics3d modes: the mesh has too few free nodes (" + std::to_string(n) + ")");
  const double c = s.options.air.c;
  // Target 0: shift to -(k at 1 Hz)^2, below the zero eigenvalue of a closed cavity (K - sigma M stays definite).
  const double k_target = 2 * std::numbers::pi * std::max(o.target_hz, 1.0) / c;
  const double sigma = o.target_hz > 0 ? k_target * k_target : -k_target * k_target;

  using Op = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
  using BOp = Spectra::SparseSymMatProd<double>;
  Op op(K, M);
  BOp bop(M);
  Spectra::SymGEigsShiftSolver<Op, BOp, Spectra::GEigsMode::ShiftInvert> eig(op, bop, nev, ncv, sigma);
  eig.init();
  const int converged =
      static_cast<int>(eig.compute(Spectra::SortRule::LargestMagn, o.max_iterations, o.tolerance));
  if (eig.info() != Spectra::CompInfo::Successful)
    throw RunError("acoustics3d modes: Spectra shift-invert did not converge (" + std::to_string(converged) + " of " +
                   std::to_string(nev) + " modes)");
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const Eigen::MatrixXd X = eig.eigenvectors();
  std::vector<int> order(static_cast<size_t>(lambda.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lambda[a] < lambda[b]; });
  ModalResult r;
  r.shapes = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(s.dirichlet.size()), lambda.size());
  for (size_t k = 0; k < order.size(); ++k) {
    const double l = std::max(0.0, lambda[order[k]]);
    r.frequency.push_back(c * std::sqrt(l) / (2 * std::numbers::pi));
    for (size_t i = 0; i < free_of.size(); ++i)
      if (free_of[i] >= 0) r.shapes(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = X(free_of[i], order[k]);
  }
  r.iterations = static_cast<int>(eig.num_iterations());
  r.converged = converged;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace vtrecon::acoustics
