#include <vtrecon/cavity/section.hpp>

namespace vtrecon {

void update_measures(Section& section) {
  section.area = 0.0;
  for (SectionPolygon& p : section.polygons) {
    p.area = area(p.shape);
    p.perimeter = perimeter(p.shape.outer);
    for (const Ring2& h : p.shape.holes) p.perimeter += perimeter(h);
    p.centroid = centroid(p.shape);
    section.area += p.area;
  }
}

double wall_fraction(const Section& section) {
  double wall = 0.0, total = 0.0;
  auto add = [&](const Ring2& r, const std::vector<int>& labels) {
    for (size_t i = 0; i < r.size(); ++i) {
      const double len = (r[(i + 1) % r.size()] - r[i]).norm();
      total += len;
      if (i < labels.size() && labels[i] != kBridgeEdge) wall += len;
    }
  };
  for (const SectionPolygon& p : section.polygons) {
    add(p.shape.outer, p.shape.outer_labels);
    for (size_t h = 0; h < p.shape.holes.size(); ++h)
      add(p.shape.holes[h], h < p.shape.hole_labels.size() ? p.shape.hole_labels[h] : std::vector<int>{});
  }
  return total > 0 ? wall / total : 0.0;
}

}  // namespace vtrecon
