#include <vtrecon/cavity/estimate_symmetry_plane.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <vtrecon/error.hpp>

namespace vtrecon {
namespace {

// Mean and median distance of the mirror images of `pts` about the plane (g, n) to the scene, each capped at `cap`
// (a vertex whose mirror image falls in open air far from everything counts as cap, not as infinity).
std::pair<double, double> mirror_error(const EmbreeScene& scene, const std::vector<Eigen::Vector3d>& pts,
                                       const Eigen::Vector3d& g, const Eigen::Vector3d& n, double cap) {
  std::vector<double> d;
  d.reserve(pts.size());
  double sum = 0;
  for (const Eigen::Vector3d& p : pts) {
    const Eigen::Vector3d m = p - 2.0 * (p - g).dot(n) * n;
    const double e = std::min(cap, scene.closest_point(m, cap).distance);
    d.push_back(e);
    sum += e;
  }
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return {sum / d.size(), d[d.size() / 2]};
}

}  // namespace

SymmetryPlane estimate_symmetry_plane(const EmbreeScene& scene, const Landmarks& lm, int samples) {
  const Eigen::Vector3d axis = lm.lips - lm.glottis;
  if (!(axis.norm() > 0) || !axis.allFinite())
    throw InputError("estimate_symmetry_plane: landmarks.glottis and landmarks.lips must be distinct and finite");
  std::vector<Eigen::Vector3d> pts;
  long total = 0;
  for (int g = 0; g < scene.num_geometries(); ++g) total += static_cast<long>(scene.vertices(g).size() / 3);
  if (total == 0) throw InputError("estimate_symmetry_plane: the scene has no vertices");
  const long stride = std::max<long>(1, total / std::max(1, samples));
  long k = 0;
  for (int g = 0; g < scene.num_geometries(); ++g) {
    const auto v = scene.vertices(g);
    for (size_t i = 0; i + 2 < v.size(); i += 3, ++k)
      if (k % stride == 0) pts.push_back({v[i], v[i + 1], v[i + 2]});
  }
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d e1 = a.unitOrthogonal(), e2 = a.cross(e1);
  const double cap = 0.05 * scene.bounds().diagonal().norm();
  auto normal = [&](double t) { return Eigen::Vector3d(std::cos(t) * e1 + std::sin(t) * e2); };
  double best_t = 0, best = std::numeric_limits<double>::infinity();
  const double deg = std::numbers::pi / 180.0;
  for (int i = 0; i < 90; ++i) {
    const double e = mirror_error(scene, pts, lm.glottis, normal(2 * i * deg), cap).first;
    if (e < best) {
      best = e;
      best_t = 2 * i * deg;
    }
  }
  const double coarse = best_t;
  for (int i = -20; i <= 20; ++i) {
    const double t = coarse + i * 0.1 * deg;
    const double e = mirror_error(scene, pts, lm.glottis, normal(t), cap).first;
    if (e < best) {
      best = e;
      best_t = t;
    }
  }
  SymmetryPlane out;
  out.normal = normal(best_t);
  const auto [mean, median] = mirror_error(scene, pts, lm.glottis, out.normal, cap);
  out.mean_error = mean;
  out.median_error = median;
  out.samples = static_cast<int>(pts.size());
  return out;
}

}  // namespace vtrecon
