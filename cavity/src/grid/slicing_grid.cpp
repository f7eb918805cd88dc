#include <vtrecon/cavity/slicing_grid.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vtrecon/error.hpp>

#include "grid/vector_text.hpp"

namespace vtrecon {

namespace {

using detail::finite;
using detail::str;

// Point at arc length s along a polyline with cumulative lengths `cum`.
Eigen::Vector3d at_length(const std::vector<Eigen::Vector3d>& p, const std::vector<double>& cum, double s) {
  s = std::clamp(s, 0.0, cum.back());
  const auto it = std::upper_bound(cum.begin(), cum.end(), s);
  size_t i = static_cast<size_t>(std::max<long>(0, (it - cum.begin()) - 1));
  if (i + 1 >= p.size()) return p.back();
  const double len = cum[i + 1] - cum[i];
  const double w = len > 0 ? (s - cum[i]) / len : 0.0;
  return p[i] + w * (p[i + 1] - p[i]);
}

std::vector<double> cumulative(const std::vector<Eigen::Vector3d>& p) {
  std::vector<double> cum(p.size(), 0.0);
  for (size_t i = 1; i < p.size(); ++i) cum[i] = cum[i - 1] + (p[i] - p[i - 1]).norm();
  return cum;
}

}  // namespace

std::string grid_part_name(GridPart part) {
  switch (part) {
    case GridPart::pharynx: return "pharynx";
    case GridPart::fan: return "fan";
    case GridPart::oral: return "oral";
    case GridPart::midline: return "midline";
  }
  return "midline";
}

SlicingGrid semi_polar_grid(const Landmarks& lm, const SemiPolarGridOptions& opt) {
  const Eigen::Vector3d G = lm.glottis, L = lm.lips;
  if (!finite(G) || !finite(L)) throw InputError("semi_polar_grid: landmarks.glottis and landmarks.lips must be finite");
  if ((L - G).norm() < 1e-6) throw InputError("semi_polar_grid: landmarks.glottis and landmarks.lips coincide at " + str(G));
  if (!(opt.spacing_mm > 0.0) || !std::isfinite(opt.spacing_mm))
    throw InputError("semi_polar_grid: spacing_mm must be a positive number, got " + std::to_string(opt.spacing_mm));
  if (!(opt.bend_radius_mm > 0.0)) throw InputError("semi_polar_grid: bend_radius_mm must be > 0");

  Eigen::Vector3d p = opt.pharynx_direction, o = opt.oral_direction;
  if (p.norm() == 0.0 || o.norm() == 0.0) {
    if (lm.midline.size() < 2)
      throw InputError("semi_polar_grid: needs pharynx_direction and oral_direction, or a landmarks.midline polyline "
                       "to take them from (neither was given)");
    const std::vector<double> cum = cumulative(lm.midline);
    const double dl = std::min(opt.direction_length_mm, 0.5 * cum.back());
    if (p.norm() == 0.0) p = at_length(lm.midline, cum, dl) - lm.midline.front();
    if (o.norm() == 0.0) o = lm.midline.back() - at_length(lm.midline, cum, cum.back() - dl);
  }
  if (!finite(p) || !finite(o) || p.norm() == 0.0 || o.norm() == 0.0)
    throw InputError("semi_polar_grid: pharynx_direction and oral_direction must be finite non-zero vectors");
  p.normalize();
  o.normalize();

  SlicingGrid grid;
  const double h = opt.spacing_mm;
  const double turn = std::acos(std::clamp(p.dot(o), -1.0, 1.0));
  if (turn > M_PI - 1e-3) throw InputError("semi_polar_grid: oral_direction points back down the pharynx");

  auto add = [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& n, const Eigen::Vector3d& lateral, GridPart part) {
    GridPlane gp;
    gp.plane = Plane::from_normal(origin, n, lateral);
    gp.part = part;
    if (!grid.planes.empty()) gp.s = grid.planes.back().s + (origin - grid.planes.back().plane.origin).norm();
    grid.planes.push_back(gp);
  };

  if (turn < 1e-3) {
    // No bend: parallel planes from the glottis to the lips' level.
    const Eigen::Vector3d lateral = opt.lateral_hint.norm() > 0 ? opt.lateral_hint : p.unitOrthogonal();
    const double len = (L - G).dot(p);
    if (len <= 0) throw InputError("semi_polar_grid: landmarks.lips lie below the glottis along pharynx_direction");
    const int n = std::max(1, static_cast<int>(std::lround(len / h)));
    for (int k = 0; k <= n; ++k) add(G + (len * k / n) * p, p, lateral, GridPart::pharynx);
    grid.fan_axis = lateral.normalized();
    grid.length = len;
    grid.note = "pharynx and oral directions are parallel: parallel planes only";
    return grid;
  }

  const Eigen::Vector3d a = p.cross(o).normalized();  // lateral: the fan axis direction
  // Corner K of the tract: closest approach of the pharynx line (G + s p) and the oral line (L - t o).
  const double b = p.dot(o);
  const Eigen::Vector3d w = G - L;
  const double denom = 1.0 - b * b;
  const double sK = (b * o.dot(w) - p.dot(w)) / denom;  // along p from G
  const double tK = (o.dot(w) - b * p.dot(w)) / denom;  // so that L + tK * o is the closest point: tK <= 0
  const double oral_len = -tK;
  if (sK <= 0.0)
    throw InputError("semi_polar_grid: the oral line through landmarks.lips meets the pharynx line below the "
                     "glottis: check pharynx_direction/oral_direction");
  if (oral_len <= 0.0)
    throw InputError("semi_polar_grid: landmarks.lips lie behind the bend along oral_direction: check oral_direction");
  const Eigen::Vector3d K1 = G + sK * p, K2 = L + tK * o;
  const Eigen::Vector3d K = 0.5 * (K1 + K2);

  const double tan_half = std::tan(0.5 * turn);
  double rho = opt.bend_radius_mm;
  const double fit = std::min(sK, oral_len) / tan_half;
  if (rho > fit) {
    grid.note = "bend_radius reduced from " + std::to_string(rho) + " to " + std::to_string(fit) +
                " mm to fit between the landmarks";
    rho = fit;
  }
  const double T = rho * tan_half;
  const Eigen::Vector3d T1 = K - T * p, T2 = K + T * o;
  const Eigen::Vector3d inward = (o - b * p).normalized();  // towards the inside of the bend, normal to p
  const Eigen::Vector3d C = T1 + rho * inward;
  grid.fan_center = C;
  grid.fan_axis = a;
  grid.bend_radius = rho;

  // Pharynx: G .. T1 (exclusive: T1 is the first fan plane).
  const double len1 = (T1 - G).dot(p);
  if (len1 > 1e-9) {
    const int n1 = std::max(1, static_cast<int>(std::lround(len1 / h)));
    for (int k = 0; k < n1; ++k) add(G + (len1 * k / n1) * p, p, a, GridPart::pharynx);
  }
  // Fan: planes through the axis (C, a), rotating the normal from p to o.
  const int n2 = std::max(1, static_cast<int>(std::lround(rho * turn / h)));
  for (int j = 0; j < n2; ++j) {
    const Eigen::AngleAxisd R(turn * j / n2, a);
    add(C + rho * (R * (-inward)), R * p, a, GridPart::fan);
  }
  // Oral: T2 .. L (inclusive).
  const double len3 = (L - T2).dot(o);
  const int n3 = std::max(1, static_cast<int>(std::lround(std::max(0.0, len3) / h)));
  for (int k = 0; k <= n3; ++k) add(T2 + (std::max(0.0, len3) * k / n3) * o, o, a, GridPart::oral);
  grid.length = grid.planes.back().s;
  return grid;
}

// The normal of the plane the polyline lies in, signed along chord x first tangent: a frame fixed to the curve, so
// the planes' in-plane axes (and the lattices and ray fans laid on them) turn with the scene. Zero for a polyline
// without such a plane (straight, or its bend too shallow to fix a normal), which falls back to any orthogonal axis.
Eigen::Vector3d midline_lateral_axis(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : pts) C += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  const Eigen::Vector3d side = (pts.back() - pts.front()).cross(pts[1] - pts[0]);
  // The in-plane spread must dominate the out-of-plane one, and the first tangent must leave the chord.
  if (!(ev(1) > 100.0 * ev(0)) || side.norm() < 1e-3 * (pts.back() - pts.front()).norm() * (pts[1] - pts[0]).norm())
    return Eigen::Vector3d::Zero();
  Eigen::Vector3d n = es.eigenvectors().col(0);
  return n.dot(side) < 0 ? Eigen::Vector3d(-n) : n;
}

SlicingGrid planes_along_midline(const std::vector<Eigen::Vector3d>& midline, const MidlinePlanesOptions& opt) {
  if (!(opt.spacing_mm > 0.0) || !std::isfinite(opt.spacing_mm))
    throw InputError("planes_along_midline: spacing_mm must be a positive number, got " +
                     std::to_string(opt.spacing_mm));
  std::vector<Eigen::Vector3d> pts;
  for (size_t i = 0; i < midline.size(); ++i) {
    if (!finite(midline[i])) throw InputError("planes_along_midline: midline point " + std::to_string(i) + " is not finite");
    if (pts.empty() || (midline[i] - pts.back()).norm() > 1e-9) pts.push_back(midline[i]);
  }
  if (pts.size() < 2) throw InputError("planes_along_midline: the midline needs at least 2 distinct points");
  const std::vector<double> cum = cumulative(pts);
  const double total = cum.back();
  const int n = std::max(1, static_cast<int>(std::lround(total / opt.spacing_mm)));
  const double step = total / n;
  SlicingGrid grid;
  grid.length = total;
  Eigen::Vector3d u = opt.u_hint.norm() > 0 ? opt.u_hint : midline_lateral_axis(pts);
  for (int k = 0; k <= n; ++k) {
    const double s = step * k;
    const Eigen::Vector3d c = at_length(pts, cum, s);
    // Central differences inside; second-order one-sided ones at the ends (a plain one-sided difference tilts the
    // end planes by half the turning angle of one spacing).
    Eigen::Vector3d t = at_length(pts, cum, s + step) - at_length(pts, cum, s - step);
    if (n >= 2 && k == 0) t = -3.0 * c + 4.0 * at_length(pts, cum, step) - at_length(pts, cum, 2 * step);
    if (n >= 2 && k == n) t = 3.0 * c - 4.0 * at_length(pts, cum, s - step) + at_length(pts, cum, s - 2 * step);
    if (u.norm() == 0.0) u = t.unitOrthogonal();
    GridPlane gp;
    // The previous plane's u, projected into this plane, is the parallel transport of the frame: no twist.
    gp.plane = Plane::from_normal(c, t, u);
    gp.s = s;
    gp.part = GridPart::midline;
    u = gp.plane.u;
    grid.planes.push_back(gp);
  }
  return grid;
}

GridCheck check_grid(const SlicingGrid& grid, double radius) {
  if (!(radius > 0.0)) throw InputError("check_grid: radius must be > 0 mm");
  GridCheck c;
  c.min_distance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < grid.planes.size(); ++i) {
    const Plane& A = grid.planes[i].plane;
    const Plane& B = grid.planes[i + 1].plane;
    if (A.normal.dot(B.origin - A.origin) <= 0.0) c.backwards.push_back(static_cast<int>(i + 1));
    const double sin_angle = A.normal.cross(B.normal).norm();
    // In plane A the signed distance to plane B grows at rate sin(angle) across their common line, so the in-plane
    // distance from A's midline point to the line is |dist_B(A.origin)| / sin(angle), and likewise for B.
    double d = std::numeric_limits<double>::infinity();
    if (sin_angle > 1e-12) {
      d = std::min(std::abs(B.signed_distance(A.origin)), std::abs(A.signed_distance(B.origin))) / sin_angle;
    } else if (std::abs(A.signed_distance(B.origin)) < 1e-9) {
      d = 0.0;  // the same plane twice
    }
    if (d < c.min_distance) {
      c.min_distance = d;
      c.worst_pair = static_cast<int>(i);
    }
    if (d < radius) c.crossings.push_back({static_cast<int>(i), d});
  }
  c.ok = c.crossings.empty() && c.backwards.empty();
  return c;
}

}  // namespace vtrecon
