#include <iomanip>
#include <sstream>
#include <vtrecon/cavity/compare_near_walls.hpp>
#include <vtrecon/cavity/frame_outputs.hpp>
#include <vtrecon/cavity/tract_polygon.hpp>

namespace vtrecon {

std::vector<AreaFunctionRow> area_function_rows(const std::vector<Section>& sections) {
  std::vector<AreaFunctionRow> rows;
  rows.reserve(sections.size());
  for (const Section& s : sections) {
    const SectionPolygon* main = tract_polygon(s);
    AreaFunctionRow r;
    r.s_mm = s.s;
    r.area_mm2 = main ? main->area : 0.0;
    r.total_area_mm2 = s.area;
    r.polygons = static_cast<int>(s.polygons.size());
    r.perimeter_mm = main ? main->perimeter : 0.0;
    r.leaked = s.polygons.empty();
    rows.push_back(r);
  }
  return rows;
}

std::string area_function_csv(const std::vector<AreaFunctionRow>& rows) {
  std::ostringstream o;
  o << std::setprecision(10);
  o << "s_mm,area_mm2,total_area_mm2,polygons,perimeter_mm,leaked\n";
  for (const AreaFunctionRow& r : rows)
    o << r.s_mm << ',' << r.area_mm2 << ',' << r.total_area_mm2 << ',' << r.polygons << ',' << r.perimeter_mm << ','
      << (r.leaked ? 1 : 0) << '\n';
  return o.str();
}

namespace {

nlohmann::json points_json(const std::vector<Eigen::Vector3d>& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const Eigen::Vector3d& q : p) a.push_back({q.x(), q.y(), q.z()});
  return a;
}

// The automatic midline's clearance-path first guess, when it was traced (null otherwise).
nlohmann::json clearance_path_json(const MidlineEstimate& m) {
  const ClearancePath& c = m.clearance_path;
  if (c.grid_cells == 0 && c.message.empty()) return nullptr;
  return {{"found", c.found},           {"length_mm", c.length_mm},   {"min_clearance_mm", c.min_clearance_on_path_mm},
          {"grid_cells", c.grid_cells}, {"free_cells", c.free_cells}, {"message", c.message}};
}

nlohmann::json leaks_json(const FrameResult& r) {
  nlohmann::json leaks = nlohmann::json::array();
  for (int i : r.leaked_planes) {
    const Section& s = r.sections[i];
    const Eigen::Vector3d p = s.plane.to_3d(s.diagnostics.leak_point);
    leaks.push_back({{"plane", i}, {"s_mm", s.s}, {"message", s.diagnostics.message},
                     {"passage_width_mm", s.diagnostics.leak_width},
                     {"leak_point_3d_mm", {p.x(), p.y(), p.z()}}});
  }
  return leaks;
}

// How much of the wall lies on articulators and how much was invented (bridges and seals): per plane by boundary
// length; for the surface by area (wall / (wall + bridge)).
nlohmann::json walls_json(const FrameResult& r) {
  nlohmann::json per_plane = nlohmann::json::array();
  int seals = 0;
  for (const Section& s : r.sections) {
    seals += static_cast<int>(s.diagnostics.seals.size());
    per_plane.push_back({{"plane", s.index}, {"s_mm", s.s}, {"wall_fraction", wall_fraction(s)},
                         {"seals", s.diagnostics.seals.size()}, {"leaked", s.polygons.empty()}});
  }
  nlohmann::json w = {{"per_plane", per_plane}, {"seals", seals}};
  if (r.surface.num_faces() > 0) w["surface"] = to_json(wall_fractions(r.surface));
  return w;
}

// Each plane's boundary-detection time (SectionDiagnostics::seconds), in plane order. Kept here, with the other
// timings, rather than in sections.json, which must be byte-identical on any thread count (tests/robustness).
nlohmann::json boundary_seconds_per_plane(const FrameResult& r) {
  nlohmann::json t = nlohmann::json::array();
  for (const Section& s : r.sections) t.push_back(s.diagnostics.seconds);
  return t;
}

}  // namespace

nlohmann::json frame_report_json(const FrameResult& r, const ReconstructOptions& ro) {
  nlohmann::json report = {
      {"units", {{"length", "mm"}, {"area", "mm^2"}, {"volume", "mm^3"}, {"time", "s"}}},
      {"options", to_json(ro)},
      {"planes", r.sections.size()},
      {"leaked_planes", r.leaked_planes},
      {"grid", {{"length_mm", r.grid.length}, {"note", r.grid.note}, {"crossing_sections", r.crossing_sections},
                {"min_crossing_distance_mm", r.grid_check.min_distance}}},
      {"warnings", r.warnings},
      {"loft", r.loft_diagnostics},
      {"times_s", {{"bvh", r.times.bvh}, {"grid", r.times.grid}, {"slicing", r.times.slicing},
                   {"boundary", r.times.boundary}, {"refine", r.times.refine}, {"loft", r.times.loft},
                   {"certify", r.times.certify}, {"total", r.times.total + r.times.bvh},
                   {"boundary_per_plane", boundary_seconds_per_plane(r)}}},
      {"leaks", leaks_json(r)},
      {"shifted_planes", r.shifted_planes},
      {"reexamined_planes", r.reexamined_planes},
      {"outline_filled_planes", r.outline_filled_planes},
      {"outline_sealed_planes", r.outline_sealed_planes},
      {"walls", walls_json(r)},
  };
  if (r.midline)
    report["midline_estimate"] = {{"iterations", r.midline->iterations}, {"converged", r.midline->converged},
                                  {"change_mm", r.midline->change}, {"message", r.midline->message},
                                  {"residual_mm", r.midline->residual}, {"from_sections", r.midline->used_sections},
                                  {"length_ratio", r.midline->length_ratio},
                                  {"first_guess", r.midline->first_guess},
                                  {"first_guess_mm", points_json(r.midline->first_guess_points)},
                                  {"clearance_path", clearance_path_json(*r.midline)},
                                  {"symmetry_plane", r.midline->symmetry
                                                         ? nlohmann::json{{"normal", {r.midline->symmetry->normal.x(),
                                                                                     r.midline->symmetry->normal.y(),
                                                                                     r.midline->symmetry->normal.z()}},
                                                                          {"mean_error_mm", r.midline->symmetry->mean_error}}
                                                         : nlohmann::json()}};
  if (!r.loft_error.empty()) report["loft_error"] = r.loft_error;
  if (r.certification) report["surface"] = to_json(*r.certification);
  return report;
}

}  // namespace vtrecon
