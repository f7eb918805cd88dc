#include <vtrecon/acoustics/synthesize_vowel.hpp>

#include <fftw3.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon::acoustics {
namespace {

constexpr double kPi = std::numbers::pi;

int next_pow2(long n) {
  int p = 1;
  while (p < n) p <<= 1;
  return p;
}

// RAII for fftw buffers and plans (fftw's planner is not thread-safe, but plans are local to one call).
struct FftBuffers {
  int n;
  double* real;
  fftw_complex* spec;
  explicit FftBuffers(int n_) : n(n_) {
    real = fftw_alloc_real(n);
    spec = fftw_alloc_complex(n / 2 + 1);
    if (!real || !spec) throw RunError("synthesis: cannot allocate FFT buffers of " + std::to_string(n));
  }
  ~FftBuffers() {
    fftw_free(real);
    fftw_free(spec);
  }
  void forward() {
    fftw_plan p = fftw_plan_dft_r2c_1d(n, real, spec, FFTW_ESTIMATE);
    fftw_execute(p);
    fftw_destroy_plan(p);
  }
  void inverse() {
    fftw_plan p = fftw_plan_dft_c2r_1d(n, spec, real, FFTW_ESTIMATE);
    fftw_execute(p);
    fftw_destroy_plan(p);
    for (int i = 0; i < n; ++i) real[i] /= n;
  }
};

void validate_synthesis(const SynthesisOptions& o) {
  if (o.sample_rate < 8000 || o.sample_rate > 384000)
    throw InputError("synthesis: sample_rate = " + std::to_string(o.sample_rate) + " Hz; expected 8000..384000");
  if (!std::isfinite(o.duration) || o.duration <= 0.0 || o.duration > 60.0)
    throw InputError("synthesis: duration = " + std::to_string(o.duration) + " s; expected 0 < duration <= 60");
  const int nir = o.impulse_response_samples;
  if (nir < 256 || nir > (1 << 22) || (nir & (nir - 1)) != 0)
    throw InputError("synthesis: impulse_response_samples = " + std::to_string(nir) +
                     "; expected a power of two in 256..4194304");
  const auto& g = o.glottis;
  if (!std::isfinite(g.f0) || g.f0 <= 0.0 || g.f0 > o.sample_rate / 4.0)
    throw InputError("synthesis: f0 = " + std::to_string(g.f0) + " Hz; expected 0 < f0 <= sample_rate/4");
  if (!(g.open_quotient > 0.0 && g.open_quotient <= 1.0))
    throw InputError("synthesis: open_quotient = " + std::to_string(g.open_quotient) + "; expected 0 < OQ <= 1");
  if (!(g.speed_quotient > 0.0 && std::isfinite(g.speed_quotient)))
    throw InputError("synthesis: speed_quotient = " + std::to_string(g.speed_quotient) + "; expected > 0");
  if (!(g.amplitude > 0.0 && std::isfinite(g.amplitude)))
    throw InputError("synthesis: amplitude = " + std::to_string(g.amplitude) + " m^3/s; expected > 0");
  if (!(g.jitter >= 0.0 && g.jitter < 0.5))
    throw InputError("synthesis: jitter = " + std::to_string(g.jitter) + "; expected 0 <= jitter < 0.5");
  if (!(o.peak > 0.0 && o.peak <= 1.0))
    throw InputError("synthesis: peak = " + std::to_string(o.peak) + "; expected 0 < peak <= 1");
  if (!(o.fade >= 0.0 && o.fade < o.duration / 2.0))
    throw InputError("synthesis: fade = " + std::to_string(o.fade) + " s; expected 0 <= fade < duration/2");
}

}  // namespace

std::vector<double> rosenberg_pulse_train(const GlottalPulseOptions& o, int sample_rate, double duration,
                                          int* pulses) {
  const long n = std::lround(duration * sample_rate);
  std::vector<double> g(static_cast<size_t>(n), 0.0);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double fs = sample_rate;
  double t0 = 0.0;
  int count = 0;
  while (t0 * fs < n) {
    double T = 1.0 / o.f0;
    if (o.jitter > 0.0) T *= std::clamp(1.0 + o.jitter * normal(rng), 0.5, 1.5);
    const double open = o.open_quotient * T;
    const double tp = open * o.speed_quotient / (1.0 + o.speed_quotient), tn = open - tp;
    const long i0 = static_cast<long>(std::ceil(t0 * fs));
    const long i1 = std::min(n, static_cast<long>(std::ceil((t0 + open) * fs)));
    for (long i = i0; i < i1; ++i) {
      const double t = i / fs - t0;
      g[i] = t <= tp ? 0.5 * o.amplitude * (1.0 - std::cos(kPi * t / tp))
                     : o.amplitude * std::cos(kPi * (t - tp) / (2.0 * tn));
    }
    t0 += T;
    ++count;
  }
  if (pulses) *pulses = count;
  return g;
}

SynthesisResult synthesize_vowel(const AreaFunction& af, const TubeModelOptions& model, const SynthesisOptions& o) {
  validate(af);
  validate(model);
  return synthesize_from_response([&](double f) { return evaluate_tract(af, model, f).p_radiated; }, o);
}

SynthesisResult synthesize_from_response(const std::function<cplx(double)>& p_radiated, const SynthesisOptions& o) {
  validate_synthesis(o);
  const int nir = o.impulse_response_samples;
  const auto& g = o.glottis;
  SynthesisResult res;
  res.sample_rate = o.sample_rate;
  res.glottal_flow = rosenberg_pulse_train(g, o.sample_rate, o.duration, &res.pulses);

  // Impulse response of P_radiated/U_glottis: sample the model on the FFT grid, inverse FFT, taper the tail.
  std::vector<double> h(nir);
  {
    FftBuffers fb(nir);
    const double df = static_cast<double>(o.sample_rate) / nir;
    for (int k = 0; k <= nir / 2; ++k) {
      const cplx v = k == 0 ? cplx(0.0) : p_radiated(k * df);
      fb.spec[k][0] = v.real();
      fb.spec[k][1] = k == nir / 2 ? 0.0 : v.imag();
    }
    fb.inverse();
    const int taper = nir / 8;
    for (int i = 0; i < nir; ++i) {
      double w = 1.0;
      if (i >= nir - taper) w = 0.5 * (1.0 + std::cos(kPi * (i - (nir - taper)) / taper));
      h[i] = fb.real[i] * o.sample_rate * w;  // discrete convolution with a flow in m^3/s needs the 1/dt of a delta
    }
  }

  // FFT convolution of the flow with the impulse response.
  const long ns = static_cast<long>(res.glottal_flow.size());
  const int nfft = next_pow2(ns + nir);
  std::vector<double> p(ns);
  {
    FftBuffers a(nfft), b(nfft);
    std::fill(a.real, a.real + nfft, 0.0);
    std::fill(b.real, b.real + nfft, 0.0);
    std::copy(res.glottal_flow.begin(), res.glottal_flow.end(), a.real);
    std::copy(h.begin(), h.end(), b.real);
    a.forward();
    b.forward();
    for (int k = 0; k <= nfft / 2; ++k) {
      const cplx x(a.spec[k][0], a.spec[k][1]), y(b.spec[k][0], b.spec[k][1]);
      const cplx z = x * y / static_cast<double>(o.sample_rate);
      a.spec[k][0] = z.real();
      a.spec[k][1] = z.imag();
    }
    a.inverse();
    std::copy(a.real, a.real + ns, p.begin());
  }

  const long nfade = std::lround(o.fade * o.sample_rate);
  for (long i = 0; i < nfade && i < ns; ++i) {
    const double w = 0.5 * (1.0 - std::cos(kPi * i / nfade));
    p[i] *= w;
    p[ns - 1 - i] *= w;
  }
  double pk = 0.0;
  for (double v : p) pk = std::max(pk, std::abs(v));
  if (!(pk > 0.0) || !std::isfinite(pk))
    throw RunError("synthesis: the radiated pressure is " + std::string(std::isfinite(pk) ? "silent" : "not finite") +
                   " (a lossless tract rings forever; synthesise with losses)");
  res.scale = pk / o.peak;
  res.samples.resize(ns);
  for (long i = 0; i < ns; ++i) res.samples[i] = static_cast<float>(p[i] / res.scale);
  return res;
}

void write_wav(const std::vector<float>& samples, int sample_rate, const std::filesystem::path& file) {
  write_file_atomic_at(file, [&](const std::filesystem::path& tmp) {
    SF_INFO info{};
    info.samplerate = sample_rate;
    info.channels = 1;
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    SNDFILE* sf = sf_open(tmp.c_str(), SFM_WRITE, &info);
    if (!sf) throw RunError(file.string() + ": cannot write WAV: " + sf_strerror(nullptr));
    const sf_count_t n = static_cast<sf_count_t>(samples.size());
    const sf_count_t written = sf_writef_float(sf, samples.data(), n);
    const int rc = sf_close(sf);
    if (written != n || rc != 0)
      throw RunError(file.string() + ": writing the WAV failed after " + std::to_string(written) + " of " +
                     std::to_string(n) + " samples");
  });
}

}  // namespace vtrecon::acoustics
