#pragma once
// The synthesized vowel of a 3D Helmholtz sweep (issue 18): the 1D path's Rosenberg glottal pulse train convolved
// with the impulse response of the 3D radiated-pressure response P_rad/U_in = j w rho U_out / (4 pi r U_in)
// (helmholtz_solver.hpp; the 1D model's simple source at the same distance), through synthesize_from_response
// (synthesize_vowel.hpp). The sweep is sampled on a grid (20 Hz by default), the impulse response needs it on the
// FFT grid (2.7 Hz at 44.1 kHz, 16384 samples), so it is interpolated. Not H itself: near a formant H ~ a/(f - s)
// (one complex pole s), so 1/H is linear in f there and linear interpolation of 1/H (here f/P_rad, the same up to
// a constant) is exact for an isolated pole; H's zeros (side-branch antiresonances) become poles of 1/H, where
// the interpolated |H| is small anyway. Measured on the branchless phantom tract with 50 Hz steps: Praat's F1/F2
// of the vowel -2.1/-1.9 % from the 3D formants with this, -12/-6 % with log-magnitude/phase interpolation.
#include <vector>

#include <vtrecon/acoustics/helmholtz_solver.hpp>
#include <vtrecon/acoustics/synthesize_vowel.hpp>

namespace vtrecon::acoustics {

struct Vowel3dOptions {
  SynthesisOptions synthesis;  // 44.1 kHz, 1 s, f0 100 Hz: the 1D path's defaults, so both vowels compare
  // Relative width of the raised-cosine low-pass just below the sweep's last frequency f_max: the response is
  // unknown above f_max, and an abrupt cut would ring (Gibbs) in the impulse response. 5 % of 10 kHz = 500 Hz
  // leaves F1-F5 (below 5 kHz) untouched.
  double taper_fraction = 0.05;
};

// P_rad/U_in at f (Hz) from the sweep: interpolated as above inside the sweep, falling linearly to 0 at f = 0
// below the first frequency (P_rad ~ j w rho U_out / (4 pi r) vanishes at DC), tapered to 0 over
// [f_max (1 - taper_fraction), f_max] and 0 above. InputError for fewer than 2 frequencies.
class SampledRadiatedResponse {
 public:
  SampledRadiatedResponse(const Sweep3d& sweep, double taper_fraction);
  cplx operator()(double f) const;

 private:
  std::vector<double> f_;   // Hz
  std::vector<cplx> g_;     // f / P_rad(f), Hz per (Pa s/m^3)
  double taper_begin_ = 0;
};

// InputError for an empty/one-frequency sweep or bad synthesis options; RunError when the response is silent.
SynthesisResult synthesize_vowel_3d(const Sweep3d& sweep, const Vowel3dOptions& options = {});

}  // namespace vtrecon::acoustics
