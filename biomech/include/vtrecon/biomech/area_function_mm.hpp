#pragma once
// Vocal-tract area functions (area versus distance from the glottis) as the phantom generator consumes them:
// read from CSV (the format of ../shared/reference/areafunctions), taken from bundled presets, or blended.
// In millimetres, as geometry is; the acoustics module's own vtrecon::acoustics::AreaFunction is in SI units.
#include <filesystem>
#include <string>
#include <vector>

namespace vtrecon {

// Row k is a tube section centred at s_mm[k]; between centres the area is interpolated linearly and it is
// constant from the glottis (s = 0) to the first centre and from the last centre to the lips (s = length_mm).
// That continuous function is the "exact" area function a phantom realises: it takes the tabulated value at
// every section centre.
struct AreaFunctionMm {
  std::vector<double> s_mm;       // section centres, strictly increasing, > 0
  std::vector<double> area_mm2;   // > 0
  double length_mm = 0;           // glottis to lips
  std::string name;

  double area_at(double s_mm) const;       // the piecewise-linear function described above
  double integral_mm3() const;             // its exact integral over [0, length_mm]
  double max_area_mm2() const;
};

// Reads "x,area" CSV with a header naming the units: x_cm_from_glottis|x_cm|s_cm|s_mm|x_mm and area_cm2|area_mm2.
// length_mm = last centre + half the last section spacing. Throws InputError naming the file and line for a
// missing/unknown header, a malformed number, non-increasing positions, a non-positive area or < 2 rows.
AreaFunctionMm load_area_function_csv(const std::filesystem::path& file);

// Bundled presets: "a", "i", "u" (Story, Titze & Hoffman 1996, Table III: /aa/, /iy/, /uw/ of subject BS).
// Throws InputError listing the known names for anything else.
AreaFunctionMm area_function_preset(const std::string& name);
std::vector<std::string> area_function_preset_names();

// Shape at weight w in [0, 1] between two area functions: lengths interpolated linearly, areas interpolated at
// the same fraction of the length. The result has max(n_from, n_to) uniform sections so that every frame of a
// sequence has the same number of rows.
AreaFunctionMm blend_area_functions(const AreaFunctionMm& from, const AreaFunctionMm& to, double w);

}  // namespace vtrecon
