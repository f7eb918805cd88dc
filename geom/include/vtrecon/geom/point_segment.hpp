#pragma once
// Point to segment: the closest point of segment [a, b] to p, in 2D or 3D (any fixed-size Eigen vector). One home
// for it (issue 14); the arithmetic is the one every former copy used, so replacing a copy changes no result.
#include <Eigen/Core>
#include <algorithm>

namespace vtrecon {

// Parameter t in [0, 1] of the closest point a + t (b - a); 0 for a degenerate segment (a == b).
template <class Vec>
double closest_segment_parameter(const Vec& p, const Vec& a, const Vec& b) {
  const Vec d = b - a;
  const double l2 = d.squaredNorm();
  return l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
}

template <class Vec>
Vec closest_point_on_segment(const Vec& p, const Vec& a, const Vec& b, double* param = nullptr) {
  const double t = closest_segment_parameter(p, a, b);
  if (param) *param = t;
  return a + t * (b - a);
}

template <class Vec>
double point_segment_distance(const Vec& p, const Vec& a, const Vec& b, double* param = nullptr) {
  const Vec d = b - a;
  const double t = closest_segment_parameter(p, a, b);
  if (param) *param = t;
  return (a + t * d - p).norm();
}

}  // namespace vtrecon
