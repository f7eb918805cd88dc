#include <vtrecon/acoustics/helmholtz_solver.hpp>

#include <Eigen/SparseLU>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <chrono>
#include <memory>
#include <numbers>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {
namespace {

constexpr double kPi = std::numbers::pi;
const cplx kJ{0.0, 1.0};

}  // namespace

// The complex coefficients of the boundary matrices at (possibly complex) frequency f. The baffle's radiation
// impedance is evaluated at Re f (Bessel/Struve of a real argument); the wall impedance is analytic in f.
HelmholtzCoefficients coefficients_at(const HelmholtzSystem& s, cplx f) {
  const auto& o = s.options;
  const cplx w = 2 * kPi * f;
  const double rho = o.air.rho;
  HelmholtzCoefficients c;
  c.k2 = (w / o.air.c) * (w / o.air.c);
  if (o.wall == WallCondition::impedance) {
    const auto& wc = o.wall_constants;
    c.wall = kJ * w * rho / (wc.resistance + kJ * w * wc.mass + wc.stiffness / (kJ * w));
  }
  if (o.outlet == OutletCondition::baffle) {
    TubeModelOptions t;
    t.air = o.air;
    t.radiation = Radiation::piston_baffle;
    const double A = s.matrices.outlet_area;
    c.outlet = kJ * w * rho / (A * radiation_impedance(t, A, std::max(1e-3, f.real())));
  }
  if (o.outlet == OutletCondition::radiation) {
    const double R = s.mesh.far_radius;
    const cplx k = w / o.air.c;
    c.far = kJ * k + 1.0 / R;
    if (o.abc_order == 2) c.far_surface = 1.0 / (2.0 * (1.0 / R + kJ * k));
  }
  c.source = kJ * w * rho / s.matrices.inlet_area;
  return c;
}

void system_matrix(const HelmholtzSystem& s, const HelmholtzCoefficients& c, Eigen::SparseMatrix<cplx>& A) {
  const auto& H = s.matrices;
  A = H.stiffness.cast<cplx>();  // same pattern for every matrix: combine value arrays
  const Eigen::Index nnz = A.nonZeros();
  cplx* a = A.valuePtr();
  const double *m = H.mass.valuePtr(), *w = H.wall_mass.valuePtr(), *o = H.outlet_mass.valuePtr();
  const double *fm = H.far_mass.valuePtr(), *fs = H.far_stiffness.valuePtr();
  for (Eigen::Index i = 0; i < nnz; ++i)
    a[i] += -c.k2 * m[i] + c.wall * w[i] + c.outlet * o[i] + c.far * fm[i] + c.far_surface * fs[i];
  // p = 0 on Dirichlet nodes: zero their rows and columns, unit diagonal (keeps the pattern).
  for (int col = 0; col < A.outerSize(); ++col)
    for (Eigen::SparseMatrix<cplx>::InnerIterator it(A, col); it; ++it)
      if (s.dirichlet[static_cast<size_t>(it.row())] || s.dirichlet[static_cast<size_t>(col)])
        it.valueRef() = it.row() == col ? cplx(1.0) : cplx(0.0);
}

Eigen::VectorXcd apply_operator(const HelmholtzSystem& s, const HelmholtzCoefficients& c, const Eigen::VectorXcd& v) {
  const auto& H = s.matrices;
  Eigen::VectorXcd r = H.stiffness * v - c.k2 * (H.mass * v) + c.wall * (H.wall_mass * v) + c.outlet * (H.outlet_mass * v);
  if (c.far != 0.0) r += c.far * (H.far_mass * v) + c.far_surface * (H.far_stiffness * v);
  return r;
}

struct DirectSolver::Impl {
  LinearSolverKind kind;
  std::unique_ptr<Eigen::UmfPackLU<Eigen::SparseMatrix<cplx>>> umf;
  std::unique_ptr<Eigen::SparseLU<Eigen::SparseMatrix<cplx>, Eigen::COLAMDOrdering<int>>> lu;

  template <typename S>
  static Eigen::VectorXcd run(std::unique_ptr<S>& solver, const Eigen::SparseMatrix<cplx>& A,
                              const Eigen::VectorXcd& b) {
    if (!solver) {
      solver = std::make_unique<S>();
      solver->analyzePattern(A);
    }
    solver->factorize(A);
    if (solver->info() != Eigen::Success)
      throw RunError("acoustics3d: the sparse factorisation of the Helmholtz system failed (singular matrix?)");
    Eigen::VectorXcd x = solver->solve(b);
    if (solver->info() != Eigen::Success) throw RunError("acoustics3d: the sparse solve failed");
    return x;
  }
};

DirectSolver::DirectSolver(LinearSolverKind kind) : impl_(std::make_unique<Impl>()) { impl_->kind = kind; }
DirectSolver::~DirectSolver() = default;
DirectSolver::DirectSolver(DirectSolver&&) noexcept = default;

Eigen::VectorXcd DirectSolver::solve(const Eigen::SparseMatrix<cplx>& A, const Eigen::VectorXcd& b) {
  if (impl_->kind == LinearSolverKind::umfpack) return Impl::run(impl_->umf, A, b);
  return Impl::run(impl_->lu, A, b);
}

std::string to_string(OutletCondition o) {
  switch (o) {
    case OutletCondition::zero: return "zero";
    case OutletCondition::baffle: return "baffle";
    case OutletCondition::rigid: return "rigid";
    case OutletCondition::radiation: return "radiation";
  }
  return "?";
}
std::string to_string(WallCondition w) { return w == WallCondition::rigid ? "rigid" : "impedance"; }
std::string to_string(LinearSolverKind k) { return k == LinearSolverKind::umfpack ? "umfpack" : "sparse_lu"; }
OutletCondition parse_outlet_condition(const std::string& s, const std::string& what) {
  for (auto o : {OutletCondition::zero, OutletCondition::baffle, OutletCondition::rigid, OutletCondition::radiation})
    if (s == to_string(o)) return o;
  throw InputError(what + ": '" + s + "'; expected zero, baffle, rigid or radiation");
}
WallCondition parse_wall_condition(const std::string& s, const std::string& what) {
  for (auto w : {WallCondition::rigid, WallCondition::impedance})
    if (s == to_string(w)) return w;
  throw InputError(what + ": '" + s + "'; expected rigid or impedance");
}
LinearSolverKind parse_linear_solver(const std::string& s, const std::string& what) {
  for (auto k : {LinearSolverKind::umfpack, LinearSolverKind::sparse_lu})
    if (s == to_string(k)) return k;
  throw InputError(what + ": '" + s + "'; expected umfpack or sparse_lu");
}

HelmholtzSystem build_helmholtz_system(AcousticMesh mesh, const Helmholtz3dOptions& options) {
  HelmholtzSystem s;
  s.options = options;
  TubeModelOptions constants;  // the 1D model's checks of the shared air and wall constants
  constants.air = options.air;
  constants.wall = options.wall_constants;
  validate(constants);
  const bool has_domain = mesh.radiation_first_element >= 0;
  if ((options.outlet == OutletCondition::radiation) != has_domain)
    throw InputError("acoustics3d: mesh '" + mesh.name + "': outlet " + to_string(options.outlet) +
                     (has_domain ? " on a mesh with a radiation domain; expected outlet radiation"
                                 : " needs a radiation domain; expected a mesh from make_radiation_acoustic_mesh"));
  if (has_domain && (options.abc_order < 1 || options.abc_order > 2 || !(mesh.far_radius > 0)))
    throw InputError("acoustics3d: abc order " + std::to_string(options.abc_order) + ", far radius " +
                     std::to_string(mesh.far_radius) + " m; expected order 1 or 2 and a radius > 0");
  s.matrices = assemble_helmholtz(mesh);
  s.dirichlet.assign(static_cast<size_t>(mesh.num_nodes()), 0);
  if (options.outlet == OutletCondition::zero)
    for (int f = 0; f < mesh.num_faces(); ++f)
      if (mesh.face_group[static_cast<size_t>(f)] == BoundaryGroup::outlet)
        for (int k = 0; k < mesh.faces.cols(); ++k) s.dirichlet[static_cast<size_t>(mesh.faces(f, k))] = 1;
  if (has_domain) {
    std::vector<char> on(static_cast<size_t>(mesh.num_nodes()), 0);
    for (int f = 0; f < mesh.num_faces(); ++f)
      if (mesh.face_group[static_cast<size_t>(f)] == BoundaryGroup::outlet)
        for (int k = 0; k < mesh.faces.cols(); ++k) on[static_cast<size_t>(mesh.faces(f, k))] = 1;
    for (int i = 0; i < mesh.num_nodes(); ++i)
      if (on[static_cast<size_t>(i)]) s.interface_nodes.push_back(i);
  }
  s.mesh = std::move(mesh);
  return s;
}

void system_at(const HelmholtzSystem& s, double f, Eigen::SparseMatrix<cplx>& A, Eigen::VectorXcd& b) {
  const HelmholtzCoefficients c = coefficients_at(s, f);
  system_matrix(s, c, A);
  b = c.source * s.matrices.inlet_load.cast<cplx>();
  for (Eigen::Index i = 0; i < b.size(); ++i)
    if (s.dirichlet[static_cast<size_t>(i)]) b[i] = 0.0;
}

Eigen::VectorXcd solve_pressure(const HelmholtzSystem& s, double f) {
  Eigen::SparseMatrix<cplx> A;
  Eigen::VectorXcd b;
  system_at(s, f, A, b);
  DirectSolver solver(s.options.solver);
  return solver.solve(A, b);
}


Response3d response_of(const HelmholtzSystem& s, double f, const Eigen::VectorXcd& p) {
  const auto& H = s.matrices;
  const HelmholtzCoefficients c = coefficients_at(s, f);
  const double w = 2 * kPi * f, rho = s.options.air.rho;
  Response3d r;
  r.frequency = f;
  r.p_in = H.inlet_load.cast<cplx>().dot(p) / H.inlet_area;  // dot() conjugates the first argument: real here
  r.p_out = H.outlet_load.cast<cplx>().dot(p) / H.outlet_area;
  // int_outlet dp/dn dA: for p = 0 the residual of the Dirichlet rows summed (the consistent flux), else -c.outlet/
  // (j w rho) * int p. U_out = int v_n dA = -int dp/dn dA / (j w rho).
  cplx flux = 0.0;
  if (s.options.outlet == OutletCondition::zero) {
    const Eigen::VectorXcd r_all = H.stiffness.cast<cplx>() * p - c.k2 * (H.mass.cast<cplx>() * p) +
                                   c.wall * (H.wall_mass.cast<cplx>() * p) - c.source * H.inlet_load.cast<cplx>();
    for (Eigen::Index i = 0; i < p.size(); ++i)
      if (s.dirichlet[static_cast<size_t>(i)]) flux += r_all[i];
  } else if (s.options.outlet == OutletCondition::radiation) {
    // The cavity elements' residual at the interface nodes sums to int_outlet dp/dn dA (n out of the cavity).
    const Eigen::VectorXcd r_c = H.interface_stiffness.cast<cplx>() * p - c.k2 * (H.interface_mass.cast<cplx>() * p) +
                                 c.wall * (H.wall_mass.cast<cplx>() * p) - c.source * H.inlet_load.cast<cplx>();
    for (int i : s.interface_nodes) flux += r_c[i];
  } else if (s.options.outlet == OutletCondition::baffle) {
    flux = -c.outlet * (r.p_out * H.outlet_area);
  }
  r.u_out = -flux / (kJ * w * rho);
  r.p_radiated = kJ * w * rho / (4 * kPi * s.options.radiation_distance) * r.u_out;
  return r;
}

Sweep3d sweep_frequencies(const HelmholtzSystem& s, const std::vector<double>& frequencies) {
  for (double f : frequencies)
    if (!(f > 0) || !std::isfinite(f))
      throw InputError("acoustics3d: frequency " + std::to_string(f) + " Hz; expected finite values > 0");
  const auto t0 = std::chrono::steady_clock::now();
  Sweep3d out;
  out.response.resize(frequencies.size());
  std::unique_ptr<tbb::global_control> limit;
  if (s.options.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<size_t>(s.options.threads));
  tbb::enumerable_thread_specific<DirectSolver> solvers([&] { return DirectSolver(s.options.solver); });
  tbb::parallel_for(size_t{0}, frequencies.size(), [&](size_t i) {
    Eigen::SparseMatrix<cplx> A;
    Eigen::VectorXcd b;
    system_at(s, frequencies[i], A, b);
    const Eigen::VectorXcd p = solvers.local().solve(A, b);
    out.response[i] = response_of(s, frequencies[i], p);
  });
  std::sort(out.response.begin(), out.response.end(),
            [](const Response3d& a, const Response3d& b) { return a.frequency < b.frequency; });
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

TransferFunction to_transfer_function(const Sweep3d& sweep) {
  TransferFunction tf;
  for (const auto& r : sweep.response) {
    tf.frequency.push_back(r.frequency);
    TractResponse t;
    t.u_lips = r.u_out;
    t.p_lips = r.p_out;
    t.p_radiated = r.p_radiated;
    t.z_in = r.p_in;
    t.z_rad = std::abs(r.u_out) > 0 ? r.p_out / r.u_out : cplx(0.0);
    tf.response.push_back(t);
  }
  return tf;
}

}  // namespace vtrecon::acoustics
