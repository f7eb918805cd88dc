#pragma once
// The sound of a moving tract: a time-domain transmission-line analog (Maeda 1982's "reflection-type line analog",
// solved on a staggered grid) of a time-varying area function, driven by a Rosenberg glottal flow.
//
// Why not Kelly-Lochbaum: a KL tube needs sections of exactly c/(2 fs) and a fixed tract length, while a moving
// tract changes length (and /i/ and /a/ differ by several mm). The line analog takes any section length, varies it
// smoothly, and carries the same losses as the frequency-domain model (tube_model.hpp): viscous resistance, yielding
// walls (mass-spring-damper per unit wall area), the parallel R-L lip radiation and an ideal flow source at the glottis.
//
// Grid: N equal sections (every frame's area function resampled to N), volume velocity u_j on the N+1 section
// borders, pressure p_k in the sections. Per internal step dt (fs * oversample, chosen so that c dt / dx <= max_cfl):
//   M_j du_j/dt = p_{j-1} - p_j - R_j u_j            (inertance M = rho dx / A, resistance from R'_visc)
//   C_k dp_k/dt = u_k - u_{k+1} - dV_k/dt - S_k dx w_k (compliance C = A dx / (rho c^2), wall velocity w)
//   m dw_k/dt = p_k - r w_k - k y_k                   (yielding wall per unit area)
// u_0 = the glottal flow; the lips see R_rad || L_rad, solved implicitly with the last border's flow. Areas and
// lengths are interpolated linearly in time between frames at every internal step (audio rate or faster), never
// held per frame. The radiated pressure rho/(4 pi r) du_N/dt is low-pass filtered and decimated to fs.
#include <span>
#include <vector>

#include <vtrecon/acoustics/synthesize_vowel.hpp>
#include <vtrecon/acoustics/tube_model.hpp>

namespace vtrecon::acoustics {

struct UtteranceFrame {
  double time_s = 0;     // strictly increasing over the frames
  AreaFunction area_function;
};

struct UtteranceOptions {
  int sample_rate = 44100;       // Hz, of the output
  // Sections of the line; 0: the largest segment count among the frames (their own resolution). Fewer than 8 is an
  // InputError (too coarse for F3).
  int sections = 0;
  // Stability needs c dt / dx <= 1 on the staggered grid; 0.5 keeps the numerical dispersion below 0.1 % at 5 kHz.
  // The internal rate is the smallest integer multiple of sample_rate meeting it for the shortest section.
  double max_cfl = 0.5;
  // The first and last frames are held this long before and after the movement, so that the onset and the end of
  // the utterance are steady vowels (formant analysis needs ~2 analysis windows of 25 ms).
  double hold_start_s = 0.15, hold_end_s = 0.15;
  // R'_visc = (S/A^2) sqrt(w rho mu / 2) depends on frequency; the time-domain line uses its value at this
  // frequency (near F1-F2, where it matters for the bandwidths).
  double viscous_reference_hz = 500.0;
  bool viscous = true, yielding_walls = true;
  AirConstants air;
  WallConstants wall;
  GlottalPulseOptions glottis;   // Rosenberg pulses, f0 = 100 Hz by default
  double radiation_distance = 1.0;  // m
  double fade = 0.01;            // s, raised-cosine fade in and out
  double peak = 0.9;             // output scaled to this peak
};

struct UtteranceResult {
  std::vector<float> samples;    // at sample_rate, normalised to `peak`
  double scale = 0;              // Pa per output unit
  int sample_rate = 0;
  int internal_rate = 0;         // Hz of the line's time step
  int sections = 0;
  double max_cfl = 0;            // the largest c dt / dx met
  double duration_s = 0;
  double movement_begin_s = 0;   // time in the WAV of the first frame (= hold_start_s)
};

// InputError for fewer than one frame, times not increasing, invalid area functions or options.
UtteranceResult synthesize_utterance(std::span<const UtteranceFrame> frames, const UtteranceOptions& options = {});

}  // namespace vtrecon::acoustics
