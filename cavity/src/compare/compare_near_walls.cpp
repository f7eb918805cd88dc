#include <vtrecon/cavity/compare_near_walls.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>

namespace vtrecon {
namespace {

EmbreeScene scene_of(const TriMesh& m) {
  const MeshView v{m.V.data(), m.num_vertices(), m.F.data(), m.num_faces()};
  return EmbreeScene(std::span<const MeshView>(&v, 1));
}

Eigen::Vector3d corner(const TriMesh& m, int f, int k) { return m.V.row(m.F(f, k)).transpose(); }

// Area-weighted random points on a mesh (fixed seed): row-major TriMesh, so V.row() is one vertex.
std::vector<Eigen::Vector3d> sample(const TriMesh& m, const NearWallOptions& o) {
  std::vector<double> cum(m.num_faces() + 1, 0.0);
  for (int f = 0; f < m.num_faces(); ++f)
    cum[f + 1] = cum[f] + 0.5 * (corner(m, f, 1) - corner(m, f, 0)).cross(corner(m, f, 2) - corner(m, f, 0)).norm();
  const double area = cum.back();
  const int n = std::clamp(static_cast<int>(std::ceil(area * o.samples_per_mm2)), 1000, o.max_samples);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double t = U(rng) * area;
    const int f = std::clamp(static_cast<int>(std::upper_bound(cum.begin(), cum.end(), t) - cum.begin()) - 1, 0,
                             m.num_faces() - 1);
    double a = U(rng), b = U(rng);
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    out.push_back(corner(m, f, 0) + a * (corner(m, f, 1) - corner(m, f, 0)) + b * (corner(m, f, 2) - corner(m, f, 0)));
  }
  return out;
}

DistanceStats stats(std::vector<double> d) {
  DistanceStats s;
  s.samples = static_cast<int>(d.size());
  if (d.empty()) return s;
  double sum = 0, sq = 0;
  for (double x : d) {
    sum += x;
    sq += x * x;
  }
  s.mean = sum / d.size();
  s.rms = std::sqrt(sq / d.size());
  std::sort(d.begin(), d.end());
  s.p95 = d[std::min(d.size() - 1, static_cast<size_t>(std::floor(0.95 * (d.size() - 1) + 0.5)))];
  s.max = d.back();
  return s;
}

// Distances from the samples of `from` that lie within `near` of an articulator to the surface `to`.
std::vector<double> near_distances(const std::vector<Eigen::Vector3d>& from, const EmbreeScene& to,
                                   const EmbreeScene& articulators, double near, int& kept) {
  std::vector<double> d;
  kept = 0;
  for (const Eigen::Vector3d& p : from) {
    if (!(articulators.closest_point(p, near).distance <= near)) continue;
    ++kept;
    d.push_back(to.closest_point(p).distance);
  }
  return d;
}

double tri_area(const TriMesh& m, int f) {
  return 0.5 * (corner(m, f, 1) - corner(m, f, 0)).cross(corner(m, f, 2) - corner(m, f, 0)).norm();
}

}  // namespace

NearWallComparison compare_near_walls(const TriMesh& rec, const TriMesh& ref, const EmbreeScene& art,
                                      const NearWallOptions& o) {
  if (rec.num_faces() == 0 || ref.num_faces() == 0)
    throw InputError("compare_near_walls: the reconstruction and the reference must both have faces");
  if (!(o.near_mm > 0) || !(o.samples_per_mm2 > 0) || o.max_samples < 1000)
    throw InputError("compare_near_walls: near and samples_per_mm2 must be positive, max_samples >= 1000");
  const EmbreeScene rec_scene = scene_of(rec), ref_scene = scene_of(ref);
  NearWallComparison c;
  const std::vector<Eigen::Vector3d> ref_samples = sample(ref, o), rec_samples = sample(rec, o);
  int kept = 0;
  c.reference_to_reconstruction = stats(near_distances(ref_samples, rec_scene, art, o.near_mm, kept));
  c.reference_fraction_near = double(kept) / double(ref_samples.size());
  c.reconstruction_to_reference = stats(near_distances(rec_samples, ref_scene, art, o.near_mm, kept));
  return c;
}

WallFractions wall_fractions(const TriMesh& m) {
  WallFractions w;
  for (int f = 0; f < m.num_faces(); ++f) {
    const double a = tri_area(m, f);
    w.area_mm2 += a;
    const int l = m.has_labels() ? m.labels[f] : surface_label::unknown;
    if (surface_label::is_wall(l)) w.wall_mm2 += a;
    else if (l == surface_label::bridge) w.bridge_mm2 += a;
    else if (l == surface_label::inlet || l == surface_label::outlet || l == surface_label::cap) w.cap_mm2 += a;
  }
  const double side = w.wall_mm2 + w.bridge_mm2;
  w.wall_fraction = side > 0 ? w.wall_mm2 / side : 0.0;
  return w;
}

nlohmann::json to_json(const NearWallComparison& c) {
  auto st = [](const DistanceStats& s) {
    return nlohmann::json{{"samples", s.samples}, {"mean_mm", s.mean}, {"rms_mm", s.rms}, {"p95_mm", s.p95},
                          {"max_mm", s.max}};
  };
  return {{"reference_to_reconstruction", st(c.reference_to_reconstruction)},
          {"reconstruction_to_reference", st(c.reconstruction_to_reference)},
          {"reference_fraction_near", c.reference_fraction_near}};
}

nlohmann::json to_json(const WallFractions& f) {
  return {{"area_mm2", f.area_mm2}, {"wall_mm2", f.wall_mm2}, {"bridge_mm2", f.bridge_mm2}, {"cap_mm2", f.cap_mm2},
          {"wall_fraction", f.wall_fraction}};
}

}  // namespace vtrecon
