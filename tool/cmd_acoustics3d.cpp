// vtrecon acoustics3d: a labelled tetrahedral cavity mesh (MSH 2.2/4.1 with inlet/outlet groups) -> 3D Helmholtz
// transfer function, formants and bandwidths (|H| peaks and complex eigenvalues), lossless modes, pressure fields.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "commands.hpp"
#include <vtrecon/acoustics/analyse_cavity_3d.hpp>
#include <vtrecon/acoustics/analyse_tract.hpp>
#include <vtrecon/acoustics/compare_1d_3d.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/acoustics/wall_pressure.hpp>
#include <vtrecon/mesh/read_tet_mesh.hpp>
#include <vtrecon/viewer_offscreen/render_surface_field.hpp>
#include <vtrecon/viewer_offscreen/tract_frame_from_openings.hpp>

namespace vtrecon::tool {
namespace {

struct Acoustics3dArgs {
  std::string input, out, compare_1d, outlet = "zero", wall = "impedance", solver = "umfpack", baffle = "infinite";
  int order = 2, count = 5, modes = 20, threads = 0, abc = 2, max_frequencies = 5000;
  double f_min = 20, f_max = 10000, df = 20, radius_mm = 0, f0 = 100, duration = 1;
  bool no_fields = false, no_png = false, no_complex = false, json = false, no_wav = false;
};

// pressure_F<k>.png next to pressure_F<k>.vtu: |p| on the cavity's boundary at each formant, lateral view.
void write_wall_pressure_pngs(const vtrecon::acoustics::Analysis3dResult& r, const std::string& out) {
  for (size_t k = 0; k < r.fields.size() && k < r.formants.formants.size(); ++k) {
    auto w = vtrecon::acoustics::wall_pressure(r.system.mesh, r.fields[k]);
    for (double& v : w.abs_p) v *= 1e-6;  // Pa per m^3/s -> Pa per cm^3/s
    SurfaceFieldOptions so;
    so.frame = tract_frame_from_openings(w.surface);
    char title[160];
    std::snprintf(title, sizeof title, "%s: |p| at F%zu = %.0f Hz (max %.3g Pa per cm^3/s)", r.system.mesh.name.c_str(),
                  k + 1, r.formants.formants[k].frequency, *std::max_element(w.abs_p.begin(), w.abs_p.end()));
    so.title = title;
    so.unit = "|p|, Pa per cm^3/s";
    so.value_min = 0.0;
    const auto img = render_surface_field(w.surface, w.abs_p, so);
    write_png(img.image, std::filesystem::path(out) / ("pressure_F" + std::to_string(k + 1) + ".png"));
  }
}

int run_acoustics3d(const Acoustics3dArgs& a) {
  using namespace vtrecon::acoustics;
  Analysis3dOptions o;
  o.mesh.order = a.order;
  o.solver.outlet = parse_outlet_condition(a.outlet, "--outlet");
  o.solver.wall = parse_wall_condition(a.wall, "--wall");
  o.solver.solver = parse_linear_solver(a.solver, "--solver");
  o.solver.threads = a.threads;
  o.solver.abc_order = a.abc;
  o.radiation.radius = a.radius_mm * 1e-3;
  if (a.baffle != "infinite" && a.baffle != "none")
    throw InputError("--baffle '" + a.baffle + "'; expected infinite (half-space, flanged) or none (free field, unflanged)");
  o.radiation.baffle = a.baffle == "infinite";
  o.formants.count = a.count;
  o.formants.complex_modes = !a.no_complex;
  o.f_min = a.f_min;
  o.f_max = a.f_max;
  o.df = a.df;
  o.max_frequencies = a.max_frequencies;
  o.modes = a.modes;
  o.fields = !a.no_fields;
  o.plot = !a.no_png;
  o.vowel = !a.no_wav;
  o.vowel_options.synthesis.glottis.f0 = a.f0;
  o.vowel_options.synthesis.duration = a.duration;
  const TetMesh mesh = read_tet_mesh(a.input);
  const Analysis3dResult r = analyse_cavity_3d(mesh, o);
  for (const auto& w : r.warnings) spdlog::warn("{}", w);
  spdlog::info("{}: {} order-{} elements, {} nodes, {:.2f} cm^3; {} frequencies in {:.1f} s", r.system.mesh.name,
               r.system.mesh.num_elements(), r.system.mesh.order, r.system.mesh.num_nodes(),
               (r.system.matrices.volume - r.system.matrices.radiation_volume) * 1e6, r.sweep.response.size(),
               r.sweep.seconds);
  if (o.solver.outlet == OutletCondition::radiation)
    spdlog::info("radiation domain: {} R = {:.1f} mm ({:.1f} outlet radii), {} tetrahedra, BGT{} on the {}",
                 r.radiation.baffle ? "half-ball" : "free-field ball", r.radiation.radius * 1e3,
                 r.radiation.radius / r.radiation.outlet_radius, r.radiation.radiation_tets, o.solver.abc_order,
                 r.radiation.baffle ? "hemisphere" : "sphere");
  write_analysis_3d_outputs(r, o, a.out);
  if (o.plot) write_wall_pressure_pngs(r, a.out);
  if (!a.compare_1d.empty()) {
    const Comparison1d3d c = compare_with_1d(load_area_function(a.compare_1d), r, o);
    write_comparison_outputs(c, r, a.out);
    for (size_t k = 0; k < c.difference.size(); ++k)
      spdlog::info("F{}: 3D {:.1f} Hz, 1D {:.1f} Hz ({:+.2f} %)", k + 1, r.formants.formants[k].frequency,
                   c.one_d_formants.formants[k].frequency, 100 * c.difference[k]);
  }
  if (a.json) {
    std::cout << analysis_3d_to_json(r, o).dump(2) << "\n";
    return 0;
  }
  for (size_t k = 0; k < r.formants.formants.size(); ++k) {
    const auto& f = r.formants.formants[k];
    std::printf("F%zu = %8.1f Hz  B%zu = %6.1f Hz   complex eigenvalue: %8.1f Hz, B = %6.1f Hz (lossless %8.1f Hz)\n",
                k + 1, f.frequency, k + 1, f.bandwidth, f.complex_frequency, f.complex_bandwidth, f.modal_frequency);
  }
  std::printf("wrote %s/{transfer_function_3d.csv, formants_3d.json%s%s%s%s}\n", a.out.c_str(),
              o.plot ? ", spectrum_3d.png" : "", o.fields ? ", pressure_F*.vtu" : "",
              o.fields && o.plot ? ", pressure_F*.png" : "", r.vowel.samples.empty() ? "" : ", vowel_3d.wav");
  return 0;
}

}  // namespace

void register_acoustics3d(CLI::App& app, Action& action) {
  auto args = std::make_shared<Acoustics3dArgs>();
  auto* cmd = app.add_subcommand(
      "acoustics3d",
      "3D Helmholtz acoustics of a tetrahedral cavity mesh (.msh with physical groups inlet and outlet; every "
      "other group is wall): H(f) = U_out/U_in, formants and bandwidths, lossless modes, pressure fields (VTU).\n"
      "Example: vtrecon acoustics3d results/default/cavity.msh -o results/default/acoustics3d");
  cmd->add_option("input", args->input, "Gmsh MSH 2.2 or 4.1 (ASCII) tetrahedral mesh, mm")->required();
  cmd->add_option("-o,--out", args->out, "Output directory")->required();
  cmd->add_option("--compare-1d", args->compare_1d,
                  "Area function (CSV or reconstruction result directory): also run the 1D model under matching "
                  "conditions, write comparison_1d_3d.{json,png}");
  cmd->add_option("--order", args->order, "Element order: 1 (linear) or 2 (quadratic, 10-node)")
      ->capture_default_str();
  cmd->add_option("--outlet", args->outlet, "Lip condition: zero (p = 0), baffle (piston in an infinite baffle), "
                                            "rigid (closed), radiation (a meshed half-ball beyond an infinite "
                                            "baffle, or a whole ball with --baffle none; absorbing boundary on its "
                                            "outer sphere)")
      ->capture_default_str();
  cmd->add_option("--radius", args->radius_mm,
                  "--outlet radiation: hemisphere radius, mm (0: 4 x the outlet's equivalent radius)")
      ->capture_default_str();
  cmd->add_option("--baffle", args->baffle,
                  "--outlet radiation: infinite (a half-ball beyond an infinite rigid baffle: flanged lips) or none "
                  "(free field: a whole ball, around the outside of a thin pipe continuing the lips: unflanged)")
      ->capture_default_str();
  cmd->add_option("--abc", args->abc, "--outlet radiation: Bayliss-Turkel order on the outer sphere, 1 or 2")
      ->capture_default_str();
  cmd->add_option("--wall", args->wall, "Walls: impedance (the 1D model's 24 kg/m^2, 5e4 Pa s/m, 1e6 Pa/m) or rigid")
      ->capture_default_str();
  cmd->add_option("--solver", args->solver, "Sparse direct solver: umfpack or sparse_lu")->capture_default_str();
  cmd->add_option("--fmin", args->f_min, "First frequency, Hz")->capture_default_str();
  cmd->add_option("--fmax", args->f_max, "Last frequency, Hz")->capture_default_str();
  cmd->add_option("--df", args->df, "Frequency step, Hz")->capture_default_str();
  cmd->add_option("--max-frequencies", args->max_frequencies,
                  "Budget: a sweep of more frequencies is refused before the first solve (exit 2)")
      ->capture_default_str();
  cmd->add_option("--formants", args->count, "Number of formants")->capture_default_str();
  cmd->add_option("--modes", args->modes, "Lossless modes to report (0: none)")->capture_default_str();
  cmd->add_option("--threads", args->threads, "TBB threads for the sweep (0: all cores)")->capture_default_str();
  cmd->add_flag("--no-complex", args->no_complex, "Formants from |H| peaks only (no complex eigenvalues)");
  cmd->add_flag("--no-fields", args->no_fields, "Do not write pressure_F*.vtu");
  cmd->add_flag("--no-png", args->no_png, "Do not plot spectrum_3d.png and pressure_F*.png");
  cmd->add_flag("--no-wav", args->no_wav, "Do not synthesize vowel_3d.wav");
  cmd->add_option("--f0", args->f0, "vowel_3d.wav: glottal pulse rate, Hz")->capture_default_str();
  cmd->add_option("--duration", args->duration, "vowel_3d.wav: duration, s")->capture_default_str();
  cmd->add_flag("--json", args->json, "Print formants_3d.json on stdout");
  cmd->footer("Example:\n  vtrecon reconstruct meshes/phantom_default/scene.json --out /tmp/rec --volume\n  vtrecon acoustics3d /tmp/rec/cavity.msh --out /tmp/rec/acoustics3d\n  vtrecon acoustics3d /tmp/rec/cavity.msh --out /tmp/rec/rad3d --outlet radiation --order 1 --fmax 5000\n  vtrecon acoustics3d /tmp/rec/cavity.msh --out /tmp/rec/free3d --outlet radiation --baffle none --order 1 --fmax 5000");
  cmd->callback([args, &action] { action = [args] { return run_acoustics3d(*args); }; });
}

}  // namespace vtrecon::tool
