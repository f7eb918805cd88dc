#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/tet_quality.hpp>

namespace vtrecon {
namespace {

// Value at fraction q of the sorted sample (nearest rank), 0 for an empty sample.
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::floor(q * static_cast<double>(v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

void validate(const TetMesh& m) {
  const int n = m.num_nodes();
  if (!m.V.allFinite()) throw InputError("tet_quality: mesh '" + m.name + "' has non-finite node coordinates");
  for (int t = 0; t < m.num_tets(); ++t)
    for (int k = 0; k < 4; ++k)
      if (m.T(t, k) < 0 || m.T(t, k) >= n)
        throw InputError("tet_quality: mesh '" + m.name + "': tetrahedron " + std::to_string(t) + " uses node " +
                         std::to_string(m.T(t, k)) + ", expected an index in [0, " + std::to_string(n) + ")");
  for (int f = 0; f < m.num_boundary_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.B(f, k) < 0 || m.B(f, k) >= n)
        throw InputError("tet_quality: mesh '" + m.name + "': boundary triangle " + std::to_string(f) +
                         " uses node " + std::to_string(m.B(f, k)) + ", expected an index in [0, " +
                         std::to_string(n) + ")");
  if (m.boundary_labels.size() != 0 && m.boundary_labels.size() != m.B.rows())
    throw InputError("tet_quality: mesh '" + m.name + "' has " + std::to_string(m.boundary_labels.size()) +
                     " boundary labels for " + std::to_string(m.B.rows()) + " boundary triangles");
}

}  // namespace

TetQuality tet_quality(const TetMesh& m, const TetQualityOptions& options) {
  validate(m);
  TetQuality q;
  q.nodes = m.num_nodes();
  q.tets = m.num_tets();
  q.boundary_faces = m.num_boundary_faces();
  q.sliver_angle_deg = options.sliver_angle_deg;
  const double rad = 180.0 / M_PI;
  std::vector<double> re, dmin, dmax, ar;
  re.reserve(q.tets);
  dmin.reserve(q.tets);
  dmax.reserve(q.tets);
  ar.reserve(q.tets);
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (int t = 0; t < q.tets; ++t) {
    Eigen::Vector3d p[4];
    for (int k = 0; k < 4; ++k) p[k] = m.V.row(m.T(t, k)).transpose();
    if (m.subdomains.size() == m.T.rows()) ++q.tets_per_subdomain[m.subdomains[t]];
    const Eigen::Vector3d a = p[1] - p[0], b = p[2] - p[0], c = p[3] - p[0];
    const double six_v = a.cross(b).dot(c);
    q.volume_mm3 += six_v / 6.0;
    if (!(six_v > 0)) {
      ++q.inverted;
      // A flat element has no meaningful angles or radius; it counts as the worst possible element.
      re.push_back(INFINITY);
      dmin.push_back(0);
      dmax.push_back(180);
      ar.push_back(INFINITY);
      continue;
    }
    double lmin = INFINITY, lmax = 0;
    for (const auto& e : kEdges) {
      const double l = (p[e[1]] - p[e[0]]).norm();
      lmin = std::min(lmin, l);
      lmax = std::max(lmax, l);
    }
    // Circumradius from |a|^2 (b x c) + |b|^2 (c x a) + |c|^2 (a x b) = 2 (6V) * (circumcentre - p0).
    const Eigen::Vector3d cc = (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) +
                                c.squaredNorm() * a.cross(b)) / (2.0 * six_v);
    re.push_back(cc.norm() / lmin);
    // Face normals (outward) give the dihedral angle at the edge two faces share: pi - angle(n_i, n_j).
    static constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    Eigen::Vector3d n[4];
    double area_sum = 0;
    for (int f = 0; f < 4; ++f) {
      const Eigen::Vector3d nn =
          (p[kFaces[f][1]] - p[kFaces[f][0]]).cross(p[kFaces[f][2]] - p[kFaces[f][0]]);
      area_sum += 0.5 * nn.norm();
      n[f] = nn.normalized();
    }
    double lo = 180, hi = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double d = 180.0 - std::acos(std::clamp(n[i].dot(n[j]), -1.0, 1.0)) * rad;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
    dmin.push_back(lo);
    dmax.push_back(hi);
    if (lo < options.sliver_angle_deg) ++q.slivers;
    const double inradius = 3.0 * (six_v / 6.0) / area_sum;
    ar.push_back(lmax / (2.0 * std::sqrt(6.0) * inradius));
  }
  if (q.tets > 0) {
    q.radius_edge_max = *std::max_element(re.begin(), re.end());
    q.radius_edge_p99 = quantile(re, 0.99);
    q.radius_edge_median = quantile(re, 0.5);
    q.min_dihedral_min_deg = *std::min_element(dmin.begin(), dmin.end());
    q.min_dihedral_p1_deg = quantile(dmin, 0.01);
    q.min_dihedral_median_deg = quantile(dmin, 0.5);
    q.max_dihedral_max_deg = *std::max_element(dmax.begin(), dmax.end());
    q.max_dihedral_p99_deg = quantile(dmax, 0.99);
    q.max_dihedral_median_deg = quantile(dmax, 0.5);
    q.aspect_ratio_max = *std::max_element(ar.begin(), ar.end());
    q.aspect_ratio_p99 = quantile(ar, 0.99);
    q.aspect_ratio_median = quantile(ar, 0.5);
  }
  for (int f = 0; f < q.boundary_faces; ++f) {
    const int label = m.boundary_labels.size() == m.B.rows() ? m.boundary_labels[f] : surface_label::unknown;
    ++q.boundary_faces_per_label[label];
    const Eigen::Vector3d a = m.V.row(m.B(f, 0)), b = m.V.row(m.B(f, 1)), c = m.V.row(m.B(f, 2));
    q.boundary_area_per_label[label] += 0.5 * (b - a).cross(c - a).norm();
  }
  return q;
}

nlohmann::json to_json(const TetQuality& q) {
  // JSON has no infinity: an inverted element makes the unbounded measures null.
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json boundary = nlohmann::json::array();
  for (const auto& [label, count] : q.boundary_faces_per_label)
    boundary.push_back({{"label", label},
                        {"name", surface_label_name(label)},
                        {"faces", count},
                        {"area_mm2", q.boundary_area_per_label.at(label)}});
  nlohmann::json sub = nlohmann::json::array();
  for (const auto& [id, count] : q.tets_per_subdomain) sub.push_back({{"subdomain", id}, {"tets", count}});
  return {{"nodes", q.nodes},
          {"tets", q.tets},
          {"boundary_faces", q.boundary_faces},
          {"volume_mm3", q.volume_mm3},
          {"radius_edge_ratio", {{"median", num(q.radius_edge_median)}, {"p99", num(q.radius_edge_p99)},
                                 {"max", num(q.radius_edge_max)}}},
          {"min_dihedral_deg", {{"min", q.min_dihedral_min_deg}, {"p1", q.min_dihedral_p1_deg},
                                {"median", q.min_dihedral_median_deg}}},
          {"max_dihedral_deg", {{"median", q.max_dihedral_median_deg}, {"p99", q.max_dihedral_p99_deg},
                                {"max", q.max_dihedral_max_deg}}},
          {"aspect_ratio", {{"median", num(q.aspect_ratio_median)}, {"p99", num(q.aspect_ratio_p99)},
                            {"max", num(q.aspect_ratio_max)}}},
          {"slivers", q.slivers},
          {"sliver_angle_deg", q.sliver_angle_deg},
          {"inverted", q.inverted},
          {"boundary", boundary},
          {"subdomains", sub}};
}

}  // namespace vtrecon
