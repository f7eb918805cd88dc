#pragma once
// A PNG line plot (cairo) of a transfer function's magnitude in dB with the formants marked.
#include <filesystem>
#include <string>
#include <vector>

#include <vtrecon/acoustics/find_formants.hpp>

namespace vtrecon::acoustics {

struct SpectrumPlotOptions {
  int width = 1000, height = 560;  // pixels
  std::string title;               // e.g. the input file name
  double dynamic_range = 60.0;     // dB shown below the highest peak
};

// Plots 20 log10 |H| of `quantity` over the grid of `tf`, dashed lines and labels at each formant.
// Written to a temporary name then renamed; RunError if cairo cannot write the file.
void plot_spectrum_png(const TransferFunction& tf, FormantQuantity quantity, const std::vector<Formant>& formants,
                       const std::filesystem::path& file, const SpectrumPlotOptions& options = {});

}  // namespace vtrecon::acoustics
