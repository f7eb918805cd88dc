#pragma once
// Formants and -3 dB bandwidths of a tract model.
//
// 1. Peak picking: local maxima of |H| on a uniform grid (df), each refined by a parabola through the dB values
//    of the maximum and its two neighbours (what Story's code does on its 10 Hz grid).
// 2. Refinement (optional, on by default): a golden-section search for the maximum of |H(f)| evaluated by the
//    model itself (not interpolated) in [f_peak - df, f_peak + df], to `tolerance` Hz.
// 3. Bandwidth: from the refined peak, step outwards by df until |H| falls below peak/sqrt(2), then bisect the
//    crossing on the model to `tolerance`; B = f_hi - f_lo. A side that reaches a valley (the next formant)
//    before -3 dB uses the other side's half-width twice (flagged in `bandwidth_one_sided`).
#include <string>
#include <vector>

#include <vtrecon/acoustics/tube_model.hpp>

namespace vtrecon::acoustics {

// Which transfer function the peaks are picked from.
enum class FormantQuantity { u_lips, p_lips, p_radiated };
std::string to_string(FormantQuantity);
FormantQuantity parse_formant_quantity(const std::string& s, const std::string& what = "formant quantity");

struct FormantOptions {
  FormantQuantity quantity = FormantQuantity::u_lips;
  int count = 5;               // F1..F<count>
  double df = 10.0;            // Hz, grid spacing for peak picking
  double f_min = 10.0;         // Hz
  double f_max = 6000.0;       // Hz
  bool refine = true;          // golden-section search on the model's |H|
  double tolerance = 1e-3;     // Hz
};

struct Formant {
  double frequency = 0.0;        // Hz (refined if FormantOptions::refine, else the parabolic estimate)
  double bandwidth = 0.0;        // Hz, -3 dB
  double peak_dB = 0.0;          // 20 log10 |H| at the peak
  double grid_estimate = 0.0;    // Hz, parabolic interpolation on the grid
  bool bandwidth_one_sided = false;
};

struct FormantResult {
  std::vector<Formant> formants;  // ascending; fewer than `count` if the range holds fewer peaks
  int peaks_found = 0;            // all local maxima in [f_min, f_max]
  int model_evaluations = 0;
};

cplx select(const TractResponse& r, FormantQuantity q);

FormantResult find_formants(const AreaFunction& af, const TubeModelOptions& model,
                            const FormantOptions& options = {});

}  // namespace vtrecon::acoustics
