#include <vtrecon/acoustics/helmholtz_formants.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {
namespace {

double magnitude(const Response3d& r, FormantQuantity q) {
  return std::abs(q == FormantQuantity::u_lips ? r.u_out : (q == FormantQuantity::p_lips ? r.p_out : r.p_radiated));
}

// Least-squares fit of H(f) = (a + b f) / (f - s): H f = a + b f + s H, linear in (a, b, s). Returns s.
cplx fit_pole(const std::vector<double>& f, const std::vector<cplx>& h) {
  Eigen::MatrixXcd A(static_cast<Eigen::Index>(f.size()), 3);
  Eigen::VectorXcd y(static_cast<Eigen::Index>(f.size()));
  const double f0 = f[f.size() / 2];  // centre for conditioning
  for (size_t i = 0; i < f.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    A(r, 0) = 1.0;
    A(r, 1) = f[i] - f0;
    A(r, 2) = h[i];
    y[r] = h[i] * (f[i] - f0);
  }
  const Eigen::VectorXcd x = A.colPivHouseholderQr().solve(y);
  return x[2] + f0;
}

cplx value(const Response3d& r, FormantQuantity q) {
  return q == FormantQuantity::u_lips ? r.u_out : (q == FormantQuantity::p_lips ? r.p_out : r.p_radiated);
}

// Two rounds of pole fitting around a grid peak, 5 solves each.
cplx refine_peak(const HelmholtzSystem& s, double f_peak, double df, FormantQuantity q, int& solves) {
  cplx pole = f_peak;
  double spacing = df / 2;
  DirectSolver solver(s.options.solver);
  for (int round = 0; round < 2; ++round) {
    std::vector<double> f;
    std::vector<cplx> h;
    for (int k = -2; k <= 2; ++k) {
      const double fk = std::max(1e-3, pole.real() + k * spacing);
      Eigen::SparseMatrix<cplx> A;
      Eigen::VectorXcd b;
      system_at(s, fk, A, b);
      f.push_back(fk);
      h.push_back(value(response_of(s, fk, solver.solve(A, b)), q));
      ++solves;
    }
    const cplx next = fit_pole(f, h);
    if (!std::isfinite(next.real()) || std::abs(next.real() - f_peak) > 2 * df) break;  // keep the last good fit
    pole = next;
    spacing = std::clamp(std::abs(pole.imag()), df / 50, df / 2);
  }
  return pole;
}

std::vector<size_t> grid_peaks(const Sweep3d& sweep, FormantQuantity q, double f_min) {
  std::vector<size_t> peaks;
  const auto& r = sweep.response;
  for (size_t i = 1; i + 1 < r.size(); ++i)
    if (r[i].frequency >= f_min && magnitude(r[i], q) > magnitude(r[i - 1], q) &&
        magnitude(r[i], q) >= magnitude(r[i + 1], q))
      peaks.push_back(i);
  return peaks;
}

}  // namespace

cplx refine_complex_mode(const HelmholtzSystem& s, double f0, const Eigen::VectorXd& shape,
                         const Formant3dOptions& o, int* iterations) {
  // Residual inverse iteration (Neumaier 1985) with one factorisation at the fixed shift sigma = f0 (1 + 1e-3 j),
  // off the real axis so T(sigma) is regular even for a lossless system:
  //   f_{k+1}: x_k^T T(f) x_k = 0 (Newton, nearest f_k);  x_{k+1} = x_k - T(sigma)^-1 T(f_{k+1}) x_k.
  const auto& H = s.matrices;
  Eigen::VectorXcd x = shape.cast<cplx>();
  auto apply = [&](cplx f, const Eigen::VectorXcd& v) {  // T(f) v with p = 0 rows kept at 0
    Eigen::VectorXcd r = apply_operator(s, coefficients_at(s, f), v);
    for (Eigen::Index i = 0; i < r.size(); ++i)
      if (s.dirichlet[static_cast<size_t>(i)]) r[i] = 0.0;
    return r;
  };
  const cplx sigma = f0 * cplx(1.0, 1e-3);
  Eigen::SparseMatrix<cplx> A;
  system_matrix(s, coefficients_at(s, sigma), A);
  DirectSolver solver(s.options.solver);
  cplx f = f0;
  for (int it = 1; it <= o.max_iterations; ++it) {
    const cplx xk = x.transpose() * (H.stiffness * x), xm = x.transpose() * (H.mass * x);
    const cplx xw = x.transpose() * (H.wall_mass * x), xo = x.transpose() * (H.outlet_mass * x);
    const cplx xf = x.transpose() * (H.far_mass * x), xs = x.transpose() * (H.far_stiffness * x);
    auto g = [&](cplx ff) {
      const HelmholtzCoefficients c = coefficients_at(s, ff);
      return xk - c.k2 * xm + c.wall * xw + c.outlet * xo + c.far * xf + c.far_surface * xs;
    };
    const cplx f_old = f;
    for (int n = 0; n < 30; ++n) {
      const cplx h = 1e-6 * std::max(1.0, std::abs(f));
      const cplx step = g(f) / ((g(f + h) - g(f - h)) / (2.0 * h));
      f -= step;
      if (std::abs(step) < 1e-10 * std::abs(f)) break;
    }
    x -= solver.solve(A, apply(f, x));
    x /= std::sqrt(cplx(x.transpose() * (H.mass * x)));
    if (std::abs(f - f_old) < o.tolerance_hz && it > 1) {
      if (iterations) *iterations = it;
      return f;
    }
  }
  if (iterations) *iterations = -o.max_iterations;
  return f;
}

Formant3dResult find_formants_3d(const HelmholtzSystem& s, const Sweep3d& sweep, const Formant3dOptions& o) {
  if (sweep.response.size() < 5)
    throw InputError("acoustics3d formants: the sweep has " + std::to_string(sweep.response.size()) +
                     " frequencies; expected at least 5");
  Formant3dResult r;
  r.quantity = s.options.outlet == OutletCondition::rigid ? FormantQuantity::p_lips : FormantQuantity::u_lips;
  const auto peaks = grid_peaks(sweep, r.quantity, o.f_min);
  r.peaks_found = static_cast<int>(peaks.size());
  const double df = sweep.response[1].frequency - sweep.response[0].frequency;
  for (size_t i : peaks) {
    if (static_cast<int>(r.formants.size()) >= o.count) break;
    Formant3d fm;
    fm.grid_estimate = sweep.response[i].frequency;
    fm.peak_dB = 20 * std::log10(magnitude(sweep.response[i], r.quantity));
    const cplx pole = refine_peak(s, fm.grid_estimate, df, r.quantity, r.extra_solves);
    fm.frequency = pole.real();
    fm.bandwidth = 2 * std::abs(pole.imag());
    if (o.complex_modes) {
      ModalOptions mo;
      mo.count = 1;
      mo.target_hz = fm.frequency;
      const ModalResult m = compute_modes(s, mo);
      fm.modal_frequency = m.frequency[0];
      const cplx fc = refine_complex_mode(s, m.frequency[0], m.shapes.col(0), o, &fm.complex_iterations);
      r.extra_solves += std::abs(fm.complex_iterations);
      if (fm.complex_iterations > 0) {
        fm.complex_frequency = fc.real();
        fm.complex_bandwidth = 2 * std::abs(fc.imag());
      }
    }
    r.formants.push_back(fm);
  }
  return r;
}

}  // namespace vtrecon::acoustics
