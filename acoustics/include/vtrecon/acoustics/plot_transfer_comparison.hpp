#pragma once
// Several transfer functions in one PNG line plot (cairo), e.g. the 1D model and the 3D solver on the same
// cavity: 20 log10 |H| of one quantity per curve, each curve's formants as short ticks in its colour, a legend.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <vtrecon/acoustics/find_formants.hpp>
#include <vtrecon/acoustics/plot_spectrum.hpp>

namespace vtrecon::acoustics {

struct TransferCurve {
  std::string label;                    // legend text
  TransferFunction tf;
  std::vector<double> formants;         // Hz, marked with ticks
  std::array<double, 3> rgb{0.1, 0.25, 0.7};
};

// Throws InputError for fewer than one curve or a curve of fewer than 2 points; RunError if the file cannot be written.
void plot_transfer_comparison_png(const std::vector<TransferCurve>& curves, FormantQuantity quantity,
                                  const std::filesystem::path& file, const SpectrumPlotOptions& options = {});

}  // namespace vtrecon::acoustics
