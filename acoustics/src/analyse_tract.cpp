#include <vtrecon/acoustics/analyse_tract.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::acoustics {
namespace {

void write_text_atomically(const std::filesystem::path& file, const std::string& text) {
  write_file_atomic(file, [&](std::ostream& out) { out << text; }, true);
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

AreaFunction load_area_function(const std::filesystem::path& input) {
  std::error_code ec;
  if (std::filesystem::is_directory(input, ec)) {
    const auto csv = input / "area_function.csv";
    if (!std::filesystem::exists(csv))
      throw InputError(input.string() + ": a directory without area_function.csv; expected an area-function CSV "
                       "or a reconstruction result directory");
    return read_area_function_csv(csv);
  }
  if (!std::filesystem::exists(input))
    throw InputError(input.string() + ": no such file or directory; expected an area-function CSV or a "
                     "reconstruction result directory");
  return read_area_function_csv(input);
}

AcousticsResult analyse_tract(const AreaFunction& input, const AcousticsOptions& o) {
  validate(input);
  validate(o.model);
  if (o.resample < 0 || o.resample == 1)
    throw InputError("acoustics: resample = " + std::to_string(o.resample) + "; expected 0 (off) or >= 2");
  if (!std::isfinite(o.tf_df) || o.tf_df <= 0.0)
    throw InputError("acoustics: tf_df = " + std::to_string(o.tf_df) + " Hz; expected > 0");
  AcousticsResult r;
  r.area_function = o.resample > 0 ? resample_area_function(input, o.resample) : input;
  r.transfer_function = compute_transfer_function(r.area_function, o.model, o.formants.f_max, o.tf_df, o.tf_df);
  r.formants = find_formants(r.area_function, o.model, o.formants);
  if (o.synthesize) r.synthesis = synthesize_vowel(r.area_function, o.model, o.synthesis);
  return r;
}

nlohmann::json options_to_json(const AcousticsOptions& o) {
  const auto& m = o.model;
  nlohmann::json model = {
      {"loss_model", to_string(m.loss)},
      {"sections", to_string(m.sections)},
      {"viscous", m.viscous},
      {"heat_conduction", m.heat_conduction},
      {"yielding_walls", m.yielding_walls},
      {"radiation", to_string(m.radiation)},
      {"glottis", to_string(m.glottis)},
      {"radiation_distance_m", m.radiation_distance},
      {"air",
       {{"rho_kg_m3", m.air.rho},
        {"c_m_s", m.air.c},
        {"mu_Pa_s", m.air.mu},
        {"lambda_W_mK", m.air.lambda},
        {"c_p_J_kgK", m.air.c_p},
        {"eta", m.air.eta}}},
  };
  if (m.loss == LossModel::standard)
    model["wall"] = {{"mass_kg_m2", m.wall.mass},
                     {"resistance_Pa_s_m", m.wall.resistance},
                     {"stiffness_Pa_m", m.wall.stiffness}};
  else
    model["sondhi_schroeter"] = {
        {"r_1_s", m.sondhi.r}, {"f_w_Hz", m.sondhi.f_w}, {"f_t_Hz", m.sondhi.f_t}, {"q_1_s", m.sondhi.q}};
  if (m.glottis == Glottis::flow_source)
    model["glottal_impedance"] = {{"resistance_Pa_s_m3", m.glottal.resistance},
                                  {"inertance_kg_m4", m.glottal.inertance}};
  const auto& f = o.formants;
  const auto& s = o.synthesis;
  return {
      {"model", model},
      {"formant_search",
       {{"transfer_function", to_string(f.quantity)},
        {"count", f.count},
        {"grid_df_Hz", f.df},
        {"f_min_Hz", f.f_min},
        {"f_max_Hz", f.f_max},
        {"peak_picking", "parabolic interpolation of dB on the grid"},
        {"refinement", f.refine ? "golden-section maximisation of the model's |H|" : "none"},
        {"bandwidth", "-3 dB crossings bisected on the model"},
        {"tolerance_Hz", f.tolerance}}},
      {"synthesis",
       {{"enabled", o.synthesize},
        {"glottal_pulse", "Rosenberg type C"},
        {"sample_rate_Hz", s.sample_rate},
        {"duration_s", s.duration},
        {"f0_Hz", s.glottis.f0},
        {"open_quotient", s.glottis.open_quotient},
        {"speed_quotient", s.glottis.speed_quotient},
        {"amplitude_m3_s", s.glottis.amplitude},
        {"jitter", s.glottis.jitter},
        {"seed", s.glottis.seed},
        {"impulse_response_samples", s.impulse_response_samples},
        {"fade_s", s.fade},
        {"peak", s.peak},
        {"filter", "P_radiated/U_glottis"}}},
      {"transfer_function_df_Hz", o.tf_df},
      {"resample_segments", o.resample},
  };
}

nlohmann::json formants_to_json(const AcousticsResult& r, const AcousticsOptions& o) {
  nlohmann::json j;
  nlohmann::json fs = nlohmann::json::object(), bs = nlohmann::json::object(), details = nlohmann::json::array();
  for (int k = 0; k < o.formants.count; ++k) {
    const bool have = k < static_cast<int>(r.formants.formants.size());
    const std::string n = std::to_string(k + 1);
    fs["F" + n] = have ? number_or_null(r.formants.formants[k].frequency) : nlohmann::json(nullptr);
    bs["B" + n] = have ? number_or_null(r.formants.formants[k].bandwidth) : nlohmann::json(nullptr);
  }
  for (const auto& f : r.formants.formants)
    details.push_back({{"frequency_Hz", f.frequency},
                       {"bandwidth_Hz", number_or_null(f.bandwidth)},
                       {"bandwidth_one_sided", f.bandwidth_one_sided},
                       {"peak_dB", f.peak_dB},
                       {"grid_estimate_Hz", f.grid_estimate}});
  j["formants_Hz"] = fs;
  j["bandwidths_Hz"] = bs;
  j["formants"] = details;
  j["peaks_found"] = r.formants.peaks_found;
  const auto& af = r.area_function;
  double amin = af.area.front(), amax = af.area.front();
  for (double a : af.area) amin = std::min(amin, a), amax = std::max(amax, a);
  j["area_function"] = {{"source", af.source},
                        {"segments", af.size()},
                        {"leaked_sections_skipped", af.dropped_sections},
                        {"length_cm", af.total_length() * 100.0},
                        {"volume_cm3", af.volume() * 1e6},
                        {"min_area_cm2", amin * 1e4},
                        {"max_area_cm2", amax * 1e4},
                        {"perimeter", af.perimeter.empty() ? "circular (from area)" : "given"}};
  j["options"] = options_to_json(o);
  if (o.synthesize)
    j["synthesis_result"] = {{"pulses", r.synthesis.pulses},
                             {"samples", r.synthesis.samples.size()},
                             {"scale_Pa_per_unit", r.synthesis.scale}};
  return j;
}

void write_acoustics_outputs(const AcousticsResult& r, const AcousticsOptions& o, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir))
    throw RunError(dir.string() + ": cannot create the output directory: " + ec.message());

  std::ostringstream csv;
  csv << "frequency_Hz,u_lips_over_u_glottis_magnitude_dB,u_lips_over_u_glottis_phase_rad,"
         "p_lips_over_u_glottis_magnitude_dB,p_lips_over_u_glottis_phase_rad,"
         "p_radiated_over_u_glottis_magnitude_dB,p_radiated_over_u_glottis_phase_rad,"
         "z_in_magnitude_dB,z_in_phase_rad\n";
  csv << std::setprecision(8);
  auto db = [](cplx v) { return 20.0 * std::log10(std::max(std::abs(v), 1e-300)); };
  const auto& tf = r.transfer_function;
  for (size_t i = 0; i < tf.frequency.size(); ++i) {
    const auto& x = tf.response[i];
    csv << tf.frequency[i] << ',' << db(x.u_lips) << ',' << std::arg(x.u_lips) << ',' << db(x.p_lips) << ','
        << std::arg(x.p_lips) << ',' << db(x.p_radiated) << ',' << std::arg(x.p_radiated) << ',' << db(x.z_in)
        << ',' << std::arg(x.z_in) << '\n';
  }
  write_text_atomically(dir / "transfer_function.csv", csv.str());
  write_text_atomically(dir / "formants.json", formants_to_json(r, o).dump(2) + "\n");
  if (o.synthesize) write_wav(r.synthesis.samples, r.synthesis.sample_rate, dir / "vowel.wav");
  if (o.plot) {
    SpectrumPlotOptions po;
    po.title = std::filesystem::path(r.area_function.source).filename().string();
    plot_spectrum_png(tf, o.formants.quantity, r.formants.formants, dir / "spectrum.png", po);
  }
}

}  // namespace vtrecon::acoustics
