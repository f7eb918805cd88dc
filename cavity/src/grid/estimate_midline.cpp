#include <vtrecon/cavity/estimate_midline.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <vtrecon/error.hpp>

#include "grid/vector_text.hpp"
#include <vtrecon/geom/plane.hpp>

namespace vtrecon {

namespace {

using detail::finite;
using detail::str;

// Equally spaced points along a polyline, ends kept; at least 3 points so there is an interior to move.
std::vector<Eigen::Vector3d> resample(const std::vector<Eigen::Vector3d>& p, double spacing) {
  std::vector<double> cum(p.size(), 0.0);
  for (size_t i = 1; i < p.size(); ++i) cum[i] = cum[i - 1] + (p[i] - p[i - 1]).norm();
  const double total = cum.back();
  const int n = std::max(2, static_cast<int>(std::lround(total / spacing)));
  std::vector<Eigen::Vector3d> out;
  out.reserve(n + 1);
  size_t seg = 0;
  for (int k = 0; k <= n; ++k) {
    const double s = total * k / n;
    while (seg + 2 < p.size() && cum[seg + 1] < s) ++seg;
    const double len = cum[seg + 1] - cum[seg];
    const double w = len > 0 ? std::clamp((s - cum[seg]) / len, 0.0, 1.0) : 0.0;
    out.push_back(p[seg] + w * (p[seg + 1] - p[seg]));
  }
  out.front() = p.front();
  out.back() = p.back();
  return out;
}

// The centre of the section seen from `origin` in `plane` (see the header). Returns false when fewer than 3 rays
// see a front face; `enclosed` tells whether every ray did.
struct Fan {
  const EmbreeScene& scene;
  const MidlineEstimateOptions& opt;
  std::vector<double> ct, st;
  int rays_cast = 0;
  std::vector<Ray> rays;
  std::vector<RayHit> hits;

  Fan(const EmbreeScene& s, const MidlineEstimateOptions& o) : scene(s), opt(o), ct(o.rays), st(o.rays) {
    for (int k = 0; k < o.rays; ++k) {
      ct[k] = std::cos(2.0 * M_PI * k / o.rays);
      st[k] = std::sin(2.0 * M_PI * k / o.rays);
    }
  }

  // Casts the fans of all `planes` (origin = view point) in one stream query.
  void cast(const std::vector<Plane>& planes) {
    const int K = opt.rays;
    rays.assign(planes.size() * K, Ray{});
    for (size_t i = 0; i < planes.size(); ++i)
      for (int k = 0; k < K; ++k) {
        Ray& r = rays[i * K + k];
        r.origin = planes[i].origin;
        r.direction = ct[k] * planes[i].u + st[k] * planes[i].v;
        r.t_far = opt.max_radius_mm;
      }
    hits.assign(rays.size(), RayHit{});
    scene.intersect(rays, hits);
    rays_cast += static_cast<int>(rays.size());
    if (!opt.skip_back_faces) return;
    // Re-cast past back-face hits, a few rounds (a ray may cross several tissue layers before the air).
    for (int round = 0; round < 4; ++round) {
      std::vector<size_t> idx;
      std::vector<Ray> again;
      for (size_t j = 0; j < hits.size(); ++j)
        if (hits[j].hit() && hits[j].normal.dot(rays[j].direction) > 0.0) {
          Ray r = rays[j];
          r.t_near = hits[j].t + 1e-7 * (1.0 + hits[j].t);
          idx.push_back(j);
          again.push_back(r);
        }
      if (idx.empty()) break;
      std::vector<RayHit> h2(again.size());
      scene.intersect(again, h2);
      rays_cast += static_cast<int>(again.size());
      for (size_t q = 0; q < idx.size(); ++q) hits[idx[q]] = h2[q];
    }
  }

  // Hit distance per ray of fan i of the last cast(), -1 when escaped (or a back face or beyond max_radius); n
  // counts the hits.
  std::vector<double> hit_distances(size_t i, int& n) const {
    const int K = opt.rays;
    std::vector<double> t(K, -1.0);
    n = 0;
    for (int k = 0; k < K; ++k) {
      const RayHit& h = hits[i * K + k];
      const bool front = !opt.skip_back_faces || h.normal.dot(rays[i * K + k].direction) <= 0;
      if (h.hit() && front && h.t <= opt.max_radius_mm) {
        t[k] = h.t;
        ++n;
      }
    }
    return t;
  }

  // Twice the signed area (a2) and the area moment m of the star polygon with vertex t[k] on ray k; its centroid is
  // m / (3 a2).
  void star_moments(const std::vector<double>& t, double& a2, Eigen::Vector2d& m) const {
    const int K = opt.rays;
    a2 = 0.0;
    m = Eigen::Vector2d::Zero();
    for (int k = 0; k < K; ++k) {
      const int k1 = (k + 1) % K;
      const Eigen::Vector2d p0(t[k] * ct[k], t[k] * st[k]), p1(t[k1] * ct[k1], t[k1] * st[k1]);
      const double cr = p0.x() * p1.y() - p1.x() * p0.y();
      a2 += cr;
      m += cr * (p0 + p1);
    }
  }

  // The escaped runs of t (-1) closed by the chord between the hits on either side, or false when a run spans a
  // half turn or more, or a ray of it misses its chord.
  bool bridge_escaped_runs(const std::vector<double>& t, std::vector<double>& tb) const {
    const int K = opt.rays;
    tb = t;
    for (int k = 0; k < K; ++k) {
      if (tb[k] >= 0 || t[(k + K - 1) % K] < 0) continue;  // start of an escaped run only
      int b = k, len = 0;
      while (t[b] < 0) {
        b = (b + 1) % K;
        ++len;
      }
      if (2 * len >= K) return false;
      const int a = (k + K - 1) % K;
      const Eigen::Vector2d A(t[a] * ct[a], t[a] * st[a]), B(t[b] * ct[b], t[b] * st[b]), e = B - A;
      for (int m = 0, r = k; m < len; ++m, r = (r + 1) % K) {
        const Eigen::Vector2d d(ct[r], st[r]);
        const double den = d.x() * e.y() - d.y() * e.x();
        const double sr = std::abs(den) > 1e-15 ? (A.x() * e.y() - A.y() * e.x()) / den : -1.0;
        if (!(sr > 0)) return false;
        tb[r] = sr;
      }
    }
    return true;
  }

  // Centre of fan i of the last cast(), plane coordinates relative to its view point.
  bool centre(size_t i, Eigen::Vector2d& c, bool& enclosed) const {
    const int K = opt.rays;
    int n = 0;
    const std::vector<double> t = hit_distances(i, n);
    enclosed = n == K;
    c.setZero();
    double a2 = 0.0;
    Eigen::Vector2d m;
    if (enclosed) {
      // Closed fan: area centroid of the star polygon of the hits.
      star_moments(t, a2, m);
      if (std::abs(a2) > 1e-12) {
        c = m / (3.0 * a2);
        return true;
      }
    }
    // Open fan through gaps in the walls (real models: no lateral pharynx wall, teeth apart): close every run of
    // escaped rays by the chord between the hits on either side, as leak sealing does, and take the area centroid
    // of that star polygon, so the centre is that of the sealed section and does not slide towards the walls seen.
    // Only when the escaped rays span at most half the fan and each run less than a half turn.
    std::vector<double> tb;
    if (n >= K / 2 && n >= 3 && opt.bridge_open_fans && bridge_escaped_runs(t, tb)) {
      star_moments(tb, a2, m);
      if (a2 > 1e-12) {
        c = m / (3.0 * a2);
        return true;
      }
    }
    // Open fan (the view point is outside the lumen, or the section opens): the mean of the hits pulls the point
    // towards the walls it sees, which brings a point outside a tube back into it.
    if (n < 3) return false;
    for (int k = 0; k < K; ++k)
      if (t[k] >= 0) c += Eigen::Vector2d(t[k] * ct[k], t[k] * st[k]);
    c /= static_cast<double>(n);
    return true;
  }
};

// First guess when no midline is given: march from the glottis, one spacing at a time, re-centring every new point
// in the plane normal to the current direction, the direction being the last step blended with a pull towards the
// lips. Each step stays in the lumen because it is short against the tract's width, so the guess follows the bend
// where the straight glottis-lips chord runs through tissue. Returns an empty polyline when the march does not
// reach the lips (then the chord is used).
std::vector<Eigen::Vector3d> track(Fan& fan, const Landmarks& lm, const MidlineEstimateOptions& opt, int& steps,
                                   const SectionCentre& centre, const std::optional<Eigen::Vector3d>& sym) {
  const double h = opt.spacing_mm;
  const Eigen::Vector3d G = lm.glottis, L = lm.lips;
  std::vector<Eigen::Vector3d> line = {G};
  Eigen::Vector3d dir = (L - G).normalized();
  Eigen::Vector3d u = dir.unitOrthogonal();
  double best = (L - G).norm();
  int since_best = 0;
  const int max_steps = static_cast<int>(4.0 * (L - G).norm() / h) + 50;
  for (steps = 0; steps < max_steps; ++steps) {
    const Eigen::Vector3d& p = line.back();
    const double dist = (L - p).norm();
    // Arrived: the lips are within reach, or about to be passed (a landmark a little off the section centres, e.g.
    // on the lips' slit rather than the centre of the opening, is never hit exactly).
    if (dist <= 1.5 * h || (dist <= 5.0 * h && (L - p).dot(dir) <= h)) {
      line.push_back(L);
      return line;
    }
    Plane pl = Plane::from_normal(p + h * dir, dir, u);
    u = pl.u;
    Eigen::Vector2d c;
    bool enclosed;
    Eigen::Vector3d next = pl.origin;
    // Seeded from the previous point's projection: the section of the lumen the march is in, not the nearest one.
    std::optional<Eigen::Vector2d> sc;
    if (centre) sc = centre(pl, pl.to_2d(p));
    if (sc) {
      next += sc->x() * pl.u + sc->y() * pl.v;
    } else {
      fan.cast({pl});
      if (fan.centre(0, c, enclosed)) next += c.x() * pl.u + c.y() * pl.v;
    }
    if (sym) next -= (next - lm.glottis).dot(*sym) * *sym;  // stay in the mid-sagittal plane
    const Eigen::Vector3d step = next - p;
    if (step.norm() < 1e-9) return {};
    line.push_back(next);
    const Eigen::Vector3d to_lips = (L - next).normalized();
    dir = (step.normalized() + 0.25 * to_lips).normalized();
    const double d = (L - next).norm();
    if (d < best - 1e-9) {
      best = d;
      since_best = 0;
    } else if (++since_best > max_steps / 2) {
      return {};  // wandering away from the lips: give up on the march
    }
  }
  return {};
}

void validate_midline_input(const EmbreeScene& scene, const Landmarks& lm, const MidlineEstimateOptions& opt) {
  if (!(opt.spacing_mm > 0.0) || !std::isfinite(opt.spacing_mm))
    throw InputError("estimate_midline: spacing_mm must be > 0");
  if (opt.rays < 8) throw InputError("estimate_midline: rays must be >= 8, got " + std::to_string(opt.rays));
  if (!(opt.max_radius_mm > 0.0)) throw InputError("estimate_midline: max_radius_mm must be > 0");
  if (opt.clearance_path_smoothing < 0) throw InputError("estimate_midline: clearance_path_smoothing must be >= 0");
  if (!(opt.tolerance_mm > 0.0)) throw InputError("estimate_midline: tolerance_mm must be > 0");
  if (!(opt.relaxation > 0.0 && opt.relaxation <= 1.0))
    throw InputError("estimate_midline: relaxation must be in (0, 1]");
  if (!(opt.max_move_mm > 0.0)) throw InputError("estimate_midline: max_move_mm must be > 0");
  if (opt.max_iterations < 1) throw InputError("estimate_midline: max_iterations must be >= 1");
  if (!finite(lm.glottis) || !finite(lm.lips))
    throw InputError("estimate_midline: landmarks.glottis and landmarks.lips must be finite");
  if ((lm.lips - lm.glottis).norm() < 2.0 * opt.spacing_mm)
    throw InputError("estimate_midline: landmarks.glottis " + str(lm.glottis) + " and landmarks.lips " + str(lm.lips) +
                     " are closer than two spacings");
  const Eigen::AlignedBox3d box = scene.bounds();
  if (box.isEmpty() || scene.num_triangles() == 0) throw InputError("estimate_midline: the scene has no triangles");
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(opt.bounds_margin_mm);
  const Eigen::AlignedBox3d grown(box.min() - margin, box.max() + margin);
  for (const auto& [name, p] :
       {std::pair<const char*, Eigen::Vector3d>{"landmarks.glottis", lm.glottis}, {"landmarks.lips", lm.lips}})
    if (!grown.contains(p))
      throw InputError(std::string("estimate_midline: ") + name + " " + str(p) + " lies outside the scene's bounds " +
                       str(box.min()) + " .. " + str(box.max()) + " (mm, bounds_margin_mm " +
                       std::to_string(opt.bounds_margin_mm) + ")");
}

// The given midline's finite points from the glottis to the lips (both added when missing), or the straight chord
// when fewer than 2 are given.
std::vector<Eigen::Vector3d> starting_polyline(const Landmarks& lm) {
  std::vector<Eigen::Vector3d> poly;
  for (const Eigen::Vector3d& p : lm.midline)
    if (finite(p)) poly.push_back(p);
  if (poly.size() >= 2) {
    if ((poly.front() - lm.glottis).norm() > 1e-6) poly.insert(poly.begin(), lm.glottis);
    if ((poly.back() - lm.lips).norm() > 1e-6) poly.push_back(lm.lips);
  } else {
    poly = {lm.glottis, lm.lips};
  }
  return poly;
}

// With opt.symmetric and a mirror-symmetric scene: the symmetry plane's normal, the polyline projected into the
// plane and the plane recorded in out; otherwise none, and out.message says why when it was asked for.
std::optional<Eigen::Vector3d> symmetry_normal(const EmbreeScene& scene, const Landmarks& lm,
                                               const MidlineEstimateOptions& opt, std::vector<Eigen::Vector3d>& poly,
                                               MidlineEstimate& out) {
  std::optional<Eigen::Vector3d> sym;
  if (!opt.symmetric) return sym;
  const SymmetryPlane sp = estimate_symmetry_plane(scene, lm);
  if (sp.mean_error <= opt.symmetric_max_error_mm) {
    out.symmetry = sp;
    sym = sp.normal;
    for (Eigen::Vector3d& p : poly) p -= (p - lm.glottis).dot(*sym) * *sym;
  } else {
    out.message += "the scene is not mirror-symmetric (mean mirror distance " + std::to_string(sp.mean_error) +
                   " mm > symmetric_max_error_mm): the midline is not kept in a mid-sagittal plane. ";
  }
  return sym;
}

// The planes normal to the polyline at its interior points (central differences), their u axes carried along.
std::vector<Plane> interior_normal_planes(const std::vector<Eigen::Vector3d>& pts) {
  const int N = static_cast<int>(pts.size());
  std::vector<Plane> planes;
  Eigen::Vector3d u = (pts[1] - pts[0]).unitOrthogonal();
  for (int i = 1; i + 1 < N; ++i) {
    planes.push_back(Plane::from_normal(pts[i], pts[i + 1] - pts[i - 1], u));
    u = planes.back().u;
  }
  return planes;
}

// Per interior point, the move to its section's centre (zero at the ends and where no centre was found), with how
// many planes saw a centre, how many fans were not enclosed, and the largest move.
struct CentreMoves {
  std::vector<Eigen::Vector3d> disp;
  int unenclosed = 0, seeing = 0;
  double residual = 0.0;
};

CentreMoves centre_moves(const Fan& fan, const std::vector<Plane>& planes, const SectionCentre& section_centre,
                         const std::optional<Eigen::Vector3d>& sym, MidlineEstimate& out) {
  const int N = static_cast<int>(planes.size()) + 2;
  CentreMoves mv;
  mv.disp.assign(N, Eigen::Vector3d::Zero());
  for (int i = 1; i + 1 < N; ++i) {
    Eigen::Vector2d c;
    bool enclosed = true;
    const Plane& pl = planes[i - 1];
    std::optional<Eigen::Vector2d> sc;
    if (section_centre) sc = section_centre(pl, Eigen::Vector2d::Zero());
    if (sc) {
      ++mv.seeing;
      mv.disp[i] = sc->x() * pl.u + sc->y() * pl.v;
      out.used_sections = true;
    } else if (fan.centre(static_cast<size_t>(i - 1), c, enclosed)) {
      ++mv.seeing;
      mv.disp[i] = c.x() * pl.u + c.y() * pl.v;
    }
    if (!enclosed) ++mv.unenclosed;
    if (sym) mv.disp[i] -= mv.disp[i].dot(*sym) * *sym;
    mv.residual = std::max(mv.residual, mv.disp[i].norm());
  }
  return mv;
}

// `passes` rounds of (1/4, 1/2, 1/4) smoothing of the interior points, the two ends held (the displacement field's
// ends are zero; a path's ends are the landmarks).
void smooth_interior(std::vector<Eigen::Vector3d>& p, int passes) {
  const int N = static_cast<int>(p.size());
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<Eigen::Vector3d> q = p;
    for (int i = 1; i + 1 < N; ++i) q[i] = 0.25 * p[i - 1] + 0.5 * p[i] + 0.25 * p[i + 1];
    p.swap(q);
  }
}

// The relaxation of iteration `it`: damped geometrically after damping_after iterations.
double relaxation_at(const MidlineEstimateOptions& opt, int it) {
  return opt.damping_after > 0 && it > opt.damping_after
             ? opt.relaxation * std::pow(opt.damping, it - opt.damping_after)
             : opt.relaxation;
}

// Moves the interior points by relax * disp, each move capped at max_move. Returns the largest move.
double move_points(std::vector<Eigen::Vector3d>& pts, const std::vector<Eigen::Vector3d>& disp, double relax,
                   double max_move) {
  const int N = static_cast<int>(pts.size());
  double change = 0.0;
  for (int i = 1; i + 1 < N; ++i) {
    Eigen::Vector3d d = relax * disp[i];
    // Large jumps (a section centre far off, e.g. a plane through the bend that sees the whole oral cavity) are
    // taken in steps: moving a point by more than about a spacing at once lets neighbours overtake each other.
    if (d.norm() > max_move) d *= max_move / d.norm();
    pts[i] += d;
    change = std::max(change, d.norm());
  }
  return change;
}

// Iteration `it`: resample the polyline, move every interior point towards its section's centre. Returns whether
// the largest move was below the tolerance.
bool centring_iteration(Fan& fan, const Landmarks& lm, const MidlineEstimateOptions& opt,
                        const SectionCentre& section_centre, const std::optional<Eigen::Vector3d>& sym, int it,
                        std::vector<Eigen::Vector3d>& poly, MidlineEstimate& out) {
  std::vector<Eigen::Vector3d> pts = resample(poly, opt.spacing_mm);
  const std::vector<Plane> planes = interior_normal_planes(pts);
  fan.cast(planes);
  CentreMoves mv = centre_moves(fan, planes, section_centre, sym, out);
  out.residual = mv.residual;
  if (mv.seeing == 0 && it == 1)
    throw RunError("estimate_midline: no plane along the line from landmarks.glottis " + str(lm.glottis) +
                   " to landmarks.lips " + str(lm.lips) + " sees any articulator within max_radius " +
                   std::to_string(opt.max_radius_mm) + " mm");
  smooth_interior(mv.disp, opt.smoothing_passes);
  const double change = move_points(pts, mv.disp, relaxation_at(opt, it), opt.max_move_mm);
  poly = pts;
  out.iterations = it;
  out.change.push_back(change);
  out.unenclosed_points = mv.unenclosed;
  return change < opt.tolerance_mm;
}

// A midline much longer than the glottis-lips distance has left the lumen (max_length_ratio): not converged, and the
// message says where it strays farthest from the glottis-lips chord.
void check_length(const Landmarks& lm, const MidlineEstimateOptions& opt, MidlineEstimate& out) {
  const std::vector<Eigen::Vector3d>& m = out.midline;
  const double chord = (lm.lips - lm.glottis).norm();
  double length = 0.0, far = -1.0, far_s = 0.0, s = 0.0;
  Eigen::Vector3d far_p = lm.glottis;
  const Eigen::Vector3d d = (lm.lips - lm.glottis) / chord;
  for (size_t i = 0; i < m.size(); ++i) {
    if (i > 0) s += (m[i] - m[i - 1]).norm();
    const Eigen::Vector3d r = m[i] - lm.glottis;
    const double off = (r - r.dot(d) * d).norm();
    if (off > far) far = off, far_s = s, far_p = m[i];
  }
  length = s;
  out.length_ratio = length / chord;
  if (!(opt.max_length_ratio > 0) || out.length_ratio <= opt.max_length_ratio) return;
  out.converged = false;
  std::ostringstream msg;
  msg << "the midline is " << length << " mm long, " << out.length_ratio << " times the glottis-lips distance of "
      << chord << " mm (max_length_ratio " << opt.max_length_ratio
      << "): it has left the lumen; it strays farthest from the glottis-lips chord at s = " << far_s << " mm, "
      << str(far_p) << ", " << far << " mm off it (give landmarks.midline by hand, or check the landmarks)";
  out.message += msg.str();
}

// The clearance path resampled at the spacing and smoothed (ends held), or empty when it was not found.
std::vector<Eigen::Vector3d> clearance_guess(const EmbreeScene& scene, const Landmarks& lm,
                                             const MidlineEstimateOptions& opt, const Eigen::Vector3d& sym,
                                             MidlineEstimate& out) {
  out.clearance_path = trace_clearance_path(scene, lm, sym, opt.clearance_path);
  if (!out.clearance_path.found) return {};
  std::vector<Eigen::Vector3d> p = resample(out.clearance_path.points, opt.spacing_mm);
  smooth_interior(p, opt.clearance_path_smoothing);
  return p;
}

// The first guess without landmarks.midline: the clearance path when asked for and possible, else the march, else
// the chord; out.first_guess says which, out.message why a preferred one was not used.
std::vector<Eigen::Vector3d> first_guess(const EmbreeScene& scene, Fan& fan, const Landmarks& lm,
                                         const MidlineEstimateOptions& opt, const SectionCentre& section_centre,
                                         const std::optional<Eigen::Vector3d>& sym, MidlineEstimate& out) {
  if (opt.first_guess == MidlineFirstGuess::clearance_path) {
    if (sym) {
      std::vector<Eigen::Vector3d> p = clearance_guess(scene, lm, opt, *sym, out);
      if (p.size() >= 3) {
        out.first_guess = "clearance_path";
        return p;
      }
      out.message += "no clearance path: " + out.clearance_path.message + "; marched instead. ";
    } else {
      out.message += "no clearance path without a mid-sagittal plane; marched instead. ";
    }
  }
  std::vector<Eigen::Vector3d> guess = track(fan, lm, opt, out.tracking_steps, section_centre, sym);
  if (guess.size() >= 3) {
    out.first_guess = "march";
    return guess;
  }
  // The chord runs through the tongue in a bent tract: automatic takes the clearance path before it.
  if (opt.first_guess == MidlineFirstGuess::automatic && sym) {
    std::vector<Eigen::Vector3d> p = clearance_guess(scene, lm, opt, *sym, out);
    if (p.size() >= 3) {
      out.first_guess = "clearance_path";
      out.message += "the march from the glottis did not reach the lips; started from the clearance path. ";
      return p;
    }
  }
  out.first_guess = "chord";
  out.message += "the march from the glottis did not reach the lips; started from the straight line. ";
  return {lm.glottis, lm.lips};
}

// The centring iterations from `poly`; out.midline, converged, the length check and the message.
void iterate(Fan& fan, const Landmarks& lm, const MidlineEstimateOptions& opt, const SectionCentre& section_centre,
             const std::optional<Eigen::Vector3d>& sym, std::vector<Eigen::Vector3d> poly, MidlineEstimate& out) {
  out.first_guess_points = resample(poly, opt.spacing_mm);
  for (int it = 1; it <= opt.max_iterations; ++it)
    if (centring_iteration(fan, lm, opt, section_centre, sym, it, poly, out)) {
      out.converged = true;
      break;
    }
  out.midline = resample(poly, opt.spacing_mm);
  const bool settled = out.converged;
  check_length(lm, opt, out);
  if (!settled) {
    std::ostringstream m;
    m << "not converged after " << out.iterations << " iterations: last change " << out.change.back()
      << " mm > tolerance " << opt.tolerance_mm << " mm";
    out.message += m.str();
  }
}

// first_guess automatic: the estimate from the march failed (it wandered: too long, or never settled); start again
// from the clearance path, and keep that estimate when it converges. The message records both.
void restart_from_clearance_path(const EmbreeScene& scene, Fan& fan, const Landmarks& lm,
                                 const MidlineEstimateOptions& opt, const SectionCentre& section_centre,
                                 const Eigen::Vector3d& sym, MidlineEstimate& out) {
  MidlineEstimate retry;
  retry.symmetry = out.symmetry;
  retry.tracking_steps = out.tracking_steps;
  std::vector<Eigen::Vector3d> poly = clearance_guess(scene, lm, opt, sym, retry);
  if (poly.size() < 3) {
    out.clearance_path = retry.clearance_path;
    out.message += "; no clearance path to restart from: " + retry.clearance_path.message;
    return;
  }
  retry.first_guess = "clearance_path";
  iterate(fan, lm, opt, section_centre, sym, poly, retry);
  if (!retry.converged) {
    out.clearance_path = retry.clearance_path;
    out.message += "; restarted from the clearance path, which did not converge either: " + retry.message;
    return;
  }
  retry.message = "the estimate from the march did not converge (" + out.message +
                  "); restarted from the clearance path. " + retry.message;
  out = std::move(retry);
}

}  // namespace

MidlineEstimate estimate_midline(const EmbreeScene& scene, const Landmarks& lm, const MidlineEstimateOptions& opt) {
  return estimate_midline(scene, lm, opt, SectionCentre{});
}

MidlineEstimate estimate_midline(const EmbreeScene& scene, const Landmarks& lm, const MidlineEstimateOptions& opt,
                                 const SectionCentre& section_centre) {
  const auto t0 = std::chrono::steady_clock::now();
  validate_midline_input(scene, lm, opt);
  std::vector<Eigen::Vector3d> poly = starting_polyline(lm);
  MidlineEstimate out;
  const std::optional<Eigen::Vector3d> sym = symmetry_normal(scene, lm, opt, poly, out);
  Fan fan(scene, opt);
  if (poly.size() == 2)
    poly = first_guess(scene, fan, lm, opt, section_centre, sym, out);
  else
    out.first_guess = "landmarks.midline";
  iterate(fan, lm, opt, section_centre, sym, poly, out);
  // (After "chord" the clearance path has already been tried and failed: no restart.)
  if (!out.converged && opt.first_guess == MidlineFirstGuess::automatic && sym && out.first_guess == "march")
    restart_from_clearance_path(scene, fan, lm, opt, section_centre, *sym, out);
  out.rays_cast = fan.rays_cast;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace vtrecon
