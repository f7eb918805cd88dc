#pragma once
// The 3D acoustic analysis of one cavity mesh, as `vtrecon acoustics3d` runs it: acoustic mesh -> Helmholtz system
// -> sweep H(f) on a uniform grid (TBB threads) -> formants from |H| peaks (pole fit) and from complex
// eigenvalues -> lossless modes (Spectra) -> pressure fields at the formants. Outputs (write_analysis_3d_outputs):
//   transfer_function_3d.csv  frequency_Hz, |U_out/U_in| dB and phase, |P_out/U_in| dB (Pa s/m^3), |P_rad/U_in| dB,
//                             |Z_in| dB (Pa s/m^3)
//   formants_3d.json          formants, bandwidths (both paths), modes, mesh and solver diagnostics, options
//   spectrum_3d.png           |U_out/U_in| with the formants marked
//   pressure_F<k>.vtu         |p|, Re p, Im p, dB at F<k> (per unit glottal volume velocity), points in mm
//   vowel_3d.wav              the synthesized vowel: glottal pulses through the 3D P_rad/U_in (synthesize_vowel_3d)
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <vtrecon/acoustics/build_radiation_domain.hpp>
#include <vtrecon/acoustics/helmholtz_formants.hpp>
#include <vtrecon/acoustics/helmholtz_modes.hpp>
#include <vtrecon/acoustics/helmholtz_solver.hpp>
#include <vtrecon/acoustics/synthesize_vowel_3d.hpp>
#include <vtrecon/mesh/tet_mesh.hpp>

namespace vtrecon::acoustics {

struct Analysis3dOptions {
  AcousticMeshOptions mesh;         // order 2 by default
  Helmholtz3dOptions solver;        // zero outlet, impedance walls, 1D constants
  RadiationDomainOptions radiation; // outlet radiation only: the half-ball (R = 4 outlet radii)
  Formant3dOptions formants;        // F1-F5, both paths
  double f_min = 20.0;              // Hz, first sweep frequency
  double f_max = 10000.0;           // Hz, the range
  double df = 20.0;                 // Hz: 500 frequencies to 10 kHz
  // Budget of the sweep: a grid of more frequencies than this is refused before any solve (InputError naming it).
  // 5000: ten times the default sweep; at the measured 0.33 s per solve of a 3.6k-node cylinder (docs/acoustics3d.md)
  // that is already ~30 min on one core, and a grid step typed in kHz instead of Hz asks for 1000 times more.
  int max_frequencies = 5000;
  int modes = 20;                   // lossless modes to report (0: none)
  bool fields = true;               // pressure_F<k>.vtu
  bool plot = true;                 // spectrum_3d.png
  bool vowel = true;                // vowel_3d.wav (a lossless run still synthesises: the grid-sampled H is finite)
  Vowel3dOptions vowel_options;     // 44.1 kHz, 1 s, f0 100 Hz, as the 1D path
  double nodes_per_wavelength = 6;  // resolution warning threshold
};

struct Analysis3dResult {
  HelmholtzSystem system;
  Sweep3d sweep;
  Formant3dResult formants;
  ModalResult modes;
  std::vector<Eigen::VectorXcd> fields;  // pressure at each formant
  MeshResolution resolution;
  RadiationDomain radiation;             // outlet radiation: the half-ball's figures (its mesh left empty)
  SynthesisResult vowel;                 // empty unless options.vowel
  std::vector<std::string> warnings;     // one line each (resolution, missing formants)
  double seconds_assembly = 0, seconds_formants = 0;
};

Analysis3dResult analyse_cavity_3d(const TetMesh& mesh, const Analysis3dOptions& options = {});
nlohmann::json analysis_3d_to_json(const Analysis3dResult& result, const Analysis3dOptions& options);
void write_analysis_3d_outputs(const Analysis3dResult& result, const Analysis3dOptions& options,
                               const std::filesystem::path& out_dir);

}  // namespace vtrecon::acoustics
