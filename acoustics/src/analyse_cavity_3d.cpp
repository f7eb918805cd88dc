#include <vtrecon/acoustics/analyse_cavity_3d.hpp>

#include <chrono>
#include <cmath>
#include <ostream>

#include <vtrecon/acoustics/plot_spectrum.hpp>
#include <vtrecon/acoustics/write_pressure_vtu.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::acoustics {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void validate(const Analysis3dOptions& o) {
  if (!(o.f_min > 0) || !(o.f_max > o.f_min) || !(o.df > 0) || !std::isfinite(o.f_max) || o.max_frequencies < 1)
    throw InputError("acoustics3d: frequency grid f_min " + std::to_string(o.f_min) + ", f_max " +
                     std::to_string(o.f_max) + ", df " + std::to_string(o.df) + " Hz, max_frequencies " +
                     std::to_string(o.max_frequencies) +
                     "; expected 0 < f_min < f_max (finite), df > 0 and max_frequencies >= 1");
  const double count = std::floor((o.f_max - o.f_min) / o.df + 1e-9) + 1;
  if (count > o.max_frequencies)
    throw InputError("acoustics3d: the sweep " + std::to_string(o.f_min) + ".." + std::to_string(o.f_max) +
                     " Hz in steps of " + std::to_string(o.df) + " Hz has " +
                     std::to_string(static_cast<long long>(std::min(count, 1e18))) +
                     " frequencies, more than the budget max_frequencies = " + std::to_string(o.max_frequencies) +
                     " (stopped before the first solve); expected a larger df or a narrower range");
  if (o.modes < 0) throw InputError("acoustics3d: modes " + std::to_string(o.modes) + "; expected >= 0");
}

double db(cplx x) { return 20 * std::log10(std::max(std::abs(x), 1e-300)); }

}  // namespace

Analysis3dResult analyse_cavity_3d(const TetMesh& mesh, const Analysis3dOptions& o) {
  validate(o);
  Analysis3dResult r;
  auto t0 = std::chrono::steady_clock::now();
  AcousticMesh am = o.solver.outlet == OutletCondition::radiation
                        ? make_radiation_acoustic_mesh(mesh, o.radiation, o.mesh, &r.radiation)
                        : make_acoustic_mesh(mesh, o.mesh);
  r.radiation.mesh = TetMesh{};
  r.resolution = mesh_resolution(am, o.solver.air.c, o.nodes_per_wavelength);
  if (auto w = resolution_warning(am, o.solver.air.c, o.f_max, o.nodes_per_wavelength); !w.empty())
    r.warnings.push_back(w);
  r.system = build_helmholtz_system(std::move(am), o.solver);
  r.seconds_assembly = seconds_since(t0);
  std::vector<double> f;
  for (double x = o.f_min; x <= o.f_max + 1e-9; x += o.df) f.push_back(x);
  r.sweep = sweep_frequencies(r.system, f);
  t0 = std::chrono::steady_clock::now();
  r.formants = find_formants_3d(r.system, r.sweep, o.formants);
  r.seconds_formants = seconds_since(t0);
  if (static_cast<int>(r.formants.formants.size()) < o.formants.count)
    r.warnings.push_back("acoustics3d: only " + std::to_string(r.formants.formants.size()) + " of " +
                         std::to_string(o.formants.count) + " formants below " + std::to_string(o.f_max) + " Hz");
  if (o.modes > 0) {
    ModalOptions mo;
    mo.count = o.modes;
    r.modes = compute_modes(r.system, mo);
  }
  if (o.fields)
    for (const auto& fm : r.formants.formants) r.fields.push_back(solve_pressure(r.system, fm.frequency));
  if (o.vowel) {
    try {
      r.vowel = synthesize_vowel_3d(r.sweep, o.vowel_options);
    } catch (const RunError& e) {
      r.warnings.push_back(std::string("acoustics3d: no vowel_3d.wav: ") + e.what());
    }
  }
  return r;
}

nlohmann::json analysis_3d_to_json(const Analysis3dResult& r, const Analysis3dOptions& o) {
  using nlohmann::json;
  const auto& s = r.system;
  json j;
  j["mesh"] = {{"name", s.mesh.name},
               {"order", s.mesh.order},
               {"nodes", s.mesh.num_nodes()},
               {"elements", s.mesh.num_elements()},
               {"curved_elements", s.matrices.curved_elements},
               {"volume_cm3", (s.matrices.volume - s.matrices.radiation_volume) * 1e6},
               {"inlet_area_cm2", s.matrices.inlet_area * 1e4},
               {"outlet_area_cm2", s.matrices.outlet_area * 1e4},
               {"wall_area_cm2", s.matrices.wall_area * 1e4},
               {"longest_edge_mm", r.resolution.longest_edge * 1e3},
               {"mean_edge_mm", r.resolution.mean_edge * 1e3},
               {"f_max_resolved_Hz", r.resolution.f_max_resolved}};
  j["options"] = {{"outlet", to_string(o.solver.outlet)},
                  {"wall", to_string(o.solver.wall)},
                  {"solver", to_string(o.solver.solver)},
                  {"rho_kg_m3", o.solver.air.rho},
                  {"c_m_s", o.solver.air.c},
                  {"wall_mass_kg_m2", o.solver.wall_constants.mass},
                  {"wall_resistance_Pa_s_m", o.solver.wall_constants.resistance},
                  {"wall_stiffness_Pa_m", o.solver.wall_constants.stiffness},
                  {"f_min_Hz", o.f_min},
                  {"f_max_Hz", o.f_max},
                  {"df_Hz", o.df},
                  {"formants_from", to_string(r.formants.quantity)}};
  json fs = json::array();
  for (const auto& f : r.formants.formants)
    fs.push_back({{"frequency_Hz", f.frequency},
                  {"bandwidth_Hz", f.bandwidth},
                  {"peak_dB", f.peak_dB},
                  {"grid_estimate_Hz", f.grid_estimate},
                  {"lossless_mode_Hz", f.modal_frequency},
                  {"complex_frequency_Hz", f.complex_frequency},
                  {"complex_bandwidth_Hz", f.complex_bandwidth},
                  {"complex_iterations", f.complex_iterations}});
  j["formants"] = fs;
  if (o.solver.outlet == OutletCondition::radiation)
    j["radiation_domain"] = {{"radius_mm", r.radiation.radius * 1e3},
                             {"outlet_equivalent_radius_mm", r.radiation.outlet_radius * 1e3},
                             {"abc", o.solver.abc_order == 2 ? "Bayliss-Turkel 2nd order" : "Bayliss-Turkel 1st order"},
                             {"rings", r.radiation.rings},
                             {"layers", r.radiation.layers},
                             {"tetrahedra", r.radiation.radiation_tets},
                             {"half_ball_volume_cm3", s.matrices.radiation_volume * 1e6},
                             {"hemisphere_area_cm2", s.matrices.far_area * 1e4},
                             {"baffle_area_cm2", s.matrices.baffle_area * 1e4},
                             {"p_out", "mean pressure over the outlet (lips) face"},
                             {"baffle", r.radiation.baffle ? "infinite rigid baffle (half-space, flanged)"
                                                           : "none (free field around a thin pipe, unflanged)"}};
  j["modes_Hz"] = r.modes.frequency;
  j["timing_s"] = {{"assembly", r.seconds_assembly},
                   {"sweep", r.sweep.seconds},
                   {"formants", r.seconds_formants},
                   {"modes", r.modes.seconds}};
  if (!r.vowel.samples.empty())
    j["vowel_3d"] = {{"file", "vowel_3d.wav"},
                     {"sample_rate_Hz", r.vowel.sample_rate},
                     {"duration_s", o.vowel_options.synthesis.duration},
                     {"f0_Hz", o.vowel_options.synthesis.glottis.f0},
                     {"pulses", r.vowel.pulses},
                     {"response", "P_rad/U_in (simple source at the radiation distance), sweep interpolated"},
                     {"pascal_per_unit", r.vowel.scale}};
  j["frequencies"] = r.sweep.response.size();
  j["extra_solves"] = r.formants.extra_solves;
  j["warnings"] = r.warnings;
  return j;
}

void write_analysis_3d_outputs(const Analysis3dResult& r, const Analysis3dOptions& o,
                               const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  write_file_atomic(out / "transfer_function_3d.csv", [&](std::ostream& csv) {
    csv << "frequency_Hz,u_out_over_u_in_magnitude_dB,u_out_over_u_in_phase_rad,p_out_over_u_in_magnitude_dB,"
           "p_radiated_over_u_in_magnitude_dB,z_in_magnitude_dB\n";
    for (const auto& x : r.sweep.response)
      csv << x.frequency << ',' << db(x.u_out) << ',' << std::arg(x.u_out) << ',' << db(x.p_out) << ','
          << db(x.p_radiated) << ',' << db(x.p_in) << '\n';
  });
  write_file_atomic(out / "formants_3d.json", [&](std::ostream& js) { js << analysis_3d_to_json(r, o).dump(2) << '\n'; });
  if (o.plot) {
    std::vector<Formant> marks;
    for (const auto& f : r.formants.formants) marks.push_back({f.frequency, f.bandwidth, f.peak_dB, f.grid_estimate});
    SpectrumPlotOptions po;
    po.title = "3D Helmholtz: " + r.system.mesh.name + " (" + to_string(o.solver.outlet) + " outlet, " +
               to_string(o.solver.wall) + " walls, order " + std::to_string(r.system.mesh.order) + ")";
    plot_spectrum_png(to_transfer_function(r.sweep), r.formants.quantity, marks, out / "spectrum_3d.png", po);
  }
  if (!r.vowel.samples.empty()) write_wav(r.vowel.samples, r.vowel.sample_rate, out / "vowel_3d.wav");
  for (size_t k = 0; k < r.fields.size(); ++k)
    write_pressure_vtu(r.system.mesh, r.fields[k], out / ("pressure_F" + std::to_string(k + 1) + ".vtu"));
}

}  // namespace vtrecon::acoustics
