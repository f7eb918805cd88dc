#include <vtrecon/biomech/quasi_static_solver.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>
#include <Eigen/CholmodSupport>
#include <cmath>
#include <algorithm>
#include <limits>

namespace vtrecon {

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;
// CHOLMOD's supernodal Cholesky (SuiteSparse): fails, rather than pivots, on a matrix that is not positive definite,
// which is the test the Newton step needs.
using Factor = Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;

HexNodes element_nodes(const MatrixX3d& x, const std::array<int, 8>& c) {
  HexNodes e;
  for (int a = 0; a < 8; ++a) e.row(a) = x.row(c[a]);
  return e;
}

// Adds a 3x3 block at nodes (p, q) of the full 3n x 3n Hessian.
void add_block(Triplets& t, int p, int q, const Eigen::Matrix3d& b) {
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) t.emplace_back(3 * p + i, 3 * q + k, b(i, k));
}

struct Evaluation {
  double energy = 0;
  Eigen::VectorXd gradient;  // 3n
  Triplets hessian;
  std::vector<Contact> contacts;
};

}  // namespace

struct QuasiStaticSolver::Impl {
  MatrixX3d rest;
  std::vector<std::array<int, 8>> hexes;
  std::vector<HexReference> refs;
  double rest_volume = 0;

  // Energy (and derivatives) of every term at x.
  // project: each element Hessian is replaced by its positive semi-definite part (negative eigenvalues -> 0).
  // contacts: frozen planes (null: detect them at x).
  Evaluation evaluate(const QuasiStaticProblem& p, const MatrixX3d& x, bool derivatives, bool project = false,
                      const std::vector<Contact>* contacts = nullptr) const;
  void add_elements(const QuasiStaticProblem& p, const MatrixX3d& x, bool derivatives, bool project,
                    Evaluation& ev) const;
  void add_line_forces(const QuasiStaticProblem& p, const MatrixX3d& x, bool derivatives, Evaluation& ev) const;
  void add_contacts(const QuasiStaticProblem& p, const MatrixX3d& x, bool derivatives,
                    const std::vector<Contact>* frozen, Evaluation& ev) const;
  // The start with the prescribed nodes moved and the free nodes following by the linear response; false when the
  // prescribed nodes do not move or the prediction is no better than moving them alone.
  bool predict_start(const QuasiStaticProblem& p, const MatrixX3d& start, const MatrixX3d& moved,
                     const std::vector<int>& map, int nfree, MatrixX3d& predicted) const;
};

void QuasiStaticSolver::Impl::add_elements(const QuasiStaticProblem& p, const MatrixX3d& x, bool derivatives,
                                           bool project, Evaluation& ev) const {
  for (size_t e = 0; e < hexes.size(); ++e) {
    const double scale = p.element_scale.empty() ? 1.0 : p.element_scale[e];
    HexEnergy h = hex_mooney_rivlin(refs[e], element_nodes(x, hexes[e]), p.material, scale, derivatives);
    if (project && derivatives && !h.inverted) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 24, 24>> es(h.hessian);
      if (es.eigenvalues().minCoeff() < 0)
        h.hessian = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
    }
    if (h.inverted) {
      ev.energy = std::numeric_limits<double>::infinity();
      return;
    }
    ev.energy += h.energy;
    if (!derivatives) continue;
    const auto& c = hexes[e];
    for (int a = 0; a < 8; ++a) {
      ev.gradient.segment<3>(3 * c[a]) += h.gradient.segment<3>(3 * a);
      for (int b = 0; b < 8; ++b) add_block(ev.hessian, c[a], c[b], h.hessian.block<3, 3>(3 * a, 3 * b));
    }
  }
}

void QuasiStaticSolver::Impl::add_line_forces(const QuasiStaticProblem& p, const MatrixX3d& x, bool derivatives,
                                              Evaluation& ev) const {
  for (const LineForce& s : p.line_forces) {
    const Eigen::Vector3d xb = s.b >= 0 ? Eigen::Vector3d(x.row(s.b).transpose()) : s.anchor;
    const Eigen::Vector3d d = x.row(s.a).transpose() - xb;
    const double len = d.norm();
    ev.energy += s.tension * len;
    if (!derivatives || len <= 0) continue;
    const Eigen::Vector3d n = d / len;
    const Eigen::Matrix3d k = (s.tension / len) * (Eigen::Matrix3d::Identity() - n * n.transpose());
    ev.gradient.segment<3>(3 * s.a) += s.tension * n;
    add_block(ev.hessian, s.a, s.a, k);
    if (s.b >= 0) {
      ev.gradient.segment<3>(3 * s.b) -= s.tension * n;
      add_block(ev.hessian, s.b, s.b, k);
      add_block(ev.hessian, s.a, s.b, -k);
      add_block(ev.hessian, s.b, s.a, -k);
    }
  }
}

void QuasiStaticSolver::Impl::add_contacts(const QuasiStaticProblem& p, const MatrixX3d& x, bool derivatives,
                                           const std::vector<Contact>* frozen, Evaluation& ev) const {
  if (!p.contact || p.contact_stiffness <= 0) return;
  ev.contacts = frozen ? *frozen : p.contact(x);
  const double k = p.contact_stiffness;
  for (Contact& c : ev.contacts) {
    c.gap = (c.point - x.row(c.node).transpose()).dot(c.normal) - c.offset;
    if (c.gap <= 0) continue;
    ev.energy += 0.5 * k * c.gap * c.gap;
    if (!derivatives) continue;
    ev.gradient.segment<3>(3 * c.node) -= k * c.gap * c.normal;
    add_block(ev.hessian, c.node, c.node, k * c.normal * c.normal.transpose());
  }
}

Evaluation QuasiStaticSolver::Impl::evaluate(const QuasiStaticProblem& p, const MatrixX3d& x, bool derivatives,
                                             bool project, const std::vector<Contact>* contacts) const {
  Evaluation ev;
  const Eigen::Index n = x.rows();
  if (derivatives) {
    ev.gradient = Eigen::VectorXd::Zero(3 * n);
    ev.hessian.reserve(hexes.size() * 576 + p.line_forces.size() * 36 + 9 * static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) add_block(ev.hessian, static_cast<int>(i), static_cast<int>(i),
                                                   Eigen::Matrix3d::Zero());  // keeps the pattern fixed
  }
  add_elements(p, x, derivatives, project, ev);
  if (!std::isfinite(ev.energy)) return ev;
  add_line_forces(p, x, derivatives, ev);
  if (p.nodal_loads.rows() == n) {
    for (Eigen::Index i = 0; i < n; ++i) ev.energy -= p.nodal_loads.row(i).dot(x.row(i));
    if (derivatives)
      for (Eigen::Index i = 0; i < n; ++i) ev.gradient.segment<3>(3 * i) -= p.nodal_loads.row(i).transpose();
  }
  add_contacts(p, x, derivatives, contacts, ev);
  return ev;
}

QuasiStaticSolver::QuasiStaticSolver(const MatrixX3d& rest, const std::vector<std::array<int, 8>>& hexes)
    : impl_(std::make_unique<Impl>()) {
  impl_->rest = rest;
  impl_->hexes = hexes;
  impl_->refs.reserve(hexes.size());
  for (const auto& c : hexes) {
    impl_->refs.push_back(hex_reference(element_nodes(rest, c)));
    impl_->rest_volume += impl_->refs.back().volume;
  }
}
QuasiStaticSolver::~QuasiStaticSolver() = default;
QuasiStaticSolver::QuasiStaticSolver(QuasiStaticSolver&&) noexcept = default;
QuasiStaticSolver& QuasiStaticSolver::operator=(QuasiStaticSolver&&) noexcept = default;

double QuasiStaticSolver::energy(const QuasiStaticProblem& p, const MatrixX3d& x) const {
  return impl_->evaluate(p, x, false).energy;
}

MatrixX3d QuasiStaticSolver::gradient(const QuasiStaticProblem& p, const MatrixX3d& x) const {
  const Evaluation ev = impl_->evaluate(p, x, true);
  MatrixX3d g(x.rows(), 3);
  for (Eigen::Index i = 0; i < x.rows(); ++i) g.row(i) = ev.gradient.segment<3>(3 * i).transpose();
  return g;
}

double QuasiStaticSolver::volume(const MatrixX3d& x) const {
  double v = 0;
  for (size_t e = 0; e < impl_->hexes.size(); ++e) v += hex_volume(impl_->refs[e], element_nodes(x, impl_->hexes[e]));
  return v;
}
double QuasiStaticSolver::rest_volume() const { return impl_->rest_volume; }
const std::vector<HexReference>& QuasiStaticSolver::references() const { return impl_->refs; }

namespace {

// Maps full dofs (3 node + i) to free dofs; -1 for prescribed ones.
std::vector<int> free_dof_map(Eigen::Index nodes, const QuasiStaticProblem& p) {
  std::vector<int> map(static_cast<size_t>(3 * nodes), 0);
  for (size_t k = 0; k < p.fixed_nodes.size(); ++k)
    for (int i = 0; i < 3; ++i)
      if (p.fixed_axes.empty() || p.fixed_axes[k][i]) map[static_cast<size_t>(3 * p.fixed_nodes[k] + i)] = -1;
  int k = 0;
  for (int& m : map)
    if (m == 0) m = k++;
  return map;
}

Eigen::VectorXd restrict_to_free(const Eigen::VectorXd& g, const std::vector<int>& map, int nfree) {
  Eigen::VectorXd r(nfree);
  for (size_t i = 0; i < map.size(); ++i)
    if (map[i] >= 0) r(map[i]) = g(static_cast<Eigen::Index>(i));
  return r;
}

Eigen::SparseMatrix<double> free_hessian(const Triplets& t, const std::vector<int>& map, int nfree) {
  Triplets f;
  f.reserve(t.size());
  for (const auto& e : t) {
    const int r = map[static_cast<size_t>(e.row())], c = map[static_cast<size_t>(e.col())];
    if (r >= 0 && c >= 0) f.emplace_back(r, c, e.value());
  }
  Eigen::SparseMatrix<double> K(nfree, nfree);
  K.setFromTriplets(f.begin(), f.end());
  return K;
}

// Solves K d = -r when K factors with positive pivots and d descends; false otherwise.
bool try_direction(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& r,
                   Factor& ldlt, bool& analysed, Eigen::VectorXd& d) {
  if (!analysed) {
    ldlt.analyzePattern(K);
    analysed = true;
  }
  ldlt.factorize(K);
  if (ldlt.info() != Eigen::Success) return false;  // not positive definite
  d = -ldlt.solve(r);
  return d.allFinite() && d.dot(r) < 0;
}

// A positive definite fallback: K (already projected) plus a growing diagonal shift.
Eigen::VectorXd shifted_direction(Eigen::SparseMatrix<double> K, const Eigen::VectorXd& r,
                                  Factor& ldlt, bool& analysed) {
  const double mean_diag = K.diagonal().cwiseAbs().mean();
  Eigen::VectorXd d;
  for (double shift = 1e-8 * mean_diag; shift < 1e4 * mean_diag; shift *= 10) {
    Eigen::SparseMatrix<double> A = K;
    for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += shift;
    if (try_direction(A, r, ldlt, analysed, d)) return d;
  }
  return -r / std::max(mean_diag, 1e-30);  // steepest descent as a last resort
}

}  // namespace

// Moving only the prescribed nodes to their targets squashes the elements next to them (a 3 degree jaw opening
// from rest inverts one, and Newton cannot start). The tangent predictor of incremental Dirichlet loading lifts
// the prescribed increment du_p into the free nodes: K_ff du_f = -K_fp du_p, with K the element-wise positive part
// of the Hessian at the start (always factorable). Used when it is admissible and its energy is lower.
bool QuasiStaticSolver::Impl::predict_start(const QuasiStaticProblem& p, const MatrixX3d& start,
                                            const MatrixX3d& moved, const std::vector<int>& map, int nfree,
                                            MatrixX3d& predicted) const {
  const MatrixX3d du = moved - start;
  if (du.cwiseAbs().maxCoeff() == 0 || nfree == 0) return false;
  const Evaluation ev = evaluate(p, start, true, true);
  if (!std::isfinite(ev.energy)) return false;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(nfree);
  for (const auto& t : ev.hessian) {
    const int r = map[static_cast<size_t>(t.row())];
    if (r >= 0 && map[static_cast<size_t>(t.col())] < 0) b(r) += t.value() * du(t.col() / 3, t.col() % 3);
  }
  Factor f;
  f.cholmod().print = 0;
  bool analysed = false;
  Eigen::VectorXd y;
  if (!try_direction(free_hessian(ev.hessian, map, nfree), b, f, analysed, y)) return false;  // y = -K_ff^-1 b
  predicted = moved;
  for (size_t i = 0; i < map.size(); ++i)
    if (map[i] >= 0) predicted(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) += y(map[i]);
  const double e = evaluate(p, predicted, false).energy;
  return std::isfinite(e) && !(e >= evaluate(p, moved, false).energy);
}

NewtonResult QuasiStaticSolver::solve(const QuasiStaticProblem& p, const MatrixX3d& start,
                                      const NewtonOptions& o) const {
  NewtonResult res;
  MatrixX3d x = start;
  for (size_t k = 0; k < p.fixed_nodes.size(); ++k)
    for (int i = 0; i < 3; ++i)
      if (p.fixed_axes.empty() || p.fixed_axes[k][i])
        x(p.fixed_nodes[k], i) = p.fixed_positions(static_cast<Eigen::Index>(k), i);
  const std::vector<int> map = free_dof_map(x.rows(), p);
  const int nfree = static_cast<int>(std::count_if(map.begin(), map.end(), [](int m) { return m >= 0; }));
  MatrixX3d predicted;
  if (o.predict_prescribed && impl_->predict_start(p, start, x, map, nfree, predicted)) {
    x = std::move(predicted);
    res.predicted_start = true;
  }
  double force_scale = 0;
  for (const LineForce& s : p.line_forces) force_scale += s.tension * s.tension;
  if (p.nodal_loads.rows() == x.rows()) force_scale += p.nodal_loads.squaredNorm();
  force_scale = std::sqrt(force_scale);

  Evaluation ev = impl_->evaluate(p, x, true);
  res.positions = x;
  if (!std::isfinite(ev.energy)) return res;  // inverted start: not converged, iterations 0
  Eigen::VectorXd r = restrict_to_free(ev.gradient, map, nfree);
  res.initial_residual = r.norm();
  res.reference_residual = std::max(res.initial_residual, force_scale);
  // Without loads (a body at rest) the reference is itself rounding error: no step reduces it, so the tolerance is
  // never below the rounding error of the residual (NewtonOptions::roundoff_factor).
  res.roundoff_residual = std::numeric_limits<double>::epsilon() * x.cwiseAbs().maxCoeff() *
                          free_hessian(ev.hessian, map, nfree).norm();
  const double tol = std::max({o.relative_tolerance * res.reference_residual, o.absolute_tolerance,
                               o.roundoff_factor * res.roundoff_residual});
  res.tolerance = tol;
  res.residual_history.push_back(res.initial_residual);
  Factor ldlt;
  ldlt.cholmod().print = 0;  // a non-positive-definite Hessian is expected (then projected): no warnings
  bool analysed = false;
  while (r.norm() > tol && res.iterations < o.max_iterations) {
    ++res.iterations;
    // Exact Hessian first; where it is not positive definite (buckling elements, compressed fibres), the
    // element-wise positive part (projected Newton), then a diagonal shift.
    Eigen::VectorXd d;
    if (!try_direction(free_hessian(ev.hessian, map, nfree), r, ldlt, analysed, d)) {
      ++res.regularised_steps;
      const Evaluation pe = impl_->evaluate(p, x, true, true, &ev.contacts);
      const Eigen::SparseMatrix<double> K = free_hessian(pe.hessian, map, nfree);
      if (!try_direction(K, r, ldlt, analysed, d)) d = shifted_direction(K, r, ldlt, analysed);
    }
    MatrixX3d step = MatrixX3d::Zero(x.rows(), 3);
    for (size_t i = 0; i < map.size(); ++i)
      if (map[i] >= 0) step(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = d(map[i]);
    // Trust cap: no node moves more than max_step_mm in one step (large first steps overshoot into contact).
    const double longest = step.rowwise().norm().maxCoeff();
    if (o.max_step_mm > 0 && longest > o.max_step_mm) {
      step *= o.max_step_mm / longest;
      d *= o.max_step_mm / longest;
    }
    const double slope = r.dot(d), e0 = ev.energy, roundoff = 1e-12 * std::abs(e0);
    double alpha = 1;
    MatrixX3d trial;
    for (int h = 0;; ++h) {
      trial = x + alpha * step;
      const double e = impl_->evaluate(p, trial, false, false, &ev.contacts).energy;
      if (std::isfinite(e) && e <= e0 + o.armijo * alpha * slope + roundoff) break;
      if (h >= o.max_line_search_halvings) break;
      alpha *= 0.5;
      ++res.line_search_halvings;
    }
    x = trial;
    ev = impl_->evaluate(p, x, true);
    if (!std::isfinite(ev.energy)) break;
    r = restrict_to_free(ev.gradient, map, nfree);
    res.residual_history.push_back(r.norm());
  }
  res.positions = x;
  res.residual = std::isfinite(ev.energy) ? r.norm() : std::numeric_limits<double>::infinity();
  res.converged = res.residual <= tol;
  res.energy = ev.energy;
  res.contacts = static_cast<int>(ev.contacts.size());
  res.contacts = 0;
  for (const Contact& c : ev.contacts)
    if (c.gap > 0) ++res.contacts, res.max_gap = std::max(res.max_gap, c.gap);
  return res;
}

}  // namespace vtrecon
