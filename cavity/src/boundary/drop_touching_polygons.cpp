#include <vtrecon/cavity/drop_touching_polygons.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace vtrecon {
namespace {

double point_segment(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Smallest distance between two closed rings (vertex-to-edge both ways; exact unless the rings cross, which GC's
// disjoint rings do not).
double ring_distance(const Ring2& a, const Ring2& b) {
  double best = std::numeric_limits<double>::infinity();
  auto one_way = [&](const Ring2& p, const Ring2& q) {
    const size_t m = q.size();
    for (const Point2& v : p)
      for (size_t i = 0; i < m; ++i) best = std::min(best, point_segment(v, q[i], q[(i + 1) % m]));
  };
  if (a.empty() || b.empty()) return best;
  one_way(a, b);
  one_way(b, a);
  return best;
}

double polygon_distance(const PolygonWithHoles2& a, const PolygonWithHoles2& b) {
  double d = ring_distance(a.outer, b.outer);
  for (const Ring2& h : a.holes) d = std::min(d, ring_distance(h, b.outer));
  for (const Ring2& h : b.holes) d = std::min(d, ring_distance(a.outer, h));
  return d;
}

}  // namespace

std::vector<DroppedPolygon> drop_touching_polygons(Section& section, double min_gap) {
  std::vector<DroppedPolygon> dropped;
  const size_t n = section.polygons.size();
  if (!(min_gap > 0) || n < 2) return dropped;
  size_t main = n;
  for (size_t i = 0; i < n && main == n; ++i)
    if (contains(section.polygons[i].shape.outer, section.seed)) main = i;
  if (main == n)
    main = static_cast<size_t>(std::max_element(section.polygons.begin(), section.polygons.end(),
                                                [](const auto& a, const auto& b) { return a.area < b.area; }) -
                               section.polygons.begin());
  // Largest first, so a small sliver goes rather than the larger side cavity it touches.
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin() + 0, order.end(), [&](size_t a, size_t b) {
    if ((a == main) != (b == main)) return a == main;
    return section.polygons[a].area > section.polygons[b].area;
  });
  std::vector<size_t> kept;
  for (size_t i : order) {
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t k : kept) nearest = std::min(nearest, polygon_distance(section.polygons[i].shape, section.polygons[k].shape));
    if (i != main && nearest < min_gap) {
      dropped.push_back({section.polygons[i].area, nearest, section.polygons[i].centroid});
      continue;
    }
    kept.push_back(i);
  }
  if (dropped.empty()) return dropped;
  std::sort(kept.begin(), kept.end());  // keep the detector's order
  std::vector<SectionPolygon> polygons;
  double area = 0;
  for (size_t k : kept) {
    area += section.polygons[k].area;
    polygons.push_back(std::move(section.polygons[k]));
  }
  section.polygons = std::move(polygons);
  section.area = area;
  return dropped;
}

}  // namespace vtrecon
