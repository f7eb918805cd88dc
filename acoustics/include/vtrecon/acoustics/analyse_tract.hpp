#pragma once
// The acoustic client end to end: area function -> transfer functions, formants, a synthesized vowel, a plot,
// and the files `vtrecon acoustics` (and `vtrecon reconstruct --acoustics`) write.
#include <filesystem>
#include <nlohmann/json.hpp>

#include <vtrecon/acoustics/find_formants.hpp>
#include <vtrecon/acoustics/plot_spectrum.hpp>
#include <vtrecon/acoustics/synthesize_vowel.hpp>

namespace vtrecon::acoustics {

struct AcousticsOptions {
  TubeModelOptions model;
  FormantOptions formants;
  SynthesisOptions synthesis;
  double tf_df = 5.0;          // Hz, grid of transfer_function.csv and the plot
  int resample = 0;            // > 0: resample the area function to this many equal segments first
  bool synthesize = true;      // vowel.wav
  bool plot = true;            // spectrum.png
};

struct AcousticsResult {
  AreaFunction area_function;  // as analysed (after resampling)
  TransferFunction transfer_function;
  FormantResult formants;
  SynthesisResult synthesis;   // empty when not synthesized
};

// Area function from a CSV (read_area_function_csv) or from a reconstruction result directory holding
// area_function.csv. InputError when neither exists.
AreaFunction load_area_function(const std::filesystem::path& csv_or_result_dir);

AcousticsResult analyse_tract(const AreaFunction& af, const AcousticsOptions& options = {});

// Every option that determined the result, with units in the key names.
nlohmann::json options_to_json(const AcousticsOptions& options);
// formants.json: F1..Fn and B1..Bn (Hz, null where the range held no such formant), the formant details,
// the area function summary and options_to_json.
nlohmann::json formants_to_json(const AcousticsResult& result, const AcousticsOptions& options);

// Writes transfer_function.csv, formants.json, and (if enabled) vowel.wav and spectrum.png into out_dir
// (created if missing). Each file is written to a temporary name then renamed.
void write_acoustics_outputs(const AcousticsResult& result, const AcousticsOptions& options,
                             const std::filesystem::path& out_dir);

}  // namespace vtrecon::acoustics
