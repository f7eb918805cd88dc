// vtrecon acoustics: area function (CSV or reconstruction result directory) -> transfer functions, formants,
// a synthesized vowel and a spectrum plot.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "commands.hpp"
#include <vtrecon/acoustics/analyse_tract.hpp>
#include <vtrecon/error.hpp>

namespace vtrecon::tool {

namespace {

struct AcousticsArgs {
  std::string input, out;
  std::string model = "standard", sections = "distributed", radiation, glottis = "closed", quantity;
  bool no_viscous = false, no_heat = false, no_walls = false, lossless = false;
  bool no_wav = false, no_png = false, no_refine = false, json = false;
  double f_max = 6000.0, df = 10.0, tf_df = 5.0;
  int count = 5, resample = 0;
  double f0 = 100.0, duration = 1.0, oq = 0.6, sq = 2.5, jitter = 0.0;
  int sample_rate = 44100;
  double wall_mass = -1, wall_resistance = -1, wall_stiffness = -1, f_t = -1;
};

int run_acoustics(const AcousticsArgs& a) {
  using namespace vtrecon::acoustics;
  AcousticsOptions o;
  const LossModel loss = parse_loss_model(a.model, "--model");
  o.model = loss == LossModel::sondhi_schroeter ? TubeModelOptions::sondhi_schroeter() : TubeModelOptions{};
  o.model.sections = parse_section_model(a.sections, "--sections");
  if (!a.radiation.empty()) o.model.radiation = parse_radiation(a.radiation, "--radiation");
  o.model.glottis = parse_glottis(a.glottis, "--glottis");
  if (a.no_viscous || a.lossless) o.model.viscous = false;
  if (a.no_heat || a.lossless) o.model.heat_conduction = false;
  if (a.no_walls || a.lossless) o.model.yielding_walls = false;
  if (a.wall_mass >= 0) o.model.wall.mass = a.wall_mass;
  if (a.wall_resistance >= 0) o.model.wall.resistance = a.wall_resistance;
  if (a.wall_stiffness >= 0) o.model.wall.stiffness = a.wall_stiffness;
  if (a.f_t >= 0) o.model.sondhi.f_t = a.f_t;
  // Story's code picks peaks of P_lips/U_glottis; the standard model reports the volume-velocity transfer.
  o.formants.quantity = !a.quantity.empty() ? parse_formant_quantity(a.quantity, "--formants-from")
                        : loss == LossModel::sondhi_schroeter && o.model.radiation != Radiation::open_end
                            ? FormantQuantity::p_lips
                            : FormantQuantity::u_lips;
  o.formants.count = a.count;
  o.formants.df = a.df;
  o.formants.f_max = a.f_max;
  o.formants.refine = !a.no_refine;
  o.tf_df = a.tf_df;
  o.resample = a.resample;
  o.synthesize = !a.no_wav;
  o.plot = !a.no_png;
  o.synthesis.sample_rate = a.sample_rate;
  o.synthesis.duration = a.duration;
  o.synthesis.glottis.f0 = a.f0;
  o.synthesis.glottis.open_quotient = a.oq;
  o.synthesis.glottis.speed_quotient = a.sq;
  o.synthesis.glottis.jitter = a.jitter;
  if (o.synthesize && a.lossless)
    throw InputError("--lossless: a lossless tract rings forever and cannot be synthesised; add --no-wav");

  const AreaFunction af = load_area_function(a.input);
  spdlog::info("{}: {} segments, {:.2f} cm, {:.2f} cm^3", af.source, af.size(), af.total_length() * 100,
               af.volume() * 1e6);
  if (af.dropped_sections > 0)
    spdlog::warn("{}: {} leaked plane(s) skipped; their neighbours' cells span them", af.source,
                 af.dropped_sections);
  const AcousticsResult r = analyse_tract(af, o);
  write_acoustics_outputs(r, o, a.out);
  if (a.json) {
    std::cout << formants_to_json(r, o).dump(2) << "\n";
  } else {
    for (size_t k = 0; k < r.formants.formants.size(); ++k) {
      const auto& f = r.formants.formants[k];
      std::printf("F%zu = %8.1f Hz   B%zu = %6.1f Hz%s\n", k + 1, f.frequency, k + 1, f.bandwidth,
                  f.bandwidth_one_sided ? " (one-sided)" : "");
    }
    std::printf("wrote %s/{transfer_function.csv, formants.json%s%s}\n", a.out.c_str(),
                o.synthesize ? ", vowel.wav" : "", o.plot ? ", spectrum.png" : "");
  }
  if (static_cast<int>(r.formants.formants.size()) < o.formants.count)
    spdlog::warn("only {} of {} formants below {} Hz", r.formants.formants.size(), o.formants.count, a.f_max);
  return 0;
}

}  // namespace

void register_acoustics(CLI::App& app, Action& action) {
  auto args = std::make_shared<AcousticsArgs>();
  auto* cmd = app.add_subcommand(
      "acoustics",
      "Transfer functions, formants (F1-F5, B1-B5), a synthesized vowel and a spectrum plot from an area "
      "function: a CSV (x_cm_from_glottis,area_cm2 or s_mm,area_mm2) or a reconstruction result directory");
  cmd->add_option("input", args->input, "Area-function CSV or result directory holding area_function.csv")
      ->required();
  cmd->add_option("-o,--out", args->out, "Output directory")->required();
  cmd->add_option("--model", args->model, "Loss model: standard (Flanagan/VocalTractLab) or sondhi_schroeter")
      ->capture_default_str();
  cmd->add_option("--sections", args->sections, "Segments: distributed (exact cosh/sinh) or lumped_t")
      ->capture_default_str();
  cmd->add_option("--radiation", args->radiation,
                  "Lip radiation: parallel_rl (default), inertance, piston_baffle, open_end (p = 0)");
  cmd->add_option("--glottis", args->glottis, "closed (ideal flow source) or flow_source (with glottal impedance)")
      ->capture_default_str();
  cmd->add_flag("--no-viscous", args->no_viscous, "Switch the viscous loss off");
  cmd->add_flag("--no-heat", args->no_heat, "Switch the heat-conduction loss off");
  cmd->add_flag("--no-walls", args->no_walls, "Rigid walls");
  cmd->add_flag("--lossless", args->lossless, "All tract losses off (radiation stays as chosen)");
  cmd->add_option("--wall-mass", args->wall_mass, "Wall mass per unit area, kg/m^2 (standard model; default 24)");
  cmd->add_option("--wall-resistance", args->wall_resistance, "Wall resistance per unit area, Pa s/m (default 5e4)");
  cmd->add_option("--wall-stiffness", args->wall_stiffness, "Wall stiffness per unit area, Pa/m (default 1e6)");
  cmd->add_option("--f-t", args->f_t, "Sondhi-Schroeter closed-tract resonance f_t, Hz (default 200)");
  cmd->add_option("--formants-from", args->quantity,
                  "Pick peaks of u_lips, p_lips or p_radiated (default: p_lips for sondhi_schroeter, else u_lips)");
  cmd->add_option("--formants", args->count, "Number of formants")->capture_default_str();
  cmd->add_option("--df", args->df, "Peak-picking grid, Hz")->capture_default_str();
  cmd->add_option("--fmax", args->f_max, "Highest frequency, Hz")->capture_default_str();
  cmd->add_option("--tf-df", args->tf_df, "Grid of transfer_function.csv, Hz")->capture_default_str();
  cmd->add_flag("--no-refine", args->no_refine, "Grid peak + parabolic interpolation only");
  cmd->add_option("--resample", args->resample, "Resample to N equal segments first (volume-preserving)");
  cmd->add_option("--f0", args->f0, "Synthesis: fundamental frequency, Hz")->capture_default_str();
  cmd->add_option("--duration", args->duration, "Synthesis: duration, s")->capture_default_str();
  cmd->add_option("--open-quotient", args->oq, "Synthesis: Rosenberg open quotient")->capture_default_str();
  cmd->add_option("--speed-quotient", args->sq, "Synthesis: opening/closing time")->capture_default_str();
  cmd->add_option("--jitter", args->jitter, "Synthesis: relative period jitter (0 = off)")->capture_default_str();
  cmd->add_option("--sample-rate", args->sample_rate, "Synthesis: sample rate, Hz")->capture_default_str();
  cmd->add_flag("--no-wav", args->no_wav, "Do not synthesize vowel.wav");
  cmd->add_flag("--no-png", args->no_png, "Do not plot spectrum.png");
  cmd->add_flag("--json", args->json, "Print formants.json on stdout");
  cmd->footer("Examples:\n  vtrecon acoustics results/default --out results/default/acoustics\n  vtrecon acoustics ../shared/reference/areafunctions/story2008_2002set_aa.csv --out /tmp/aa");
  cmd->callback([args, &action] { action = [args] { return run_acoustics(*args); }; });
}

}  // namespace vtrecon::tool
