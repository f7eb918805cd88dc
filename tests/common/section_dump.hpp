#pragma once
// Development aid shared by the real-data and defect-phantom tests: one plane's cut, region, seals and escape route
// as JSON, the input of scripts/plot_section_dumps.py (written only when VTRECON_DUMP_SECTIONS names a folder).
#include <nlohmann/json.hpp>

#include <vtrecon/cavity/section.hpp>
#include <vtrecon/geom/plane_slice.hpp>

namespace vtrecon::test {

inline nlohmann::json points_json(const std::vector<Eigen::Vector2d>& points) {
  nlohmann::json pts = nlohmann::json::array();
  for (const Eigen::Vector2d& p : points) pts.push_back({p.x(), p.y()});
  return pts;
}

// Keys: area, seed, message, chains [{a, closed, p}], polys [outer rings], seals [[ax, ay, bx, by]], leak_path.
inline nlohmann::json section_dump_json(const Section& s, const PlaneSlice& slice) {
  nlohmann::json j;
  j["area"] = s.area;
  j["seed"] = {s.seed.x(), s.seed.y()};
  j["message"] = s.diagnostics.message;
  for (const SlicePolyline& c : slice.chains)
    j["chains"].push_back({{"a", c.articulator}, {"closed", c.closed}, {"p", points_json(c.points)}});
  for (const SectionPolygon& p : s.polygons) j["polys"].push_back(points_json(p.shape.outer));
  for (const GapBridge& g : s.diagnostics.seals) {
    j["seals"].push_back({g.a.x(), g.a.y(), g.b.x(), g.b.y()});
    j["seal_kinds"].push_back(g.kind);
    j["seal_sagitta"].push_back(g.sagitta);
  }
  j["leak_path"] = points_json(s.diagnostics.leak_path);
  return j;
}

}  // namespace vtrecon::test
