#pragma once
// Internal to cavity/: input cleaning and small helpers shared by the tube and branching lofts.
#include <Eigen/Core>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <vtrecon/cavity/section.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon::detail {

// A contour ready for lofting: no repeated consecutive vertices, the requested orientation, one label per edge.
struct CleanRing {
  Ring2 pts;
  std::vector<int> labels;  // edge i -> i+1, edge labels of polygon.hpp (articulator index, kBridgeEdge, ...)
};

// Surface label of a face that came from a contour edge with this label.
inline int surface_label_of_edge(int edge_label) {
  if (edge_label >= 0) return surface_label::wall(edge_label);
  if (edge_label == kBridgeEdge) return surface_label::bridge;
  return surface_label::unknown;
}

inline CleanRing clean_ring(const Ring2& ring, const std::vector<int>& labels, bool ccw, const std::string& ctx) {
  if (!labels.empty() && labels.size() != ring.size())
    throw InputError(ctx + ": " + std::to_string(labels.size()) + " edge labels for " +
                     std::to_string(ring.size()) + " vertices; expected one label per edge or none");
  double scale = 0.0;
  for (const Point2& p : ring) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
      throw InputError(ctx + ": non-finite vertex coordinate; expected finite plane coordinates in mm");
    scale = std::max(scale, p.cwiseAbs().maxCoeff());
  }
  const double eps = 1e-9 * std::max(1.0, scale);
  CleanRing out;
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) {
    const int lab = labels.empty() ? kWindowEdge : labels[i];
    if (!out.pts.empty() && (ring[i] - out.pts.back()).norm() <= eps) {
      out.labels.back() = lab;  // the repeated vertex's outgoing edge continues the kept vertex
      continue;
    }
    out.pts.push_back(ring[i]);
    out.labels.push_back(lab);
  }
  while (out.pts.size() > 1 && (out.pts.back() - out.pts.front()).norm() <= eps) {
    out.pts.pop_back();
    out.labels.pop_back();
  }
  if (out.pts.size() < 3)
    throw InputError(ctx + ": contour has " + std::to_string(out.pts.size()) +
                     " distinct vertices; expected at least 3");
  const double a = signed_area(out.pts);
  if (std::abs(a) <= eps * eps)
    throw InputError(ctx + ": contour encloses no area; expected a polygon with positive area");
  if ((a > 0) != ccw) {
    // Reversing the vertex order maps edge i -> i+1 onto edge n-2-i of the reversed ring.
    const int m = static_cast<int>(out.pts.size());
    CleanRing r;
    r.pts.assign(out.pts.rbegin(), out.pts.rend());
    r.labels.resize(m);
    for (int k = 0; k < m; ++k) r.labels[k] = out.labels[((m - 2 - k) % m + m) % m];
    return r;
  }
  return out;
}

// +1 when the sections run along their plane normals, -1 when against; InputError when it changes.
inline int sequence_direction(std::span<const Eigen::Vector3d> centroids, std::span<const Plane> planes) {
  int dir = 0;
  for (size_t i = 0; i + 1 < centroids.size(); ++i) {
    const double d = 0.5 * (planes[i].normal + planes[i + 1].normal).dot(centroids[i + 1] - centroids[i]);
    const int s = d > 0 ? 1 : (d < 0 ? -1 : 0);
    if (s == 0)
      throw InputError("sections " + std::to_string(i) + " and " + std::to_string(i + 1) +
                       ": centroids lie in the same plane; expected sections ordered along their normals");
    if (dir == 0) dir = s;
    if (s != dir)
      throw InputError("sections " + std::to_string(i) + " and " + std::to_string(i + 1) +
                       ": the sequence reverses direction relative to the plane normals; expected sections "
                       "ordered from the glottis to the lips with consistently oriented normals");
  }
  return dir;
}

// Drops vertices no face uses (contours consumed by nothing, e.g. left-out polygons).
inline void compact_mesh(TriMesh& m) {
  std::vector<int> map(m.V.rows(), -1);
  int k = 0;
  for (int f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      if (map[m.F(f, c)] < 0) map[m.F(f, c)] = k++;
  if (k == m.V.rows()) return;
  MatrixX3d V(k, 3);
  for (int i = 0; i < m.V.rows(); ++i)
    if (map[i] >= 0) V.row(map[i]) = m.V.row(i);
  for (int f = 0; f < m.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) m.F(f, c) = map[m.F(f, c)];
  m.V = std::move(V);
}

}  // namespace vtrecon::detail
