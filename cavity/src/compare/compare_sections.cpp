#include <vtrecon/cavity/compare_sections.hpp>

#include <algorithm>
#include <cmath>
#include <vtrecon/geom/slice_mesh.hpp>

namespace vtrecon {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double x = q * double(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(x));
  const size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (x - double(i)) * (v[j] - v[i]);
}

}  // namespace

SectionsComparison compare_sections(std::span<const Section> sections, const TriMesh& truth,
                                    const CompareSectionsOptions& options) {
  SectionsComparison c;
  const MeshView view{truth.V.data(), truth.num_vertices(), truth.F.data(), truth.num_faces()};
  std::vector<double> errors;
  int equal_counts = 0;
  for (const Section& s : sections) {
    SectionTruth t;
    t.index = s.index;
    t.s = s.s;
    t.area = s.area;
    t.polygons = static_cast<int>(s.polygons.size());
    t.reconstructed = !s.polygons.empty();
    const SliceResult cut = slice_mesh(view, s.plane, 0);
    // An outward closed mesh cuts into CCW outer loops and CW hole loops (slice_mesh.hpp): signed areas add up.
    for (const SlicePolyline& ch : cut.slice.chains) {
      if (!ch.closed || ch.points.size() < 3) continue;
      Point2 mean = Point2::Zero();
      for (const Point2& p : ch.points) mean += p;
      mean /= double(ch.points.size());
      if ((mean - s.seed).norm() > options.window_radius_mm) continue;
      const double a = signed_area(ch.points);
      t.truth_area += a;
      if (a > 0) ++t.truth_polygons;
    }
    t.relative_error = t.truth_area > 0 ? (t.area - t.truth_area) / t.truth_area : 0.0;
    const bool excluded = std::any_of(options.exclude_s_mm.begin(), options.exclude_s_mm.end(),
                                      [&](const auto& r) { return s.s >= r.first && s.s <= r.second; });
    if (!t.reconstructed && t.truth_area > 0) ++c.missing;
    if (t.reconstructed && t.truth_area > 0 && !excluded) {
      errors.push_back(std::abs(t.relative_error));
      if (t.polygons == t.truth_polygons) ++equal_counts;
    }
    c.sections.push_back(t);
  }
  c.compared = static_cast<int>(errors.size());
  if (!errors.empty()) {
    c.median_abs_error = quantile(errors, 0.5);
    c.p95_abs_error = quantile(errors, 0.95);
    c.max_abs_error = *std::max_element(errors.begin(), errors.end());
    c.polygon_count_agreement = double(equal_counts) / double(errors.size());
  }
  return c;
}

nlohmann::json to_json(const SectionsComparison& c) {
  nlohmann::json rows = nlohmann::json::array();
  for (const SectionTruth& t : c.sections)
    rows.push_back({{"index", t.index}, {"s_mm", t.s}, {"area_mm2", t.area}, {"truth_area_mm2", t.truth_area},
                    {"relative_error", t.relative_error}, {"polygons", t.polygons},
                    {"truth_polygons", t.truth_polygons}});
  return {{"compared_sections", c.compared},
          {"median_abs_relative_error", c.median_abs_error},
          {"p95_abs_relative_error", c.p95_abs_error},
          {"max_abs_relative_error", c.max_abs_error},
          {"polygon_count_agreement", c.polygon_count_agreement},
          {"missing_sections", c.missing},
          {"sections", rows}};
}

}  // namespace vtrecon
