#include <vtrecon/acoustics/synthesize_vowel_3d.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {

SampledRadiatedResponse::SampledRadiatedResponse(const Sweep3d& sweep, double taper_fraction) {
  if (sweep.response.size() < 2)
    throw InputError("vowel_3d: the sweep has " + std::to_string(sweep.response.size()) +
                     " frequencies; expected at least 2");
  if (!(taper_fraction >= 0.0 && taper_fraction < 1.0))
    throw InputError("vowel_3d: taper_fraction = " + std::to_string(taper_fraction) + "; expected 0 <= t < 1");
  double previous = 0.0;
  for (const auto& r : sweep.response) {
    const double a = std::arg(r.p_radiated);
    double ph = a;
    if (!phase_.empty()) {  // unwrap: the step to the previous sample is taken in (-pi, pi]
      double d = a - previous;
      d -= 2 * std::numbers::pi * std::round(d / (2 * std::numbers::pi));
      ph = phase_.back() + d;
    }
    previous = a;
    f_.push_back(r.frequency);
    log_mag_.push_back(std::log(std::max(std::abs(r.p_radiated), 1e-300)));
    phase_.push_back(ph);
  }
  taper_begin_ = f_.back() * (1.0 - taper_fraction);
}

cplx SampledRadiatedResponse::operator()(double f) const {
  if (!(f > 0.0) || f > f_.back()) return 0.0;
  if (f <= f_.front()) return std::polar(std::exp(log_mag_.front()) * f / f_.front(), phase_.front());
  const size_t i = static_cast<size_t>(std::upper_bound(f_.begin(), f_.end(), f) - f_.begin()) - 1;
  const size_t j = std::min(i + 1, f_.size() - 1);
  const double t = j == i ? 0.0 : (f - f_[i]) / (f_[j] - f_[i]);
  const double lm = log_mag_[i] + t * (log_mag_[j] - log_mag_[i]);
  const double ph = phase_[i] + t * (phase_[j] - phase_[i]);
  double w = 1.0;
  if (f > taper_begin_ && f_.back() > taper_begin_)
    w = 0.5 * (1.0 + std::cos(std::numbers::pi * (f - taper_begin_) / (f_.back() - taper_begin_)));
  return std::polar(w * std::exp(lm), ph);
}

SynthesisResult synthesize_vowel_3d(const Sweep3d& sweep, const Vowel3dOptions& o) {
  const SampledRadiatedResponse h(sweep, o.taper_fraction);
  return synthesize_from_response([&](double f) { return h(f); }, o.synthesis);
}

}  // namespace vtrecon::acoustics
