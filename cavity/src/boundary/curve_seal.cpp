#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vtrecon/cavity/curve_seal.hpp>
#include <vtrecon/error.hpp>

namespace vtrecon {
namespace {

constexpr double kPi = 3.14159265358979323846;

double cross(const Point2& u, const Point2& v) { return u.x() * v.y() - u.y() * v.x(); }

Point2 rotate(const Point2& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// Where a point on a wall chain lies: segment index (from points[segment]) and parameter along it.
struct ChainPlace {
  int chain = -1, segment = -1;
  double t = 0.0, distance = std::numeric_limits<double>::infinity();
};

ChainPlace locate(const PlaneSlice& walls, const Point2& p) {
  ChainPlace best;
  for (int c = 0; c < static_cast<int>(walls.chains.size()); ++c) {
    const auto& pts = walls.chains[c].points;
    const int n = static_cast<int>(pts.size());
    const int m = walls.chains[c].closed ? n : n - 1;
    for (int i = 0; i < m; ++i) {
      const Point2 a = pts[i], d = pts[(i + 1) % n] - a;
      const double l2 = d.squaredNorm();
      const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
      const double dist = (a + t * d - p).norm();
      if (dist < best.distance) best = {c, i, t, dist};
    }
  }
  return best;
}

// The point `length` mm of arc from `at` along its chain, towards higher (dir > 0) or lower indices; nullopt where
// an open chain ends first.
std::optional<Point2> walk(const SlicePolyline& chain, const ChainPlace& at, int dir, double length) {
  const auto& pts = chain.points;
  const int n = static_cast<int>(pts.size());
  Point2 p = pts[at.segment] + at.t * (pts[(at.segment + 1) % n] - pts[at.segment]);
  int v = dir > 0 ? (at.segment + 1) % n : at.segment;
  double left = length;
  for (int step = 0; step <= n; ++step) {
    const double d = (pts[v] - p).norm();
    if (d >= left) return p + (pts[v] - p) * (left / d);
    left -= d;
    p = pts[v];
    if (!chain.closed && (dir > 0 ? v == n - 1 : v == 0)) return std::nullopt;
    v = dir > 0 ? (v + 1) % n : (v - 1 + n) % n;
  }
  return std::nullopt;
}

// The wall at one end of a seal: its direction there, continued past the end (pointing away from the wall behind
// it), and its curvature (1/mm, 0 for a straight wall), from the circle through the end and the wall points w and
// 2w behind it. The curvature is signed: positive where the wall turns towards the seal's far end.
struct WallEnd {
  Point2 tangent = Point2::Zero();
  double curvature = 0.0;
};

// Behind is the way along the wall that leads away from `other` (the seal's far end) and does not recede from the
// seed: at the corner where a wall ends at a window, the wall facing the lumen, not the window's side face (each
// term in [-1, 1]: the cosine to the chord, the change in the distance to the seed per w). nullopt where `end` is
// not on a wall or the wall is shorter than 2w.
std::optional<WallEnd> wall_end(const PlaneSlice& walls, const Point2& end, const Point2& other, const Point2& seed,
                                double w) {
  const ChainPlace at = locate(walls, end);
  // Seal ends lie on walls up to the rounding of how they were found (a ray's hit, a snapped neighbour's end); an
  // end farther off is on another seal, with no wall to follow.
  if (at.chain < 0 || at.distance > 0.05 * w) return std::nullopt;
  const Point2 e = (other - end).normalized();
  std::optional<Point2> p1, p2;
  double most_away = std::numeric_limits<double>::infinity();
  for (int dir : {+1, -1}) {
    const auto q1 = walk(walls.chains[at.chain], at, dir, w);
    const auto q2 = walk(walls.chains[at.chain], at, dir, 2.0 * w);
    if (!q1 || !q2) continue;
    const double away = (*q1 - end).normalized().dot(e) + ((*q1 - seed).norm() - (end - seed).norm()) / w;
    if (away < most_away) {
      most_away = away;
      p1 = q1;
      p2 = q2;
    }
  }
  if (!p1) return std::nullopt;
  const Point2 back = end - *p1;
  // Circumcentre of (end, p1, p2); a straight wall (collinear points) continues along its chord.
  const Point2 u = *p1 - end, v = *p2 - end;
  const double den = 2.0 * cross(u, v);
  if (std::abs(den) <= 1e-9 * u.norm() * v.norm()) return WallEnd{back.normalized(), 0.0};
  const Point2 centre = end + Point2(v.y() * u.squaredNorm() - u.y() * v.squaredNorm(),
                                     u.x() * v.squaredNorm() - v.x() * u.squaredNorm()) /
                                  den;
  const Point2 r = end - centre;
  Point2 t(-r.y(), r.x());
  t.normalize();
  if (t.dot(back) < 0) t = -t;
  // Turning towards the far end: the centre lies on the far end's side of the tangent line.
  const double side = cross(t, centre - end) * cross(t, other - end);
  return WallEnd{t, (side > 0 ? 1.0 : -1.0) / r.norm()};
}

// The angle (signed, from the chord direction e towards the tangent) the seal leaves this end at. It is the
// wall's tangent angle, but no more than the wall's own curvature supports: a circle of the wall's curvature
// through both ends meets the chord at asin(c * curvature / 2), which is the tangent angle itself on a round wall
// with a piece missing, and 0 on straight walls that flare out of an opening (their continuation runs away from
// the tract, not round it). Faded onto the chord as the angle nears max_angle.
double end_angle(const std::optional<WallEnd>& wall, const Point2& e, double c, double max_angle, double support) {
  if (!wall) return 0.0;
  const double a = std::atan2(cross(e, wall->tangent), e.dot(wall->tangent));
  double m = std::abs(a);
  if (support > 0) {
    const double supported = wall->curvature > 0 ? std::asin(std::min(1.0, 0.5 * c * wall->curvature)) : 0.0;
    m = std::min(m, supported / support);
  }
  const double full = 0.75 * max_angle;
  const double keep = m <= full ? 1.0 : m >= max_angle ? 0.0 : (max_angle - m) / (max_angle - full);
  return std::copysign(keep * m, a);
}

std::vector<Point2> bezier(const Point2& a, const Point2& b, double angle_a, double angle_b, double spacing) {
  const double c = (b - a).norm();
  const Point2 e = (b - a) / c;
  // Handles of a circular arc that makes angle alpha with its chord at this end: c / (3 cos^2(alpha / 2)).
  const Point2 pa = a + rotate(e, angle_a) * (c / (3.0 * std::pow(std::cos(0.5 * angle_a), 2)));
  const Point2 pb = b + rotate(-e, angle_b) * (c / (3.0 * std::pow(std::cos(0.5 * angle_b), 2)));
  if (angle_a == 0.0 && angle_b == 0.0) return {a, b};
  const int n = std::clamp(static_cast<int>(std::ceil(c / spacing)), 2, 512);
  std::vector<Point2> out(n + 1);
  for (int k = 0; k <= n; ++k) {
    const double t = double(k) / n, s = 1.0 - t;
    out[k] = s * s * s * a + 3 * s * s * t * pa + 3 * s * t * t * pb + t * t * t * b;
  }
  out.front() = a;
  out.back() = b;
  return out;
}

bool segments_cross(const Point2& p, const Point2& q, const Point2& a, const Point2& b, Point2& at) {
  const Point2 d = q - p, e = b - a;
  const double den = cross(d, e);
  if (std::abs(den) < 1e-300) return false;
  const Point2 w = a - p;
  const double t = cross(w, e) / den, u = cross(w, d) / den;
  if (t < 0 || t > 1 || u < 0 || u > 1) return false;
  at = p + t * d;
  return true;
}

double distance_to_polyline(const std::vector<Point2>& line, const Point2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Point2 d = line[i + 1] - line[i];
    const double l2 = d.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - line[i]).dot(d) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, (line[i] + t * d - p).norm());
  }
  return best;
}

// Whether the curve crosses a wall anywhere but at its own two ends.
bool crosses_walls(const PlaneSlice& walls, const std::vector<Point2>& curve) {
  Eigen::AlignedBox2d box;
  for (const Point2& p : curve) box.extend(p);
  const double c = (curve.back() - curve.front()).norm();
  const double tol = 1e-6 * (1.0 + c);
  for (const SlicePolyline& ch : walls.chains) {
    const int n = static_cast<int>(ch.points.size());
    const int m = ch.closed ? n : n - 1;
    for (int i = 0; i < m; ++i) {
      const Point2& a = ch.points[i];
      const Point2& b = ch.points[(i + 1) % n];
      Eigen::AlignedBox2d sb(a.cwiseMin(b), a.cwiseMax(b));
      if (!box.intersects(sb)) continue;
      for (size_t k = 0; k + 1 < curve.size(); ++k) {
        Point2 at;
        if (segments_cross(curve[k], curve[k + 1], a, b, at) && (at - curve.front()).norm() > tol &&
            (at - curve.back()).norm() > tol)
          return true;
      }
    }
  }
  return false;
}

}  // namespace

SealCurve curve_seal(const PlaneSlice& walls, const Point2& a, const Point2& b, const Point2& seed, double keep_clear,
                     const SealCurveOptions& o) {
  if (!(o.window > 0) || !(o.max_angle_deg > 0 && o.max_angle_deg < 90) || !(o.spacing_mm > 0) ||
      !(o.support >= 0 && o.support <= 1))
    throw InputError("seal.curve: window must be > 0, max_angle_deg in (0, 90), spacing_mm > 0 and support in [0, 1]");
  SealCurve out;
  out.points = {a, b};
  const double c = (b - a).norm();
  if (!o.enabled || !(c > 0)) return out;
  const double w = o.window * c, max_angle = o.max_angle_deg * kPi / 180.0;
  const Point2 e = (b - a) / c;
  const double angle_a = end_angle(wall_end(walls, a, b, seed, w), e, c, max_angle, o.support);
  const double angle_b = end_angle(wall_end(walls, b, a, seed, w), -e, c, max_angle, o.support);
  // A curve that would cross a wall or crowd the seed is flattened: half its angles, then the chord.
  for (double scale : {1.0, 0.5}) {
    std::vector<Point2> curve = bezier(a, b, scale * angle_a, scale * angle_b, o.spacing_mm);
    if (curve.size() == 2) break;
    if (crosses_walls(walls, curve) || distance_to_polyline(curve, seed) < keep_clear) continue;
    out.points = std::move(curve);
    for (const Point2& p : out.points) out.sagitta = std::max(out.sagitta, std::abs(cross(e, p - a)));
    break;
  }
  return out;
}

}  // namespace vtrecon
