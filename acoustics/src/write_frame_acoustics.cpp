#include <vtrecon/acoustics/write_frame_acoustics.hpp>

#include <vtrecon/acoustics/analyse_tract.hpp>

namespace vtrecon::acoustics {

nlohmann::json write_frame_acoustics(const std::filesystem::path& dir) {
  const AcousticsOptions ao;
  AreaFunction af = load_area_function(dir);
  af.source = "area_function.csv";
  const AcousticsResult ar = analyse_tract(af, ao);
  write_acoustics_outputs(ar, ao, dir);
  return formants_to_json(ar, ao);
}

}  // namespace vtrecon::acoustics
