#pragma once
// Vowel synthesis: a Rosenberg (1971) glottal flow pulse train filtered by the tract's radiated-pressure response
// P_radiated/U_glottis (tube_model.hpp), computed as an impulse response by an inverse real FFT (fftw3) of the
// model sampled on the FFT grid, and applied by FFT convolution.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include <vtrecon/acoustics/tube_model.hpp>

namespace vtrecon::acoustics {

struct GlottalPulseOptions {
  double f0 = 100.0;             // Hz
  double open_quotient = 0.6;    // open phase / period
  double speed_quotient = 2.5;   // opening time / closing time
  double amplitude = 3e-4;       // m^3/s, peak glottal flow
  double jitter = 0.0;           // relative standard deviation of the period (0 = off)
  std::uint64_t seed = 1;        // for jitter; fixed, so a run is reproducible
};

struct SynthesisOptions {
  int sample_rate = 44100;       // Hz
  double duration = 1.0;         // s
  int impulse_response_samples = 16384;  // power of two; long enough for the tract's ringing to die out
  double fade = 0.01;            // s, raised-cosine fade in/out, against clicks
  double peak = 0.9;             // the output is scaled to this peak (full scale = 1)
  GlottalPulseOptions glottis;
};

struct SynthesisResult {
  std::vector<float> samples;    // normalised to SynthesisOptions::peak
  std::vector<double> glottal_flow;  // m^3/s, the source
  double scale = 0.0;            // Pa per output unit: pressure = samples * scale
  int sample_rate = 0;
  int pulses = 0;
};

// Rosenberg type-C flow pulses at f0: 0.5 A (1 - cos(pi t/Tp)) while opening, A cos(pi (t-Tp)/(2 Tn)) while closing.
std::vector<double> rosenberg_pulse_train(const GlottalPulseOptions& options, int sample_rate, double duration,
                                          int* pulses = nullptr);

// Throws InputError for invalid options (non-positive rate, f0 outside (0, sample_rate/4), quotients out of range).
SynthesisResult synthesize_vowel(const AreaFunction& af, const TubeModelOptions& model,
                                 const SynthesisOptions& options = {});

// The same synthesis from any radiated-pressure response P_radiated/U_glottis (Pa s/m^3) given as a function of
// frequency (Hz, called on the impulse response's FFT grid, 0 < f <= sample_rate/2), e.g. the 3D solver's sampled
// H(f) (synthesize_vowel_3d.hpp). Same option checks and errors as synthesize_vowel.
SynthesisResult synthesize_from_response(const std::function<cplx(double)>& p_radiated,
                                         const SynthesisOptions& options = {});

// 16-bit PCM mono WAV through libsndfile, written to a temporary name then renamed. RunError when writing fails.
void write_wav(const std::vector<float>& samples, int sample_rate, const std::filesystem::path& file);

}  // namespace vtrecon::acoustics
