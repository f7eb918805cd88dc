#pragma once
// Formants and bandwidths of the 3D model, two ways.
//  1. From |H| peaks of a sweep: local maxima of |H| on the sweep grid, each refined by fitting one complex pole,
//     H(f) ~ (a + b f) / (f - s), by least squares to 5 fresh solves around the peak (twice, the second time
//     spaced by the first fit's half bandwidth). Formant = Re s, bandwidth = 2 |Im s| (the -3 dB width of a
//     resonance).
//  2. From complex eigenvalues: the lossless mode nearest each peak (Spectra shift-invert, helmholtz_modes.hpp) is
//     continued to the lossy, frequency-dependent problem T(f) p = 0 by residual inverse iteration: f from the
//     scalar equation x^T T(f) x = 0 (Newton), then x <- T(f)^-1 M x, until f moves by less than the tolerance.
//     Formant = Re f, bandwidth = 2 |Im f|. For a lossless system this is the modal frequency.
#include <vector>

#include <vtrecon/acoustics/find_formants.hpp>
#include <vtrecon/acoustics/helmholtz_modes.hpp>
#include <vtrecon/acoustics/helmholtz_solver.hpp>

namespace vtrecon::acoustics {

struct Formant3dOptions {
  int count = 5;                  // F1..F<count>
  double f_min = 50.0;            // Hz, peaks below are ignored (the 0 Hz end of a closed tract)
  bool complex_modes = true;      // also run path 2
  int max_iterations = 20;        // path 2, per formant
  double tolerance_hz = 1e-3;     // path 2 convergence
};

struct Formant3d {
  double frequency = 0, bandwidth = 0;  // Hz, path 1 (pole fit)
  double peak_dB = 0;                   // 20 log10 |H| at the grid maximum
  double grid_estimate = 0;             // Hz, the grid maximum
  double modal_frequency = 0;           // Hz, the lossless mode path 2 started from (0: not run)
  double complex_frequency = 0, complex_bandwidth = 0;  // Hz, path 2 (0: not run or not converged)
  int complex_iterations = 0;
};

struct Formant3dResult {
  std::vector<Formant3d> formants;
  FormantQuantity quantity = FormantQuantity::u_lips;  // |U_out/U_in|; p_lips for a rigid outlet
  int peaks_found = 0;
  int extra_solves = 0;
};

// Throws InputError when the sweep has fewer than 5 points.
Formant3dResult find_formants_3d(const HelmholtzSystem& system, const Sweep3d& sweep,
                                 const Formant3dOptions& options = {});

// Path 2 alone: the complex eigenfrequency (Hz, Im > 0 for a decaying mode) nearest the lossless mode `shape`
// (num_nodes) at `f0` Hz; `iterations` receives the count (negative when not converged).
cplx refine_complex_mode(const HelmholtzSystem& system, double f0, const Eigen::VectorXd& shape,
                         const Formant3dOptions& options, int* iterations = nullptr);

}  // namespace vtrecon::acoustics
