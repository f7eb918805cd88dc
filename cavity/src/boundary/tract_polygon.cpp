#include <vtrecon/cavity/tract_polygon.hpp>

namespace vtrecon {

const SectionPolygon* tract_polygon(const Section& s) {
  const SectionPolygon* best = nullptr;
  for (const SectionPolygon& p : s.polygons) {
    if (contains(p.shape.outer, s.seed)) return &p;
    if (!best || p.area > best->area) best = &p;
  }
  return best;
}

}  // namespace vtrecon
