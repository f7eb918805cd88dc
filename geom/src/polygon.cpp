#include <vtrecon/geom/polygon.hpp>

#include <cmath>

namespace vtrecon {

double signed_area(const Ring2& r) {
  double a = 0.0;
  const size_t n = r.size();
  for (size_t i = 0; i < n; ++i) {
    const Point2& p = r[i];
    const Point2& q = r[(i + 1) % n];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

double area(const PolygonWithHoles2& poly) {
  double a = std::abs(signed_area(poly.outer));
  for (const Ring2& h : poly.holes) a -= std::abs(signed_area(h));
  return a;
}

double perimeter(const Ring2& r) {
  double l = 0.0;
  for (size_t i = 0; i < r.size(); ++i) l += (r[(i + 1) % r.size()] - r[i]).norm();
  return l;
}

static void ring_moments(const Ring2& r, double& a, Point2& m) {
  // a: signed area, m: first moment (integral of x, y over the ring's signed region)
  a = 0.0;
  m.setZero();
  const size_t n = r.size();
  for (size_t i = 0; i < n; ++i) {
    const Point2& p = r[i];
    const Point2& q = r[(i + 1) % n];
    const double c = p.x() * q.y() - q.x() * p.y();
    a += 0.5 * c;
    m += (p + q) * c / 6.0;
  }
}

Point2 centroid(const PolygonWithHoles2& poly) {
  double a, at = 0.0;
  Point2 m, mt = Point2::Zero();
  ring_moments(poly.outer, a, m);
  const double s = a < 0 ? -1.0 : 1.0;  // normalise orientation
  at += s * a;
  mt += s * m;
  for (const Ring2& h : poly.holes) {
    ring_moments(h, a, m);
    const double sh = a < 0 ? 1.0 : -1.0;  // holes subtract
    at += sh * a;
    mt += sh * m;
  }
  if (std::abs(at) < 1e-300) return poly.outer.empty() ? Point2::Zero() : poly.outer.front();
  return mt / at;
}

bool contains(const Ring2& r, const Point2& p) {
  bool in = false;
  const size_t n = r.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2& a = r[i];
    const Point2& b = r[j];
    if (((a.y() > p.y()) != (b.y() > p.y())) &&
        (p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()))
      in = !in;
  }
  return in;
}

bool contains(const PolygonWithHoles2& polygon, const Point2& p) {
  if (!contains(polygon.outer, p)) return false;
  for (const Ring2& h : polygon.holes)
    if (contains(h, p)) return false;
  return true;
}

}  // namespace vtrecon
