#pragma once
// Frequency-domain transmission-line (chain-matrix) model of an area function, SI units.
//
// Each segment is a line with series impedance Z' and shunt admittance Y' per unit length:
//  * standard loss model (Flanagan 1972, ch. 3; the set used by the VocalTractLab backend):
//      Z' = j w rho/A + R'_visc,              R'_visc = (S/A^2) sqrt(w rho mu / 2)
//      Y' = j w A/(rho c^2) + G'_heat + Y'_w, G'_heat = S (eta-1)/(rho c^2) sqrt(lambda w / (2 c_p rho))
//      Y'_w = S / (r_w + j w m_w + k_w/(j w))   (yielding wall; m_w, r_w, k_w per unit wall area)
//  * Sondhi & Schroeter (1987), as in Brad Story's VokalTraktM.m:
//      Z' = (rho/A)(r + j w),  Y' = (A/(rho c^2))(beta + j w),
//      beta = j w w_t^2 / ((r + j w) j w + w_w^2) + sqrt(j w q)
//    i.e. gamma = (1/c) sqrt((r+jw)(beta+jw)) and Z0 = (rho c/A) sqrt((r+jw)/(beta+jw)).
// S is the segment's perimeter (stored, or that of a circle of the same area). Every loss can be switched off.
// A segment is either an exact line section (cosh/sinh: "distributed") or a lumped T-section (Z/2, Y, Z/2).
// Chain: [P_glottis; U_glottis] = K_1 K_2 ... K_N [P_lips; U_lips], P_lips = Z_rad U_lips.
#include <complex>
#include <string>
#include <vector>

#include <vtrecon/acoustics/area_function.hpp>

namespace vtrecon::acoustics {

using cplx = std::complex<double>;

enum class LossModel { standard, sondhi_schroeter };
enum class SectionModel { distributed, lumped_t };
// Lip radiation: parallel R-L piston (Flanagan: R = 128 rho c/(9 pi^2 A), L = 8 rho/(3 pi sqrt(pi A))),
// its inertance L alone, the exact piston in an infinite baffle (Bessel J1, Struve H1), or p = 0 at the lips.
enum class Radiation { parallel_rl, inertance, piston_baffle, open_end };
// closed: the glottis is an ideal flow source (infinite source impedance: the tract is closed at the glottis);
// flow_source: a flow source with the glottal impedance R_g + j w L_g in parallel (Norton source).
enum class Glottis { closed, flow_source };

std::string to_string(LossModel);
std::string to_string(SectionModel);
std::string to_string(Radiation);
std::string to_string(Glottis);
// Parse the names above; throw InputError naming `what` and the accepted names.
LossModel parse_loss_model(const std::string& s, const std::string& what = "loss model");
SectionModel parse_section_model(const std::string& s, const std::string& what = "section model");
Radiation parse_radiation(const std::string& s, const std::string& what = "radiation");
Glottis parse_glottis(const std::string& s, const std::string& what = "glottis");

struct AirConstants {
  double rho = 1.14;        // kg/m^3, density of (warm, moist) air (Flanagan 1972)
  double c = 350.0;         // m/s, speed of sound (Flanagan 1972)
  double mu = 1.86e-5;      // Pa s, viscosity (Flanagan: 1.86e-4 dyn s/cm^2)
  double lambda = 0.02303;  // W/(m K), heat conduction coefficient (Flanagan: 0.055e-3 cal/(cm s degC))
  double c_p = 1004.8;      // J/(kg K), specific heat at constant pressure (Flanagan: 0.24 cal/(g degC))
  double eta = 1.4;         // adiabatic constant (ratio of specific heats)
};

struct WallConstants {      // per unit wall area (VocalTractLab defaults)
  double mass = 24.0;       // kg/m^2
  double resistance = 5e4;  // Pa s/m
  double stiffness = 1e6;   // Pa/m
};

struct SondhiSchroeterConstants {  // Sondhi & Schroeter (1987); Story's VokalTraktM.m
  double r = 408.0;         // 1/s, viscous resistance term
  double f_w = 15.0;        // Hz, mechanical resonance of the wall (w_w = 2 pi f_w)
  double f_t = 200.0;       // Hz, lowest resonance of the closed tract (w_t = 2 pi f_t)
  double q = 4.0;           // 1/s (as used: sqrt(j w q)), heat conduction term
};

struct GlottalImpedance {   // for Glottis::flow_source; mean glottal area 5 mm^2, depth 3 mm, Ps 800 Pa, U 250 cm^3/s
  double resistance = 6.4e6;  // Pa s/m^3 (2 Ps / U, the small-signal resistance of the orifice)
  double inertance = 684.0;   // kg/m^4 (rho d / A_g)
};

struct TubeModelOptions {
  LossModel loss = LossModel::standard;
  SectionModel sections = SectionModel::distributed;
  bool viscous = true;          // standard: R'_visc;  Sondhi-Schroeter: r
  bool heat_conduction = true;  // standard: G'_heat;  Sondhi-Schroeter: sqrt(j w q)
  bool yielding_walls = true;   // standard: Y'_w;     Sondhi-Schroeter: the w_t^2 term of beta
  Radiation radiation = Radiation::parallel_rl;
  Glottis glottis = Glottis::closed;
  double radiation_distance = 1.0;  // m, microphone distance for the radiated pressure (simple source, 4 pi r)
  AirConstants air;
  WallConstants wall;
  SondhiSchroeterConstants sondhi;
  GlottalImpedance glottal;

  // All losses off, closed glottis, the given radiation.
  static TubeModelOptions lossless(Radiation radiation = Radiation::open_end);
  // Story's VokalTraktM.m: Sondhi-Schroeter losses, R||L radiation, rho = 1.14 kg/m^3, c = 350 m/s.
  static TubeModelOptions sondhi_schroeter();
};

// Response of the tract to a glottal volume velocity at one frequency.
struct TractResponse {
  cplx u_lips;      // U_lips / U_glottis
  cplx p_lips;      // P_lips / U_glottis, Pa s/m^3
  cplx p_radiated;  // P_radiated(r) / U_glottis, Pa s/m^3, with P_rad = j w rho U_lips / (4 pi r)
  cplx z_in;        // input impedance at the glottis looking into the tract, Pa s/m^3
  cplx z_rad;       // radiation impedance at the lips, Pa s/m^3
};

// Evaluates the model at f (Hz, > 0; frequencies below 1e-3 Hz are evaluated at 1e-3 Hz). The area function must
// be valid (validate()); the options are checked (InputError for non-positive constants).
TractResponse evaluate_tract(const AreaFunction& af, const TubeModelOptions& options, double f);

// The radiation impedance alone (Pa s/m^3) for a mouth opening of area A (m^2).
cplx radiation_impedance(const TubeModelOptions& options, double area, double f);

struct TransferFunction {
  std::vector<double> frequency;  // Hz
  std::vector<TractResponse> response;
};

// The model on the grid f = f_min, f_min + df, ..., <= f_max.
TransferFunction compute_transfer_function(const AreaFunction& af, const TubeModelOptions& options,
                                           double f_max = 6000.0, double df = 10.0, double f_min = 10.0);

// Throws InputError when a constant is not finite or not positive where it must be.
void validate(const TubeModelOptions& options);

}  // namespace vtrecon::acoustics
