#pragma once
// The 1D transmission-line model of a cavity's area function beside the 3D solver's result on its mesh, under
// matching conditions: the same air and wall constants, yielding walls iff the 3D walls are `impedance`, no
// viscous or heat-conduction loss (the 3D model has none), radiation open_end for a `zero` outlet and
// piston_baffle for `baffle`, a closed glottis (ideal flow source) in both. Formants from |U_lips/U_glottis|.
// Outputs: comparison_1d_3d.json (formants, bandwidths, relative differences) and comparison_1d_3d.png.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include <vtrecon/acoustics/analyse_cavity_3d.hpp>
#include <vtrecon/acoustics/area_function.hpp>
#include <vtrecon/acoustics/find_formants.hpp>

namespace vtrecon::acoustics {

struct Comparison1d3d {
  TubeModelOptions model;             // the 1D model used
  TransferFunction one_d;             // on the 3D sweep's grid
  FormantResult one_d_formants;
  std::vector<double> difference;     // (F_3D - F_1D) / F_1D per formant both have
};

// Throws InputError for a `rigid` outlet (the 1D model has no closed lip end).
Comparison1d3d compare_with_1d(const AreaFunction& af, const Analysis3dResult& r, const Analysis3dOptions& o);
nlohmann::json to_json(const Comparison1d3d& c, const Analysis3dResult& r);
void write_comparison_outputs(const Comparison1d3d& c, const Analysis3dResult& r, const std::filesystem::path& out_dir);

}  // namespace vtrecon::acoustics
