#include <vtrecon/acoustics/tube_model.hpp>

#include <cmath>
#include <numbers>

#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {
namespace {

constexpr double kPi = std::numbers::pi;
const cplx kJ{0.0, 1.0};

// Struve function H1, Aarts & Janssen (2003) JASA 113(5):2635: absolute error below 0.005 for all z >= 0,
// far below the uncertainty of treating the lips as a baffled piston.
double struve_h1(double z) {
  if (z < 1e-8) return 2.0 * z * z / (3.0 * kPi);
  return 2.0 / kPi - std::cyl_bessel_j(0.0, z) + (16.0 / kPi - 5.0) * std::sin(z) / z +
         (12.0 - 36.0 / kPi) * (1.0 - std::cos(z)) / (z * z);
}

struct Matrix2 {
  cplx a{1.0}, b{0.0}, c{0.0}, d{1.0};
  Matrix2 operator*(const Matrix2& o) const {
    return {a * o.a + b * o.c, a * o.b + b * o.d, c * o.a + d * o.c, c * o.b + d * o.d};
  }
};

void require_positive(double v, const std::string& name) {
  if (!std::isfinite(v) || v <= 0.0)
    throw InputError("acoustic model option " + name + " = " + std::to_string(v) + "; expected a finite value > 0");
}
void require_nonnegative(double v, const std::string& name) {
  if (!std::isfinite(v) || v < 0.0)
    throw InputError("acoustic model option " + name + " = " + std::to_string(v) + "; expected a finite value >= 0");
}

}  // namespace

std::string to_string(LossModel m) { return m == LossModel::standard ? "standard" : "sondhi_schroeter"; }
std::string to_string(SectionModel m) { return m == SectionModel::distributed ? "distributed" : "lumped_t"; }
std::string to_string(Radiation r) {
  switch (r) {
    case Radiation::parallel_rl: return "parallel_rl";
    case Radiation::inertance: return "inertance";
    case Radiation::piston_baffle: return "piston_baffle";
    case Radiation::open_end: return "open_end";
  }
  return "?";
}
std::string to_string(Glottis g) { return g == Glottis::closed ? "closed" : "flow_source"; }

LossModel parse_loss_model(const std::string& s, const std::string& what) {
  if (s == "standard") return LossModel::standard;
  if (s == "sondhi_schroeter") return LossModel::sondhi_schroeter;
  throw InputError(what + ": '" + s + "'; expected standard or sondhi_schroeter");
}
SectionModel parse_section_model(const std::string& s, const std::string& what) {
  if (s == "distributed") return SectionModel::distributed;
  if (s == "lumped_t") return SectionModel::lumped_t;
  throw InputError(what + ": '" + s + "'; expected distributed or lumped_t");
}
Radiation parse_radiation(const std::string& s, const std::string& what) {
  for (Radiation r : {Radiation::parallel_rl, Radiation::inertance, Radiation::piston_baffle, Radiation::open_end})
    if (s == to_string(r)) return r;
  throw InputError(what + ": '" + s + "'; expected parallel_rl, inertance, piston_baffle or open_end");
}
Glottis parse_glottis(const std::string& s, const std::string& what) {
  if (s == "closed") return Glottis::closed;
  if (s == "flow_source") return Glottis::flow_source;
  throw InputError(what + ": '" + s + "'; expected closed or flow_source");
}

TubeModelOptions TubeModelOptions::lossless(Radiation radiation) {
  TubeModelOptions o;
  o.viscous = o.heat_conduction = o.yielding_walls = false;
  o.radiation = radiation;
  return o;
}

TubeModelOptions TubeModelOptions::sondhi_schroeter() {
  TubeModelOptions o;
  o.loss = LossModel::sondhi_schroeter;
  o.radiation = Radiation::parallel_rl;
  return o;
}

void validate(const TubeModelOptions& o) {
  require_positive(o.air.rho, "air.rho");
  require_positive(o.air.c, "air.c");
  require_positive(o.radiation_distance, "radiation_distance");
  if (o.loss == LossModel::standard) {
    if (o.viscous) require_positive(o.air.mu, "air.mu");
    if (o.heat_conduction) {
      require_positive(o.air.lambda, "air.lambda");
      require_positive(o.air.c_p, "air.c_p");
      require_positive(o.air.eta - 1.0, "air.eta - 1");
    }
    if (o.yielding_walls) {
      require_positive(o.wall.mass, "wall.mass");
      require_nonnegative(o.wall.resistance, "wall.resistance");
      require_nonnegative(o.wall.stiffness, "wall.stiffness");
    }
  } else {
    require_nonnegative(o.sondhi.r, "sondhi.r");
    require_nonnegative(o.sondhi.f_w, "sondhi.f_w");
    require_nonnegative(o.sondhi.f_t, "sondhi.f_t");
    require_nonnegative(o.sondhi.q, "sondhi.q");
  }
  if (o.glottis == Glottis::flow_source) {
    require_positive(o.glottal.resistance, "glottal.resistance");
    require_nonnegative(o.glottal.inertance, "glottal.inertance");
  }
}

cplx radiation_impedance(const TubeModelOptions& o, double area, double f) {
  const double w = 2.0 * kPi * f;
  const double rho = o.air.rho, c = o.air.c;
  const double R = 128.0 * rho * c / (9.0 * kPi * kPi * area);
  const double L = 8.0 * rho / (3.0 * kPi * std::sqrt(kPi * area));
  switch (o.radiation) {
    case Radiation::parallel_rl: return (kJ * w * R * L) / (R + kJ * w * L);
    case Radiation::inertance: return kJ * w * L;
    case Radiation::piston_baffle: {
      const double a = std::sqrt(area / kPi);
      const double ka = w / c * a;
      if (ka < 1e-9) return kJ * w * L;
      const double re = 1.0 - std::cyl_bessel_j(1.0, 2.0 * ka) / ka;
      const double im = struve_h1(2.0 * ka) / ka;
      return rho * c / area * cplx(re, im);
    }
    case Radiation::open_end: return 0.0;
  }
  return 0.0;
}

TractResponse evaluate_tract(const AreaFunction& af, const TubeModelOptions& o, double f) {
  f = std::max(f, 1e-3);
  const double w = 2.0 * kPi * f;
  const cplx jw = kJ * w;
  const double rho = o.air.rho, c = o.air.c, rc2 = rho * c * c;

  // The Sondhi-Schroeter factors do not depend on the segment.
  cplx ss_series = jw, ss_shunt = jw;
  if (o.loss == LossModel::sondhi_schroeter) {
    const double r = o.viscous ? o.sondhi.r : 0.0;
    cplx beta = 0.0;
    if (o.yielding_walls) {
      const double wt = 2.0 * kPi * o.sondhi.f_t, ww = 2.0 * kPi * o.sondhi.f_w;
      beta += jw * wt * wt / ((r + jw) * jw + ww * ww);
    }
    if (o.heat_conduction) beta += std::sqrt(jw * o.sondhi.q);
    ss_series = r + jw;
    ss_shunt = beta + jw;
  }
  const double visc = std::sqrt(w * rho * o.air.mu / 2.0);
  const double heat = (o.air.eta - 1.0) / rc2 * std::sqrt(o.air.lambda * w / (2.0 * o.air.c_p * rho));
  const cplx z_wall = o.wall.resistance + jw * o.wall.mass + o.wall.stiffness / jw;

  Matrix2 K;
  for (int k = 0; k < af.size(); ++k) {
    const double A = af.area[k], l = af.length[k];
    cplx Zs, Ys;  // per unit length
    if (o.loss == LossModel::sondhi_schroeter) {
      Zs = rho / A * ss_series;
      Ys = A / rc2 * ss_shunt;
    } else {
      const double S = af.perimeter_of(k);
      Zs = jw * rho / A;
      Ys = jw * A / rc2;
      if (o.viscous) Zs += S / (A * A) * visc;
      if (o.heat_conduction) Ys += S * heat;
      if (o.yielding_walls) Ys += S / z_wall;
    }
    Matrix2 M;
    if (o.sections == SectionModel::distributed) {
      const cplx gamma = std::sqrt(Zs * Ys);
      const cplx z0 = Zs / gamma;
      const cplx ch = std::cosh(gamma * l), sh = std::sinh(gamma * l);
      M = {ch, z0 * sh, sh / z0, ch};
    } else {
      const cplx Z = Zs * l, Y = Ys * l;
      M = {1.0 + Z * Y / 2.0, Z * (1.0 + Z * Y / 4.0), Y, 1.0 + Z * Y / 2.0};
    }
    K = K * M;
  }

  TractResponse r;
  r.z_rad = radiation_impedance(o, af.area.back(), f);
  const cplx den = K.c * r.z_rad + K.d;  // U_glottis / U_lips
  r.z_in = (K.a * r.z_rad + K.b) / den;
  cplx u_g_tract = 1.0;  // fraction of the source flow entering the tract
  if (o.glottis == Glottis::flow_source) {
    const cplx zg = o.glottal.resistance + jw * o.glottal.inertance;
    u_g_tract = zg / (zg + r.z_in);
  }
  r.u_lips = u_g_tract / den;
  r.p_lips = r.z_rad * r.u_lips;
  r.p_radiated = jw * rho / (4.0 * kPi * o.radiation_distance) * r.u_lips;
  return r;
}

TransferFunction compute_transfer_function(const AreaFunction& af, const TubeModelOptions& options, double f_max,
                                           double df, double f_min) {
  validate(af);
  validate(options);
  if (!std::isfinite(df) || df <= 0.0)
    throw InputError("transfer function grid: df = " + std::to_string(df) + " Hz; expected > 0");
  if (!std::isfinite(f_min) || f_min < 0.0 || !std::isfinite(f_max) || f_max <= f_min)
    throw InputError("transfer function grid: [" + std::to_string(f_min) + ", " + std::to_string(f_max) +
                     "] Hz; expected 0 <= f_min < f_max");
  const long n = static_cast<long>(std::floor((f_max - f_min) / df + 1e-9)) + 1;
  if (n > 10'000'000) throw InputError("transfer function grid: " + std::to_string(n) + " points; at most 1e7");
  TransferFunction tf;
  tf.frequency.reserve(n);
  tf.response.reserve(n);
  for (long i = 0; i < n; ++i) {
    const double f = f_min + i * df;
    tf.frequency.push_back(f);
    tf.response.push_back(evaluate_tract(af, options, f));
  }
  return tf;
}

}  // namespace vtrecon::acoustics
