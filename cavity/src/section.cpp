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

}  // namespace vtrecon
