#include <filesystem>
#include <fstream>

#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/scene_io.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon {

namespace {
nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

void write_json_atomic(const nlohmann::json& j, const std::filesystem::path& file) {
  write_file_atomic(file, [&](std::ostream& out) { out << j.dump(1) << "\n"; });
}

// The defects as realised: where the walls are missing, which seams are wide or tilted, what is not in the truth.
nlohmann::json defects_json(const PhantomDefectReport& d, const PhantomDefects& o) {
  nlohmann::json j;
  j["applied"] = d.applied;
  j["truth"] = "the ground-truth cavity is the designed tube whatever the defects (pocket and slits excluded)";
  for (const auto& name : d.applied) {
    if (name == "wall_patch")
      j["wall_patch"] = {{"articulator", "pharynx"},
                         {"s_begin_mm", d.patch_s_begin_mm},
                         {"s_end_mm", d.patch_s_end_mm},
                         {"width_mm", d.patch_width_mm},
                         {"width_measure", "arc length on the wall's cross-section curve"},
                         {"centre_angle_deg", d.patch_angle_deg},
                         {"missing_wall_area_mm2", d.patch_area_mm2}};
    if (name == "gap") {
      nlohmann::json g = nlohmann::json::array();
      for (size_t k = 0; k < o.gap_seams.size(); ++k) g.push_back({{"seam", o.gap_seams[k]}, {"width_mm", o.gap_widths_mm[k]}});
      j["gap"] = g;
    }
    if (name == "seam")
      j["seam"] = {{"s_mm", d.seam_s_mm},
                   {"angle_deg", d.seam_angle_deg},
                   {"plane", "s = s_mm + u tan(angle): larynx | pharynx and tongue"}};
    if (name == "vestibule")
      j["vestibule"] = {{"s_begin_mm", d.vestibule_s_begin_mm}, {"s_end_mm", d.vestibule_s_end_mm},
                        {"slit_width_mm", d.vestibule_slit_mm}, {"slit_length_mm", d.vestibule_wall_mm},
                        {"side", "+u (left), in the mandible"}, {"volume_outside_tube_mm3", d.vestibule_volume_mm3},
                        {"in_truth", false}};
    if (name == "open_sheet") j["open_sheet"] = {{"articulator", d.open_sheet}};
    if (name == "nonmanifold")
      j["nonmanifold"] = {{"articulator", d.nonmanifold}, {"hole_faces", d.hole_faces},
                          {"hole_area_mm2", d.hole_area_mm2}, {"nonmanifold_edges", d.nonmanifold_edges}};
  }
  return j;
}
}  // namespace

nlohmann::json ground_truth_json(const PhantomResult& r, const PhantomOptions& o) {
  nlohmann::json j;
  j["generator"] = "vtrecon phantom";
  j["units"] = "mm (lengths), mm2 (areas), mm3 (volumes), in the placed frame";
  j["length_mm"] = r.midline.length();
  j["tube_volume_exact_mm3"] = r.tube_volume_exact_mm3;
  j["cavity_volume_expected_mm3"] = r.cavity_volume_expected_mm3;
  j["cavity_volume_mesh_mm3"] = r.cavity_volume_mesh_mm3;
  nlohmann::json af = nlohmann::json::array();
  for (const auto& st : r.stations) {
    af.push_back({{"s_mm", st.s_mm},
                  {"area_mm2", st.area_mm2},
                  {"origin_mm", vec(st.origin)},
                  {"normal", vec(st.normal)},
                  {"u", vec(st.u)},
                  {"v", vec(st.v)},
                  {"semi_u_mm", st.semi_u_mm},
                  {"semi_v_mm", st.semi_v_mm},
                  {"exponent", st.exponent},
                  {"near_branch", st.near_branch}});
  }
  j["area_function"] = af;
  nlohmann::json in = nlohmann::json::array();
  for (size_t k = 0; k < r.area_function.s_mm.size(); ++k)
    in.push_back({{"s_mm", r.area_function.s_mm[k]}, {"area_mm2", r.area_function.area_mm2[k]}});
  j["input_area_function"] = {{"name", r.area_function.name},
                              {"sections", in},
                              {"interpolation", "linear between section centres, constant at the ends"}};
  nlohmann::json br = nlohmann::json::array();
  for (const auto& b : r.branches)
    br.push_back({{"name", b.name},
                  {"s_begin_mm", b.s_begin_mm},
                  {"s_open_mm", b.s_open_mm},
                  {"s_end_mm", b.s_end_mm},
                  {"pocket_volume_mm3", b.pocket_volume_mm3},
                  {"added_volume_mm3", b.added_volume_mm3}});
  j["branches"] = br;
  nlohmann::json se = nlohmann::json::array();
  for (const auto& s : r.seams) {
    nlohmann::json e = {{"name", s.name},
                        {"kind", s.kind},
                        {"value_mm", s.value_mm},
                        {"fixed", r.scene.articulators[s.fixed].name},
                        {"moving", r.scene.articulators[s.moving].name},
                        {"longitudinal", s.longitudinal},
                        {"s_begin_mm", s.s_begin_mm},
                        {"s_end_mm", s.s_end_mm}};
    if (s.longitudinal) e["s_mm"] = s.s_mm;
    else e["angle_deg"] = s.angle_deg;
    se.push_back(e);
  }
  j["seams"] = se;
  nlohmann::json mid = nlohmann::json::array();
  for (const auto& p : r.scene.landmarks.midline) mid.push_back(vec(p));
  j["landmarks"] = {{"glottis_mm", vec(r.scene.landmarks.glottis)}, {"lips_mm", vec(r.scene.landmarks.lips)}, {"midline_mm", mid}};
  nlohmann::json arts = nlohmann::json::array();
  for (size_t k = 0; k < r.scene.articulators.size(); ++k) {
    const auto& a = r.scene.articulators[k];
    arts.push_back({{"name", a.name}, {"role", role_name(a.role)}, {"wall_label", 100 + static_cast<int>(k)},
                    {"vertices", a.mesh.num_vertices()}, {"faces", a.mesh.num_faces()}});
  }
  j["articulators"] = arts;
  nlohmann::json placement = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) placement.push_back({o.placement(i, 0), o.placement(i, 1), o.placement(i, 2), o.placement(i, 3)});
  if (!r.defects.applied.empty()) j["defects"] = defects_json(r.defects, o.defects);
  j["parameters"] = {{"area_function", r.area_function.name},
                     {"tissue_mm", r.tissue_mm},
                     {"pharynx_mm", r.midline.pharynx_mm},
                     {"bend_radius_mm", r.midline.bend_radius_mm},
                     {"oral_mm", r.midline.oral_mm},
                     {"branches", o.branches},
                     {"gap_mm", o.gap_mm},
                     {"overlap_mm", o.overlap_mm},
                     {"resolution", o.resolution},
                     {"noise_mm", o.noise_mm},
                     {"seed", o.seed},
                     {"placement", placement}};
  return j;
}

void write_phantom(const PhantomResult& r, const PhantomOptions& o, const std::filesystem::path& dir, Units units) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RunError(dir.string() + ": cannot create output folder: " + ec.message());
  const double scale = 1.0 / units_to_mm(units);
  Scene scene = r.scene;
  scene.source.clear();
  for (auto& a : scene.articulators) {
    a.file = dir / (a.name + ".ply");
    a.units = units;
    TriMesh m = a.mesh;
    m.V *= scale;
    save_mesh(m, a.file);
  }
  TriMesh cav = r.cavity;
  cav.V *= scale;
  save_mesh(cav, dir / "ground_truth_cavity.ply");
  nlohmann::json gt = ground_truth_json(r, o);
  gt["files"] = {{"scene", "scene.json"}, {"cavity", "ground_truth_cavity.ply"}, {"mesh_units", units == Units::mm ? "mm" : units == Units::cm ? "cm" : "m"}};
  write_json_atomic(gt, dir / "ground_truth.json");
  scene.reconstruction = {{"ground_truth", "ground_truth.json"}};
  save_scene(scene, dir / "scene.json");
}

}  // namespace vtrecon
