#pragma once
// The 1D acoustic analysis beside a reconstruction's results (what `vtrecon reconstruct --acoustics` writes): the
// area function the reconstruction wrote is read back exactly as `vtrecon acoustics DIR` would read it.
#include <filesystem>
#include <nlohmann/json.hpp>

namespace vtrecon::acoustics {

// Reads dir/area_function.csv, analyses it with the default AcousticsOptions and writes transfer_function.csv,
// formants.json, vowel.wav and spectrum.png into `dir` (write_acoustics_outputs). formants.json names its input
// "area_function.csv", relative to `dir` where it sits next to it (so `dir` may be a staging folder renamed
// later). Returns formants.json's content.
nlohmann::json write_frame_acoustics(const std::filesystem::path& dir);

}  // namespace vtrecon::acoustics
