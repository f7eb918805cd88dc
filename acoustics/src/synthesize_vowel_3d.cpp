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
  for (const auto& r : sweep.response) {
    f_.push_back(r.frequency);
    // f / P_rad: P_rad = j w rho U_out / (4 pi r) is f times a constant times H = U_out/U_in, so this is a
    // constant over H, linear in f near an isolated pole of H. A silent sample (never seen) would be infinite.
    g_.push_back(std::abs(r.p_radiated) > 0 ? r.frequency / r.p_radiated : cplx(1e300));
  }
  taper_begin_ = f_.back() * (1.0 - taper_fraction);
}

cplx SampledRadiatedResponse::operator()(double f) const {
  if (!(f > 0.0) || f > f_.back()) return 0.0;
  if (f <= f_.front()) return f / g_.front();  // H(f) ~ H(f_min) below the sweep: P_rad falls linearly to 0 at DC
  const size_t i = static_cast<size_t>(std::upper_bound(f_.begin(), f_.end(), f) - f_.begin()) - 1;
  const size_t j = std::min(i + 1, f_.size() - 1);
  const double t = j == i ? 0.0 : (f - f_[i]) / (f_[j] - f_[i]);
  const cplx g = g_[i] + t * (g_[j] - g_[i]);
  double w = 1.0;
  if (f > taper_begin_ && f_.back() > taper_begin_)
    w = 0.5 * (1.0 + std::cos(std::numbers::pi * (f - taper_begin_) / (f_.back() - taper_begin_)));
  return w * f / g;
}

SynthesisResult synthesize_vowel_3d(const Sweep3d& sweep, const Vowel3dOptions& o) {
  const SampledRadiatedResponse h(sweep, o.taper_fraction);
  return synthesize_from_response([&](double f) { return h(f); }, o.synthesis);
}

}  // namespace vtrecon::acoustics
