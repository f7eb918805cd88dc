// Minimal-clearance path from the glottis to the lips in the mid-sagittal plane (see the header).
#include <vtrecon/cavity/trace_clearance_path.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/convex_hull_2.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <queue>

#include <vtrecon/error.hpp>

namespace vtrecon {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

void validate(const ClearancePathOptions& o, const Eigen::Vector3d& normal) {
  auto bad = [](const char* what) { throw InputError(std::string("trace_clearance_path: ") + what); };
  if (!(o.grid_step_mm > 0) || !std::isfinite(o.grid_step_mm)) bad("grid_step_mm must be a positive number");
  if (!(o.min_clearance_mm >= o.grid_step_mm) || !std::isfinite(o.min_clearance_mm))
    bad("min_clearance_mm must be at least grid_step_mm (a thinner wall band leaks between diagonal cells)");
  if (!(o.clearance_power >= 0) || !std::isfinite(o.clearance_power)) bad("clearance_power must be >= 0");
  if (!(o.end_radius_mm >= 0) || !std::isfinite(o.end_radius_mm)) bad("end_radius_mm must be >= 0");
  if (o.max_cells < 1) bad("max_cells must be >= 1");
  if (!(std::abs(normal.norm() - 1.0) < 1e-6)) bad("the plane normal must be a unit vector");
}

// The plane's in-plane axes: e1 along the glottis-lips chord, e2 = normal x e1.
struct PlaneFrame {
  Eigen::Vector3d origin, e1, e2;
  Eigen::Vector2d to_2d(const Eigen::Vector3d& p) const { return {(p - origin).dot(e1), (p - origin).dot(e2)}; }
  Eigen::Vector3d to_3d(const Eigen::Vector2d& q) const { return origin + q.x() * e1 + q.y() * e2; }
};

// The convex hull (counter-clockwise) of the articulators' cut by the plane: every crossing of a triangle edge.
std::vector<K::Point_2> cut_hull(const EmbreeScene& scene, const Eigen::Vector3d& n, const PlaneFrame& fr) {
  const double offset = n.dot(fr.origin);
  std::vector<K::Point_2> pts;
  for (const auto& t : scene.triangles_near_plane(n, offset)) {
    const Eigen::Matrix3d T = scene.triangle(t.geometry, t.primitive);
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3;
      const double da = n.dot(T.row(a).transpose()) - offset, db = n.dot(T.row(b).transpose()) - offset;
      if ((da > 0) == (db > 0)) continue;
      const Eigen::Vector3d q = T.row(a).transpose() + da / (da - db) * (T.row(b) - T.row(a)).transpose();
      const Eigen::Vector2d q2 = fr.to_2d(q);
      pts.emplace_back(q2.x(), q2.y());
    }
  }
  std::vector<K::Point_2> hull;
  CGAL::convex_hull_2(pts.begin(), pts.end(), std::back_inserter(hull));
  return hull;
}

// The grid over the hull's bounding box: cell (i, j) is at lo + h (i, j); clearance per cell, < 0 outside the hull.
struct Grid {
  Eigen::Vector2d lo;
  double h = 0;
  int nx = 0, ny = 0;
  std::vector<double> clearance;
  int index(int i, int j) const { return j * nx + i; }
  Eigen::Vector2d centre(int k) const { return lo + h * Eigen::Vector2d(k % nx, k / nx); }
};

bool make_grid(const EmbreeScene& scene, const PlaneFrame& fr, const std::vector<K::Point_2>& hull,
               const ClearancePathOptions& o, Grid& g, ClearancePath& out) {
  const CGAL::Bbox_2 box = CGAL::bbox_2(hull.begin(), hull.end());
  g.h = o.grid_step_mm;
  g.lo = {box.xmin(), box.ymin()};
  const double cx = std::ceil((box.xmax() - box.xmin()) / g.h) + 1, cy = std::ceil((box.ymax() - box.ymin()) / g.h) + 1;
  if (cx * cy > o.max_cells) {
    out.message = "the grid would need " + std::to_string(cx * cy) + " cells > max_cells " +
                  std::to_string(o.max_cells) + " (raise grid_step_mm)";
    return false;
  }
  g.nx = static_cast<int>(cx);
  g.ny = static_cast<int>(cy);
  g.clearance.assign(static_cast<size_t>(g.nx) * g.ny, -1.0);
  out.grid_cells = g.nx * g.ny;
  tbb::parallel_for(0, g.ny, [&](int j) {
    for (int i = 0; i < g.nx; ++i) {
      const int k = g.index(i, j);
      const Eigen::Vector2d c = g.centre(k);
      if (CGAL::bounded_side_2(hull.begin(), hull.end(), K::Point_2(c.x(), c.y()), K()) == CGAL::ON_UNBOUNDED_SIDE)
        continue;
      g.clearance[k] = scene.closest_point(fr.to_3d(c)).distance;
    }
  });
  return true;
}

// Dijkstra over the 8-neighbour grid from every free cell within r of `from` to the first free cell within r of
// `to`; returns the cells of the path, from its start, or nothing.
std::vector<int> cheapest_route(const Grid& g, const ClearancePathOptions& o, const Eigen::Vector2d& from,
                                const Eigen::Vector2d& to, ClearancePath& out) {
  const size_t N = g.clearance.size();
  std::vector<double> w(N, -1.0);  // cost per mm, < 0 for walls
  for (size_t k = 0; k < N; ++k)
    if (g.clearance[k] >= o.min_clearance_mm) {
      w[k] = std::pow(g.clearance[k], -o.clearance_power);
      ++out.free_cells;
    }
  std::vector<double> dist(N, std::numeric_limits<double>::infinity());
  std::vector<int> prev(N, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  const double r2 = o.end_radius_mm * o.end_radius_mm;
  for (size_t k = 0; k < N; ++k)
    if (w[k] >= 0 && (g.centre(static_cast<int>(k)) - from).squaredNorm() <= r2) {
      dist[k] = 0;
      queue.emplace(0.0, static_cast<int>(k));
    }
  static const int di[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!queue.empty()) {
    const auto [d, k] = queue.top();
    queue.pop();
    if (d > dist[k]) continue;
    if ((g.centre(k) - to).squaredNorm() <= r2) {
      std::vector<int> route;
      for (int c = k; c >= 0; c = prev[c]) route.push_back(c);
      return {route.rbegin(), route.rend()};
    }
    const int i = k % g.nx, j = k / g.nx;
    for (int m = 0; m < 8; ++m) {
      const int a = i + di[m], b = j + dj[m];
      if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) continue;
      const int q = g.index(a, b);
      if (w[q] < 0) continue;
      const double nd = d + g.h * std::hypot(di[m], dj[m]) * 0.5 * (w[k] + w[q]);
      if (nd < dist[q]) {
        dist[q] = nd;
        prev[q] = k;
        queue.emplace(nd, q);
      }
    }
  }
  return {};
}

}  // namespace

ClearancePath trace_clearance_path(const EmbreeScene& scene, const Landmarks& lm, const Eigen::Vector3d& normal,
                                   const ClearancePathOptions& o) {
  validate(o, normal);
  ClearancePath out;
  PlaneFrame fr{lm.glottis, {}, {}};
  fr.e1 = (lm.lips - lm.glottis) - (lm.lips - lm.glottis).dot(normal) * normal;
  if (fr.e1.norm() < 1e-9) {
    out.message = "the glottis-lips chord is normal to the plane";
    return out;
  }
  fr.e1.normalize();
  fr.e2 = normal.cross(fr.e1);
  const std::vector<K::Point_2> hull = cut_hull(scene, normal, fr);
  if (hull.size() < 3) {
    out.message = "the plane cuts no articulator";
    return out;
  }
  Grid g;
  if (!make_grid(scene, fr, hull, o, g, out)) return out;
  const std::vector<int> route = cheapest_route(g, o, fr.to_2d(lm.glottis), fr.to_2d(lm.lips), out);
  if (route.empty()) {
    out.message = "no route through the free cells (inside the articulators' hull, at least " +
                  std::to_string(o.min_clearance_mm) + " mm from every surface) joins the glottis to the lips";
    return out;
  }
  out.found = true;
  out.min_clearance_on_path_mm = std::numeric_limits<double>::infinity();
  out.points.push_back(lm.glottis);
  for (int k : route) {
    out.points.push_back(fr.to_3d(g.centre(k)));
    out.min_clearance_on_path_mm = std::min(out.min_clearance_on_path_mm, g.clearance[k]);
  }
  out.points.push_back(lm.lips);
  for (size_t i = 1; i < out.points.size(); ++i) out.length_mm += (out.points[i] - out.points[i - 1]).norm();
  return out;
}

}  // namespace vtrecon
