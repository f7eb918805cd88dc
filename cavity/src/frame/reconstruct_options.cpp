// The "reconstruction" object of a scene file <-> ReconstructOptions. Every field is optional; present fields are
// type-checked and unknown fields rejected, each error naming the file and the JSON path.
#include <cmath>
#include <limits>
#include <set>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/error.hpp>

namespace vtrecon {
namespace {

class Fields {
 public:
  Fields(const nlohmann::json& j, std::string where, std::string path)
      : j_(j), where_(std::move(where)), path_(std::move(path)) {
    if (!j_.is_object()) fail("", "an object", j_);
  }
  ~Fields() noexcept(false) {
    if (std::uncaught_exceptions()) return;
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key()))
        throw InputError(where_ + ": " + path_ + "/" + it.key() + ": unknown field (expected one of: " + known() + ")");
  }
  void number(const char* key, double& v, bool positive = false) {
    if (const auto* x = get(key)) {
      if (!x->is_number() || !std::isfinite(x->get<double>())) fail(key, "a finite number", *x);
      if (positive && !(x->get<double>() > 0)) fail(key, "a positive number", *x);
      v = x->get<double>();
    }
  }
  void integer(const char* key, int& v, int min_value) {
    if (const auto* x = get(key)) {
      if (!x->is_number_integer() || x->get<long long>() < min_value ||
          x->get<long long>() > std::numeric_limits<int>::max())
        fail(key, "an integer >= " + std::to_string(min_value), *x);
      v = x->get<int>();
    }
  }
  void boolean(const char* key, bool& v) {
    if (const auto* x = get(key)) {
      if (!x->is_boolean()) fail(key, "true or false", *x);
      v = x->get<bool>();
    }
  }
  void vec3(const char* key, Eigen::Vector3d& v) {
    if (const auto* x = get(key)) {
      if (!x->is_array() || x->size() != 3 || !(*x)[0].is_number() || !(*x)[1].is_number() || !(*x)[2].is_number())
        fail(key, "an array of 3 numbers", *x);
      v = {(*x)[0].get<double>(), (*x)[1].get<double>(), (*x)[2].get<double>()};
    }
  }
  template <class E>
  void choice(const char* key, E& v, const std::vector<std::pair<std::string, E>>& names) {
    if (const auto* x = get(key)) {
      std::string list;
      for (auto& [n, e] : names) list += (list.empty() ? "" : ", ") + ("\"" + n + "\"");
      if (!x->is_string()) fail(key, "one of " + list, *x);
      for (auto& [n, e] : names)
        if (n == x->get<std::string>()) {
          v = e;
          return;
        }
      fail(key, "one of " + list, *x);
    }
  }
  // A nested object, or nullptr when absent.
  const nlohmann::json* object(const char* key) { return get(key); }
  std::string path(const char* key) const { return path_ + "/" + key; }
  const std::string& where() const { return where_; }

 private:
  const nlohmann::json* get(const char* key) {
    seen_.insert(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
  }
  [[noreturn]] void fail(const std::string& key, const std::string& expected, const nlohmann::json& found) const {
    throw InputError(where_ + ": " + path_ + (key.empty() ? "" : "/" + key) + ": expected " + expected +
                     ", found " + found.dump());
  }
  std::string known() const {
    std::string s;
    for (const auto& k : seen_) s += (s.empty() ? "" : ", ") + k;
    return s;
  }
  const nlohmann::json& j_;
  std::string where_, path_;
  std::set<std::string> seen_;
};

// Reads the nested object `key` of f, when present, with read(its fields, o); its unknown fields are rejected when
// read returns.
void read_object(Fields& f, const char* key, void (*read)(Fields&, ReconstructOptions&), ReconstructOptions& o) {
  if (const auto* x = f.object(key)) {
    Fields g(*x, f.where(), f.path(key));
    read(g, o);
  }
}

// The slicing grid and the per-plane checks.
void read_grid_fields(Fields& f, ReconstructOptions& o) {
  f.choice<GridKind>(
      "grid", o.grid,
      {{"midline", GridKind::midline}, {"semi_polar", GridKind::semi_polar}, {"auto_midline", GridKind::auto_midline}});
  f.number("spacing_mm", o.spacing_mm, true);
  f.integer("planes", o.planes, 0);
  f.number("end_inset_mm", o.end_inset_mm);
  f.integer("max_skipped_planes", o.max_skipped_planes, 0);
  f.integer("uncross_passes", o.uncross_passes, 0);
  f.integer("uncross_window", o.uncross_window, 0);
  f.number("wall_continuation_ratio", o.wall_continuation_ratio);
  f.boolean("branching_fallback_to_tube", o.branching_fallback_to_tube);
  f.boolean("outline_fill", o.outline_fill);
  f.boolean("outline_seals", o.outline_seals);
  f.number("area_jump_ratio", o.area_jump_ratio);
  f.number("area_jump_window_factor", o.area_jump_window_factor, true);
}

// The boundary method and its seeds, the loft and the ground truth.
void read_method_fields(Fields& f, ReconstructOptions& o) {
  f.choice<BoundaryMethod>("method", o.method,
                           {{"GC", BoundaryMethod::gc},
                            {"LoS", BoundaryMethod::los},
                            {"CF", BoundaryMethod::cf},
                            {"GB", BoundaryMethod::gb}});
  f.number("window_radius_mm", o.window_radius_mm, true);
  f.number("seed_search_radius_mm", o.seed_search_radius_mm);
  f.number("seed_min_clearance_mm", o.seed_min_clearance_mm);
  f.number("min_polygon_gap_mm", o.min_polygon_gap_mm);
  if (o.min_polygon_gap_mm < 0)
    throw InputError(f.where() + ": /reconstruction/min_polygon_gap_mm: expected a number >= 0, found " +
                     std::to_string(o.min_polygon_gap_mm));
  f.choice<LoftMethod>("loft", o.loft,
                       {{"tube", LoftMethod::tube}, {"branching", LoftMethod::branching}, {"none", LoftMethod::none}});
  if (const auto* x = f.object("ground_truth")) {
    if (!x->is_string())
      throw InputError(f.where() + ": /reconstruction/ground_truth: expected a file name, found " + x->dump());
    o.ground_truth = x->get<std::string>();
  }
}

void read_gc(Fields& g, ReconstructOptions& o) {
  g.number("r_min_mm", o.gc.r_min_mm, true);
  g.integer("samples_per_disk", o.gc.samples_per_disk, 4);
  g.integer("max_disks", o.gc.max_disks, 1);
  g.integer("max_grid_cells", o.gc.max_grid_cells, 1);
  g.number("grid_step_mm", o.gc.grid_step_mm);
  g.number("snap_factor", o.gc.snap_factor, true);
  g.boolean("find_enclosed", o.gc.find_enclosed);
  g.number("enclosed_max_distance_mm", o.gc.enclosed_max_distance_mm, true);
  g.boolean("clearance_3d", o.gc.clearance_3d);
  g.boolean("open_chain_sides", o.gc.open_chain_sides);
  g.boolean("enclosed_clearance_3d", o.gc.enclosed_clearance_3d);
  g.number("pocket_neck_ratio", o.gc.pocket_neck_ratio);
}

void read_seal(Fields& g, ReconstructOptions& o) {
  g.boolean("enabled", o.seal.enabled);
  g.number("max_bridge_mm", o.seal.max_bridge_mm, true);
  g.integer("max_seals", o.seal.max_seals, 0);
  g.integer("view_rays", o.seal.view.rays, 8);
  g.number("view_jump_abs_mm", o.seal.view.jump_abs_mm, true);
  g.number("view_jump_rel", o.seal.view.jump_rel, true);
  g.number("hint_snap_mm", o.seal.hint_snap_mm);
  g.number("neck_tolerance", o.seal.neck_tolerance);
  g.number("neck_preference", o.seal.neck_preference, true);
  g.boolean("curve", o.seal.curve.enabled);
  g.number("curve_window", o.seal.curve.window, true);
  g.number("curve_max_angle_deg", o.seal.curve.max_angle_deg, true);
  g.number("curve_spacing_mm", o.seal.curve.spacing_mm, true);
  g.number("curve_support", o.seal.curve.support);
}

void read_los(Fields& g, ReconstructOptions& o) {
  g.integer("rays", o.los.rays, 8);
  g.number("max_distance_mm", o.los.max_distance_mm, true);
  g.number("jump_abs_mm", o.los.jump_abs_mm, true);
  g.number("jump_rel", o.los.jump_rel, true);
  g.number("max_bridge_angle_deg", o.los.max_bridge_angle_deg, true);
}

void read_cf(Fields& g, ReconstructOptions& o) {
  g.number("max_gap_mm", o.cf.max_gap_mm, true);
  g.number("bridge_half_width_mm", o.cf.bridge_half_width_mm, true);
  g.number("sheet_half_thickness_mm", o.cf.sheet_half_thickness_mm, true);
  g.boolean("fill", o.cf.fill);
  g.integer("window_segments", o.cf.window_segments, 8);
}

void read_gb(Fields& g, ReconstructOptions& o) { g.integer("window_segments", o.gb.window_segments, 8); }

void read_tube(Fields& g, ReconstructOptions& o) { g.integer("samples", o.tube.samples, 8); }

void read_branching(Fields& g, ReconstructOptions& o) {
  g.number("min_overlap_fraction", o.branching.min_overlap_fraction, true);
  g.number("simplify_tolerance_mm", o.branching.simplify_tolerance_mm);
  g.boolean("keep_detached", o.branching.keep_detached);
  g.number("max_detached_fraction", o.branching.max_detached_fraction);
}

void read_refine(Fields& g, ReconstructOptions& o) {
  g.number("event_resolution_mm", o.refine.event_resolution_mm, true);
  g.integer("max_inserted_planes", o.refine.max_inserted_planes, 0);
  g.number("max_wall_slope", o.refine.max_wall_slope);
}

void read_semi_polar(Fields& g, ReconstructOptions& o) {
  g.number("bend_radius_mm", o.semi_polar.bend_radius_mm, true);
  g.vec3("pharynx_direction", o.semi_polar.pharynx_direction);
  g.vec3("oral_direction", o.semi_polar.oral_direction);
  g.number("direction_length_mm", o.semi_polar.direction_length_mm, true);
  g.vec3("lateral_hint", o.semi_polar.lateral_hint);
}

void read_midline_estimate(Fields& g, ReconstructOptions& o) {
  g.integer("rays", o.midline_estimate.rays, 8);
  g.number("max_radius_mm", o.midline_estimate.max_radius_mm, true);
  g.integer("max_iterations", o.midline_estimate.max_iterations, 1);
  g.number("tolerance_mm", o.midline_estimate.tolerance_mm, true);
  g.boolean("from_sections", o.midline_from_sections);
  g.number("spacing_mm", o.midline_spacing_mm, true);
  g.integer("damping_after", o.midline_estimate.damping_after, 0);
  g.number("damping", o.midline_estimate.damping, true);
  g.boolean("symmetric", o.midline_estimate.symmetric);
  g.number("symmetric_max_error_mm", o.midline_estimate.symmetric_max_error_mm, true);
  g.number("max_length_ratio", o.midline_estimate.max_length_ratio, true);
  g.choice<MidlineFirstGuess>("first_guess", o.midline_estimate.first_guess,
                              {{"automatic", MidlineFirstGuess::automatic},
                               {"clearance_path", MidlineFirstGuess::clearance_path},
                               {"march", MidlineFirstGuess::march}});
  ClearancePathOptions& c = o.midline_estimate.clearance_path;
  g.number("path_grid_step_mm", c.grid_step_mm, true);
  g.number("path_min_clearance_mm", c.min_clearance_mm, true);
  g.number("path_clearance_power", c.clearance_power);
  g.number("path_end_radius_mm", c.end_radius_mm);
  g.integer("path_smoothing", o.midline_estimate.clearance_path_smoothing, 0);
  if (c.min_clearance_mm < c.grid_step_mm)
    throw InputError(g.where() + ": /reconstruction/midline_estimate/path_min_clearance_mm: expected at least "
                     "path_grid_step_mm (" + std::to_string(c.grid_step_mm) + "), found " +
                     std::to_string(c.min_clearance_mm));
}

}  // namespace

std::string boundary_method_name(BoundaryMethod m) {
  switch (m) {
    case BoundaryMethod::gb:
      return "GB";
    case BoundaryMethod::cf:
      return "CF";
    case BoundaryMethod::los:
      return "LoS";
    case BoundaryMethod::gc:
      return "GC";
  }
  return "?";
}
std::string loft_method_name(LoftMethod m) {
  switch (m) {
    case LoftMethod::none:
      return "none";
    case LoftMethod::tube:
      return "tube";
    case LoftMethod::branching:
      return "branching";
  }
  return "?";
}
std::string grid_kind_name(GridKind g) {
  switch (g) {
    case GridKind::midline:
      return "midline";
    case GridKind::semi_polar:
      return "semi_polar";
    case GridKind::auto_midline:
      return "auto_midline";
  }
  return "?";
}

// Fields are read in a fixed order (the first bad field is the one reported) and unknown ones rejected.
ReconstructOptions reconstruct_options_from_json(const nlohmann::json& j, const std::string& where) {
  ReconstructOptions o;
  Fields f(j, where, "/reconstruction");
  read_grid_fields(f, o);
  read_method_fields(f, o);
  read_object(f, "gc", read_gc, o);
  read_object(f, "seal", read_seal, o);
  read_object(f, "los", read_los, o);
  read_object(f, "cf", read_cf, o);
  read_object(f, "gb", read_gb, o);
  read_object(f, "tube", read_tube, o);
  read_object(f, "branching", read_branching, o);
  f.boolean("refine_events", o.refine_events);
  read_object(f, "refine", read_refine, o);
  read_object(f, "semi_polar", read_semi_polar, o);
  read_object(f, "midline_estimate", read_midline_estimate, o);
  return o;
}

void set_reconstruct_option(ReconstructOptions& o, const std::string& key, const std::string& value) {
  nlohmann::json j = to_json(o);
  j[key] = value;
  if (key == "refine_events" && (value == "true" || value == "false")) j[key] = value == "true";
  o = reconstruct_options_from_json(j, "command line --" + key);
}

// The "midline_estimate" object of to_json.
static nlohmann::json midline_estimate_json(const ReconstructOptions& o) {
  const MidlineEstimateOptions& m = o.midline_estimate;
  const char* first = m.first_guess == MidlineFirstGuess::march
                          ? "march"
                          : (m.first_guess == MidlineFirstGuess::automatic ? "automatic" : "clearance_path");
  return {{"rays", m.rays},
          {"max_radius_mm", m.max_radius_mm},
          {"max_iterations", m.max_iterations},
          {"tolerance_mm", m.tolerance_mm},
          {"from_sections", o.midline_from_sections},
          {"spacing_mm", o.midline_spacing_mm},
          {"damping_after", m.damping_after},
          {"damping", m.damping},
          {"symmetric", m.symmetric},
          {"symmetric_max_error_mm", m.symmetric_max_error_mm},
          {"max_length_ratio", m.max_length_ratio},
          {"first_guess", first},
          {"path_grid_step_mm", m.clearance_path.grid_step_mm},
          {"path_min_clearance_mm", m.clearance_path.min_clearance_mm},
          {"path_clearance_power", m.clearance_path.clearance_power},
          {"path_end_radius_mm", m.clearance_path.end_radius_mm},
          {"path_smoothing", m.clearance_path_smoothing}};
}

nlohmann::json to_json(const ReconstructOptions& o) {
  auto v3 = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  return {
      {"grid", grid_kind_name(o.grid)},
      {"spacing_mm", o.spacing_mm},
      {"planes", o.planes},
      {"end_inset_mm", o.end_inset_mm},
      {"max_skipped_planes", o.max_skipped_planes},
      {"uncross_passes", o.uncross_passes},
      {"uncross_window", o.uncross_window},
      {"wall_continuation_ratio", o.wall_continuation_ratio},
      {"branching_fallback_to_tube", o.branching_fallback_to_tube},
      {"outline_fill", o.outline_fill},
      {"outline_seals", o.outline_seals},
      {"area_jump_ratio", o.area_jump_ratio},
      {"area_jump_window_factor", o.area_jump_window_factor},
      {"method", boundary_method_name(o.method)},
      {"window_radius_mm", o.window_radius_mm},
      {"seed_search_radius_mm", o.seed_search_radius_mm},
      {"seed_min_clearance_mm", o.seed_min_clearance_mm},
      {"min_polygon_gap_mm", o.min_polygon_gap_mm},
      {"loft", loft_method_name(o.loft)},
      {"ground_truth", o.ground_truth},
      {"gc",
       {{"r_min_mm", o.gc.r_min_mm},
        {"samples_per_disk", o.gc.samples_per_disk},
        {"max_disks", o.gc.max_disks},
        {"max_grid_cells", o.gc.max_grid_cells},
        {"grid_step_mm", o.gc.grid_step_mm},
        {"snap_factor", o.gc.snap_factor},
        {"find_enclosed", o.gc.find_enclosed},
        {"enclosed_max_distance_mm", o.gc.enclosed_max_distance_mm},
        {"clearance_3d", o.gc.clearance_3d},
        {"open_chain_sides", o.gc.open_chain_sides},
        {"enclosed_clearance_3d", o.gc.enclosed_clearance_3d},
        {"pocket_neck_ratio", o.gc.pocket_neck_ratio}}},
      {"seal",
       {{"enabled", o.seal.enabled},
        {"max_bridge_mm", o.seal.max_bridge_mm},
        {"max_seals", o.seal.max_seals},
        {"view_rays", o.seal.view.rays},
        {"view_jump_abs_mm", o.seal.view.jump_abs_mm},
        {"view_jump_rel", o.seal.view.jump_rel},
        {"hint_snap_mm", o.seal.hint_snap_mm},
        {"neck_tolerance", o.seal.neck_tolerance},
        {"neck_preference", o.seal.neck_preference},
        {"curve", o.seal.curve.enabled},
        {"curve_window", o.seal.curve.window},
        {"curve_max_angle_deg", o.seal.curve.max_angle_deg},
        {"curve_spacing_mm", o.seal.curve.spacing_mm},
        {"curve_support", o.seal.curve.support}}},
      {"los",
       {{"rays", o.los.rays},
        {"max_distance_mm", o.los.max_distance_mm},
        {"jump_abs_mm", o.los.jump_abs_mm},
        {"jump_rel", o.los.jump_rel},
        {"max_bridge_angle_deg", o.los.max_bridge_angle_deg}}},
      {"cf",
       {{"max_gap_mm", o.cf.max_gap_mm},
        {"bridge_half_width_mm", o.cf.bridge_half_width_mm},
        {"sheet_half_thickness_mm", o.cf.sheet_half_thickness_mm},
        {"fill", o.cf.fill},
        {"window_segments", o.cf.window_segments}}},
      {"gb", {{"window_segments", o.gb.window_segments}}},
      {"tube", {{"samples", o.tube.samples}}},
      {"branching",
       {{"min_overlap_fraction", o.branching.min_overlap_fraction},
        {"simplify_tolerance_mm", o.branching.simplify_tolerance_mm},
        {"keep_detached", o.branching.keep_detached},
        {"max_detached_fraction", o.branching.max_detached_fraction}}},
      {"refine_events", o.refine_events},
      {"refine",
       {{"event_resolution_mm", o.refine.event_resolution_mm},
        {"max_inserted_planes", o.refine.max_inserted_planes},
        {"max_wall_slope", o.refine.max_wall_slope}}},
      {"semi_polar",
       {{"bend_radius_mm", o.semi_polar.bend_radius_mm},
        {"pharynx_direction", v3(o.semi_polar.pharynx_direction)},
        {"oral_direction", v3(o.semi_polar.oral_direction)},
        {"direction_length_mm", o.semi_polar.direction_length_mm},
        {"lateral_hint", v3(o.semi_polar.lateral_hint)}}},
      {"midline_estimate", midline_estimate_json(o)},
  };
}

}  // namespace vtrecon
