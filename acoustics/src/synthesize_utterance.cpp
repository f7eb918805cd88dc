#include <vtrecon/acoustics/synthesize_utterance.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {

namespace {

constexpr double kPi = 3.14159265358979323846;

// One frame resampled to the line's sections.
struct TractState {
  std::vector<double> area, perimeter;  // m^2, m per section
  double dx = 0;                        // m
};

TractState resampled(const AreaFunction& af, int n) {
  const AreaFunction r = resample_area_function(af, n);
  TractState s;
  s.dx = r.total_length() / n;
  for (int k = 0; k < n; ++k) {
    s.area.push_back(r.area[k]);
    s.perimeter.push_back(r.perimeter_of(k));
  }
  return s;
}

// The tract at time t (frame times), linear between the two frames around it, held before and after.
void interpolate(const std::vector<TractState>& f, std::span<const UtteranceFrame> frames, double t, size_t& seg,
                 TractState& out) {
  if (f.size() == 1 || t <= frames.front().time_s) return void(out = f.front());
  if (t >= frames.back().time_s) return void(out = f.back());
  while (seg + 2 < f.size() && t > frames[seg + 1].time_s) ++seg;
  const double a = (t - frames[seg].time_s) / (frames[seg + 1].time_s - frames[seg].time_s);
  const TractState &p = f[seg], &q = f[seg + 1];
  out.dx = (1 - a) * p.dx + a * q.dx;
  for (size_t k = 0; k < p.area.size(); ++k) {
    out.area[k] = (1 - a) * p.area[k] + a * q.area[k];
    out.perimeter[k] = (1 - a) * p.perimeter[k] + a * q.perimeter[k];
  }
}

void check(std::span<const UtteranceFrame> frames, const UtteranceOptions& o) {
  if (frames.empty()) throw InputError("synthesize_utterance: no frames");
  for (size_t i = 0; i < frames.size(); ++i) {
    validate(frames[i].area_function);
    if (!std::isfinite(frames[i].time_s) || (i > 0 && !(frames[i].time_s > frames[i - 1].time_s)))
      throw InputError("synthesize_utterance: frame " + std::to_string(i) + " time " +
                       std::to_string(frames[i].time_s) + " s, expected finite and later than the previous frame's");
  }
  if (o.sample_rate < 8000 || o.sample_rate > 192000)
    throw InputError("synthesize_utterance: sample_rate " + std::to_string(o.sample_rate) + ", expected 8000..192000");
  if (o.sections != 0 && (o.sections < 8 || o.sections > 1000))
    throw InputError("synthesize_utterance: sections " + std::to_string(o.sections) + ", expected 0 or 8..1000");
  if (!(o.max_cfl > 0 && o.max_cfl <= 1)) throw InputError("synthesize_utterance: max_cfl must be in (0, 1]");
  if (!(o.hold_start_s >= 0 && o.hold_end_s >= 0 && o.hold_start_s + o.hold_end_s < 60))
    throw InputError("synthesize_utterance: hold times must be >= 0 s (and below a minute)");
  if (!(o.viscous_reference_hz > 0) || !(o.radiation_distance > 0) || !(o.peak > 0 && o.peak <= 1) || !(o.fade >= 0))
    throw InputError("synthesize_utterance: viscous_reference_hz, radiation_distance > 0, peak in (0, 1], fade >= 0");
}

// Low-pass (Blackman-windowed sinc, cut-off 0.45 fs_out) and keep every `factor`-th sample.
std::vector<double> decimate(const std::vector<double>& x, int factor) {
  const int half = 16 * factor;
  std::vector<double> h(static_cast<size_t>(2 * half + 1));
  const double fc = 0.45 / factor;  // cycles per input sample
  double sum = 0;
  for (int i = -half; i <= half; ++i) {
    const double w = 0.42 + 0.5 * std::cos(kPi * i / half) + 0.08 * std::cos(2 * kPi * i / half);
    const double s = i == 0 ? 2 * fc : std::sin(2 * kPi * fc * i) / (kPi * i);
    sum += h[static_cast<size_t>(i + half)] = w * s;
  }
  for (double& v : h) v /= sum;
  std::vector<double> y;
  const long n = static_cast<long>(x.size());
  for (long c = 0; c < n; c += factor) {
    double acc = 0;
    for (int i = -half; i <= half; ++i)
      if (c - i >= 0 && c - i < n) acc += h[static_cast<size_t>(i + half)] * x[static_cast<size_t>(c - i)];
    y.push_back(acc);
  }
  return y;
}

struct Line {
  const UtteranceOptions& o;
  int n;
  double dt;
  std::vector<double> u, p, w, y;  // border flows (n+1), pressures, wall velocities and displacements (n)
  double u_l = 0;                  // flow through the radiation inertance
  double visc_factor;              // sqrt(omega rho mu / 2)

  Line(const UtteranceOptions& opt, int sections, double step)
      : o(opt), n(sections), dt(step), u(sections + 1, 0.0), p(sections, 0.0), w(sections, 0.0), y(sections, 0.0) {
    visc_factor = o.viscous ? std::sqrt(2 * kPi * o.viscous_reference_hz * o.air.rho * o.air.mu / 2) : 0.0;
  }
  double r_visc(const TractState& s, int k) const {  // resistance per unit length, Pa s / m^4
    return visc_factor * s.perimeter[k] / (s.area[k] * s.area[k]);
  }
  // One step: borders from the pressures, then pressures from the borders. Returns du_N/dt.
  double step(const TractState& s, const TractState& before, double ug) {
    const double rho = o.air.rho, c2 = o.air.c * o.air.c;
    u[0] = ug;
    for (int j = 1; j < n; ++j) {
      const double M = rho * s.dx / 2 * (1 / s.area[j - 1] + 1 / s.area[j]);
      const double R = s.dx / 2 * (r_visc(s, j - 1) + r_visc(s, j));
      u[j] = ((M / dt - R / 2) * u[j] + (p[j - 1] - p[j])) / (M / dt + R / 2);
    }
    const double a_lip = s.area[n - 1];
    const double Rr = 128 * rho * o.air.c / (9 * kPi * kPi * a_lip), Lr = 8 * rho / (3 * kPi * std::sqrt(kPi * a_lip));
    const double M = rho * s.dx / 2 / a_lip, R = s.dx / 2 * r_visc(s, n - 1);
    const double alpha = (Lr / dt) / (Lr / dt + Rr), beta = Rr / (Lr / dt + Rr);
    const double u_old = u[n];
    u[n] = (M / dt * u[n] + p[n - 1] + Rr * alpha * u_l) / (M / dt + R + Rr * (1 - beta));
    u_l = alpha * u_l + beta * u[n];
    for (int k = 0; k < n; ++k) {
      double wall_flow = 0;
      if (o.yielding_walls) {
        w[k] += dt / o.wall.mass * (p[k] - o.wall.resistance * w[k] - o.wall.stiffness * y[k]);
        y[k] += dt * w[k];
        wall_flow = s.perimeter[k] * s.dx * w[k];
      }
      const double C = s.area[k] * s.dx / (rho * c2);
      const double volume_rate = (s.area[k] * s.dx - before.area[k] * before.dx) / dt;  // the moving walls' dV/dt
      p[k] += dt / C * (u[k] - u[k + 1] - volume_rate - wall_flow);
    }
    return (u[n] - u_old) / dt;
  }
};

}  // namespace

UtteranceResult synthesize_utterance(std::span<const UtteranceFrame> frames, const UtteranceOptions& o) {
  check(frames, o);
  int n = o.sections;
  if (n == 0)
    for (const auto& f : frames) n = std::max(n, f.area_function.size());
  n = std::max(n, 8);
  std::vector<TractState> tract;
  double dx_min = 1e300;
  for (const auto& f : frames) {
    tract.push_back(resampled(f.area_function, n));
    dx_min = std::min(dx_min, tract.back().dx);
  }
  UtteranceResult r;
  const int factor = std::max(1, static_cast<int>(std::ceil(o.air.c / (o.max_cfl * dx_min * o.sample_rate))));
  r.internal_rate = o.sample_rate * factor;
  r.sample_rate = o.sample_rate;
  r.sections = n;
  const double dt = 1.0 / r.internal_rate;
  r.max_cfl = o.air.c * dt / dx_min;
  r.movement_begin_s = o.hold_start_s;
  r.duration_s = o.hold_start_s + (frames.back().time_s - frames.front().time_s) + o.hold_end_s;
  int pulses = 0;
  const std::vector<double> ug = rosenberg_pulse_train(o.glottis, r.internal_rate, r.duration_s, &pulses);
  Line line(o, n, dt);
  TractState cur = tract.front(), prev = cur;  // prev: the tract one step earlier (for dV/dt)
  size_t seg = 0;
  std::vector<double> out(ug.size());
  for (size_t i = 0; i < ug.size(); ++i) {
    const double t = frames.front().time_s + static_cast<double>(i) * dt - o.hold_start_s;
    std::swap(prev, cur);
    interpolate(tract, frames, t, seg, cur);
    out[i] = o.air.rho / (4 * kPi * o.radiation_distance) * line.step(cur, prev, ug[i]);
  }
  std::vector<double> y = decimate(out, factor);
  const size_t fade = static_cast<size_t>(o.fade * o.sample_rate);
  for (size_t i = 0; i < fade && i < y.size(); ++i) {
    const double g = 0.5 * (1 - std::cos(kPi * static_cast<double>(i) / static_cast<double>(fade)));
    y[i] *= g;
    y[y.size() - 1 - i] *= g;
  }
  double peak = 0;
  for (double v : y) peak = std::max(peak, std::abs(v));
  if (!(peak > 0) || !std::isfinite(peak)) throw RunError("synthesize_utterance: the line produced no finite output");
  r.scale = peak / o.peak;
  r.samples.reserve(y.size());
  for (double v : y) r.samples.push_back(static_cast<float>(v / r.scale));
  return r;
}

}  // namespace vtrecon::acoustics
