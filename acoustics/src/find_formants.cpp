#include <vtrecon/acoustics/find_formants.hpp>

#include <cmath>

#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {

std::string to_string(FormantQuantity q) {
  switch (q) {
    case FormantQuantity::u_lips: return "u_lips";
    case FormantQuantity::p_lips: return "p_lips";
    case FormantQuantity::p_radiated: return "p_radiated";
  }
  return "?";
}

FormantQuantity parse_formant_quantity(const std::string& s, const std::string& what) {
  for (auto q : {FormantQuantity::u_lips, FormantQuantity::p_lips, FormantQuantity::p_radiated})
    if (s == to_string(q)) return q;
  throw InputError(what + ": '" + s + "'; expected u_lips, p_lips or p_radiated");
}

cplx select(const TractResponse& r, FormantQuantity q) {
  switch (q) {
    case FormantQuantity::u_lips: return r.u_lips;
    case FormantQuantity::p_lips: return r.p_lips;
    case FormantQuantity::p_radiated: return r.p_radiated;
  }
  return r.u_lips;
}

FormantResult find_formants(const AreaFunction& af, const TubeModelOptions& model, const FormantOptions& opt) {
  validate(af);
  validate(model);
  if (opt.count < 1 || opt.count > 50)
    throw InputError("formant search: count = " + std::to_string(opt.count) + "; expected 1..50");
  if (!std::isfinite(opt.df) || opt.df <= 0.0)
    throw InputError("formant search: df = " + std::to_string(opt.df) + " Hz; expected > 0");
  if (!std::isfinite(opt.tolerance) || opt.tolerance <= 0.0 || opt.tolerance > opt.df)
    throw InputError("formant search: tolerance = " + std::to_string(opt.tolerance) + " Hz; expected 0 < tol <= df");
  if (opt.quantity == FormantQuantity::p_lips && model.radiation == Radiation::open_end)
    throw InputError("formant search: p_lips is identically 0 with open_end radiation; use u_lips");

  FormantResult res;
  // |H| in dB, evaluated by the model; a lossless tube at a pole gives a huge but finite value.
  auto mag = [&](double f) {
    ++res.model_evaluations;
    const double m = std::abs(select(evaluate_tract(af, model, f), opt.quantity));
    return std::isfinite(m) ? m : 1e300;
  };
  const TransferFunction tf = compute_transfer_function(af, model, opt.f_max, opt.df, opt.f_min);
  res.model_evaluations += static_cast<int>(tf.frequency.size());
  std::vector<double> m(tf.frequency.size());
  for (size_t i = 0; i < m.size(); ++i) {
    const double v = std::abs(select(tf.response[i], opt.quantity));
    m[i] = std::isfinite(v) ? v : 1e300;
  }
  auto db = [](double v) { return 20.0 * std::log10(std::max(v, 1e-300)); };

  for (size_t i = 1; i + 1 < m.size(); ++i) {
    if (!(m[i] > m[i - 1] && m[i] >= m[i + 1])) continue;
    ++res.peaks_found;
    if (static_cast<int>(res.formants.size()) >= opt.count) continue;
    Formant fm;
    const double y0 = db(m[i - 1]), y1 = db(m[i]), y2 = db(m[i + 1]);
    const double denom = y0 - 2.0 * y1 + y2;
    const double delta = denom < 0.0 ? 0.5 * (y0 - y2) / denom : 0.0;
    fm.grid_estimate = tf.frequency[i] + delta * opt.df;
    double fpk = fm.grid_estimate, mpk = 0.0;
    if (opt.refine) {
      // Golden-section maximisation of the model's |H| in the bracket of the grid maximum.
      const double g = (std::sqrt(5.0) - 1.0) / 2.0;
      double a = tf.frequency[i - 1], b = tf.frequency[i + 1];
      double x1 = b - g * (b - a), x2 = a + g * (b - a);
      double f1 = mag(x1), f2 = mag(x2);
      while (b - a > opt.tolerance) {
        if (f1 > f2) {
          b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); f1 = mag(x1);
        } else {
          a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); f2 = mag(x2);
        }
      }
      fpk = 0.5 * (a + b);
    }
    mpk = mag(fpk);
    fm.frequency = fpk;
    fm.peak_dB = db(mpk);

    // -3 dB crossing on one side (dir = -1 below, +1 above); NaN if a valley comes first.
    const double target = mpk / std::sqrt(2.0);
    auto crossing = [&](double dir) {
      double inner = fpk, prev = mpk;
      for (int step = 1; step < 100000; ++step) {
        const double outer = fpk + dir * step * opt.df;
        if (outer <= 0.0) return std::nan("");
        const double mo = mag(outer);
        if (mo < target) {
          double lo = inner, hi = outer;
          while (std::abs(hi - lo) > opt.tolerance) {
            const double mid = 0.5 * (lo + hi);
            (mag(mid) >= target ? lo : hi) = mid;
          }
          return 0.5 * (lo + hi);
        }
        if (mo > prev) return std::nan("");  // rising again: the next resonance before -3 dB
        prev = mo;
        inner = outer;
      }
      return std::nan("");
    };
    const double flo = crossing(-1.0), fhi = crossing(+1.0);
    if (std::isfinite(flo) && std::isfinite(fhi)) {
      fm.bandwidth = fhi - flo;
    } else if (std::isfinite(flo)) {
      fm.bandwidth = 2.0 * (fpk - flo);
      fm.bandwidth_one_sided = true;
    } else if (std::isfinite(fhi)) {
      fm.bandwidth = 2.0 * (fhi - fpk);
      fm.bandwidth_one_sided = true;
    } else {
      fm.bandwidth = std::nan("");
      fm.bandwidth_one_sided = true;
    }
    res.formants.push_back(fm);
  }
  return res;
}

}  // namespace vtrecon::acoustics
