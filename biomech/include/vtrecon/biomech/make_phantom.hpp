#pragma once
// Phantom scenes with a known cavity: a tube swept along a bent, adult-male-like midline whose cross-sections
// (superellipses, wide and flat in the mouth) realise a given area function exactly, surrounded by a tissue block
// split into closed articulator meshes along seams that reach the cavity wall, with optional gaps, overlaps,
// blind side branches and surface noise. The ground truth (cavity mesh, area function, volumes) is exact by
// construction, so every accuracy figure of the reconstruction can be measured against it. See docs/phantom.md.
#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <vtrecon/biomech/area_function_mm.hpp>
#include <vtrecon/mesh/scene.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

// The midline C(s), s in [0, length]: straight vertical pharynx (+z) from the glottis at the origin, a circular
// bend of 90 degrees (centre anterior-superior) and a straight horizontal oral part (+y) to the lips. Section
// frame: u = +x (lateral), v = principal normal (anterior in the pharynx, inferior in the mouth), normal = tangent.
// Everything before the placement transform of the phantom.
struct PhantomMidline {
  double pharynx_mm = 0;      // straight part glottis -> start of the bend
  double bend_radius_mm = 0;  // radius of the 90-degree bend
  double oral_mm = 0;         // straight part end of the bend -> lips

  double length() const;
  double bend_begin() const { return pharynx_mm; }
  double bend_end() const;
  Eigen::Vector3d point(double s) const;
  Eigen::Vector3d tangent(double s) const;
  Eigen::Vector3d normal(double s) const;                       // v axis of the section frame
  Eigen::Vector3d lateral() const { return Eigen::Vector3d::UnitX(); }  // u axis
  // (s, u, v) of a point, exact inverse of point(s) + u*lateral + v*normal(s) inside the swept block (|v| < R).
  Eigen::Vector3d to_tube(const Eigen::Vector3d& p) const;
};

// Defect of one seam: a slit of width `value` between the two articulators, or one penetrating the other by it.
struct SeamSetting {
  std::string seam;            // seam name, e.g. "tongue-pharynx" (PhantomResult::seams lists them)
  std::string kind;            // "gap" or "overlap"
  double value_mm = 0;
};

// Fixed sample counts (stations, columns) of every mesh, so that all frames of a sequence share connectivity.
struct PhantomCounts {
  std::vector<int> stations, columns;   // per articulator (scene order)
  int cavity_stations = 0, cavity_columns = 0;
  std::vector<int> cavity_intervals;    // rings between consecutive area-function knots (0, centres..., L)
};

// Defects of real head models, each one optional (issue 15). None changes the ground-truth cavity: the air region
// is the designed tube, bounded by the intended wall, also where no mesh provides that wall (docs/phantom.md).
struct PhantomDefects {
  // wall_patch: a window through the whole thickness of the pharynx articulator, so no mesh covers that part of
  // the cavity wall and the tract opens to the outside there (the Badin lateral pharynx has no wall for ~14 mm).
  bool wall_patch = false;
  double wall_patch_length_mm = 30.0;   // along the midline (issue 15)
  double wall_patch_width_mm = 15.0;    // across: arc length on the wall's cross-section curve (issue 15)
  double wall_patch_s_mm = 0.0;         // centre along the midline; 0 = middle of the pharynx articulator
  double wall_patch_angle_deg = 330.0;  // centre, polar angle in the (u, v) frame: 0 = left lateral, 270 = posterior;
                                        // 330 keeps a 15 mm window clear of the tongue seams at 30 and 150 degrees
  // gap: wide slits between articulators at chosen seams, gap_widths_mm[k] at gap_seams[k] (issue 15: real models
  // have 1..8 mm between structures; the defaults put one of each width in the pharynx, the mouth and across it).
  bool gap = false;
  std::vector<double> gap_widths_mm = {2.0, 4.0, 8.0};
  std::vector<std::string> gap_seams = {"tongue-pharynx_left", "palate-mandible_left", "pharynx-velum"};
  // seam: the longitudinal seam at the larynx (larynx | pharynx and tongue) is the plane s = s_larynx + u tan(angle)
  // instead of a section plane, so slicing planes normal to the midline cross it at `seam_angle_deg` (grazing).
  bool seam = false;
  double seam_angle_deg = 20.0;         // in [5, 45]; issue 15 asks for 10..30 degrees
  // vestibule: a closed air pocket in the mandible lateral to the mouth, joined to the tract by a slit that runs
  // along the midline (every section plane through it sees the slit). The truth excludes pocket and slit.
  bool vestibule = false;
  double vestibule_slit_mm = 1.5;       // slit width, in the section plane (issue 15)
  double vestibule_length_mm = 20.0;    // along the midline, centred between the velum and the lips rings
  double vestibule_wall_mm = 2.0;       // tissue between the cavity wall and the pocket (= slit length)
  double vestibule_depth_mm = 4.0;      // pocket, radially (leaves tissue - wall - depth = 4 mm outside it)
  double vestibule_height_mm = 8.0;     // pocket, across the slit
  // open_sheet: this articulator is given as its cavity-facing surface only (an open sheet, like the Badin pharynx).
  std::string open_sheet;               // articulator name, "" = none
  // nonmanifold: this articulator gets a hole in its cavity-facing wall and `fins` extra triangles, each on an
  // existing edge (so that edge has three faces: non-manifold) and lying inside the tissue.
  std::string nonmanifold;              // articulator name, "" = none
  double hole_mm = 4.0;                 // side of the (about square) hole, rounded to whole mesh cells
  int fins = 6;

  bool any() const { return wall_patch || gap || seam || vestibule || !open_sheet.empty() || !nonmanifold.empty(); }
};

struct PhantomOptions {
  AreaFunctionMm area_function;               // empty = preset "a"
  double tissue_mm = 10.0;                    // tissue thickness beyond the wall (at the section's axes)
  double bend_radius_mm = 0.0;                // 0 = automatic (>= 25 mm and > 1.15 * (half-depth + tissue))
  std::vector<std::string> branches;          // any of piriform, vallecula, sublingual, interdental
  double gap_mm = 0.0;                        // applied to every seam whose default kind is "gap"
  double overlap_mm = 0.0;                    // applied to every seam whose default kind is "overlap"
  std::vector<SeamSetting> seams;             // per-seam overrides (kind and value)
  double resolution = 1.0;                    // multiplies every mesh's sampling density
  double noise_mm = 0.0;                      // uniform in-plane jitter of non-wall vertices, <= 0.3 mm
  unsigned seed = 1;                          // of the noise
  Eigen::Matrix4d placement = Eigen::Matrix4d::Identity();  // rigid transform applied last (mm)
  std::optional<PhantomCounts> counts;        // reuse the counts of another frame (sequences)
  PhantomDefects defects;                     // none by default
};

struct PhantomSeam {
  std::string name, kind;      // kind: "gap" or "overlap" (value 0 = articulators touch exactly)
  double value_mm = 0;
  int fixed = -1, moving = -1; // articulator indices; the moving one is pulled back (gap) or pushed in (overlap)
  bool longitudinal = false;   // true: the seam is the plane normal to the midline at s_mm; false: angle_deg
  double s_mm = 0, angle_deg = 0, s_begin_mm = 0, s_end_mm = 0;   // angle in the (u, v) section frame
};

struct PhantomBranch {
  std::string name;                        // piriform_left, piriform_right, vallecula, sublingual, interdental_left...
  double s_begin_mm = 0, s_open_mm = 0, s_end_mm = 0;  // blind end, start of the opening into the tube, top
  double pocket_volume_mm3 = 0;            // closed pocket mesh
  double added_volume_mm3 = 0;             // pocket minus its part inside the tube = what it adds to the cavity
};

struct PhantomStation {
  double s_mm = 0, area_mm2 = 0;           // exact area of the designed tube (branches excluded)
  Eigen::Vector3d origin, normal, u, v;    // section plane (after placement)
  double semi_u_mm = 0, semi_v_mm = 0, exponent = 2;  // superellipse of the wall
  bool near_branch = false;                // within 2 mm of a branch's s-range: the cut shows more than the tube
};

// What the defects realised (in the unplaced section frame: s along the midline, angles in the (u, v) frame).
struct PhantomDefectReport {
  std::vector<std::string> applied;        // wall_patch, gap, seam, vestibule, open_sheet, nonmanifold (in that order)
  double patch_s_begin_mm = 0, patch_s_end_mm = 0, patch_width_mm = 0, patch_angle_deg = 0;
  double patch_area_mm2 = 0;               // cavity wall left without a mesh (length x width)
  double seam_s_mm = 0, seam_angle_deg = 0;
  double vestibule_s_begin_mm = 0, vestibule_s_end_mm = 0, vestibule_slit_mm = 0, vestibule_wall_mm = 0;
  double vestibule_volume_mm3 = 0;         // air of pocket and slit outside the tube (not in the truth)
  std::string open_sheet, nonmanifold;
  int hole_faces = 0;                      // wall triangles removed from the non-manifold articulator
  double hole_area_mm2 = 0;
  int nonmanifold_edges = 0;               // edges with three faces
};

struct PhantomResult {
  Scene scene;                             // articulators (closed meshes, mm, placed) and landmarks
  TriMesh cavity;                          // ground-truth cavity (tube + branches), labelled inlet/outlet/wall_k
  std::vector<PhantomStation> stations;    // every mm of the midline, between mesh rings
  std::vector<PhantomSeam> seams;
  std::vector<PhantomBranch> branches;
  PhantomMidline midline;
  PhantomCounts counts;
  double tube_volume_exact_mm3 = 0;        // integral of the area function
  double cavity_volume_expected_mm3 = 0;   // tube_volume_exact + sum of branch added volumes
  double cavity_volume_mesh_mm3 = 0;       // enclosed volume of the cavity mesh
  double tissue_mm = 0;
  AreaFunctionMm area_function;            // the one realised (after defaults)
  double seconds = 0;
  PhantomDefectReport defects;

  // (s, u, v) of a point given after placement.
  Eigen::Vector3d to_tube(const Eigen::Vector3d& p) const;
  // True when p lies in the swept solid [0, L] x outer superellipse (articulators and cavity together).
  bool in_block(const Eigen::Vector3d& p) const;
  Eigen::Matrix4d placement = Eigen::Matrix4d::Identity();
};

// Names of the seams, with their default kinds, in the order PhantomResult::seams lists them.
std::vector<std::pair<std::string, std::string>> phantom_seam_names();
std::vector<std::string> phantom_branch_names();  // piriform, vallecula, sublingual, interdental
std::vector<std::string> phantom_defect_names();  // wall_patch, gap, seam, vestibule, open_sheet, nonmanifold

// Throws InputError for bad options (negative gap, gap wider than the tissue or the tube radius at a seam,
// unknown branch or seam, noise out of range, a tract too short or too wide for the bend) and RunError when a
// boolean operation on the side branches fails. progress (optional) receives fractions in [0, 1].
PhantomResult make_phantom(const PhantomOptions& options, const std::function<void(double)>& progress = {});

// One phantom per frame, areas blended linearly from `from` to `to` (frames >= 2); every frame uses the counts of
// frame 0, so each articulator keeps its connectivity (without branches: the boolean cut of a branch re-meshes).
void make_phantom_sequence(const PhantomOptions& options, const AreaFunctionMm& from, const AreaFunctionMm& to,
                           int frames, const std::function<void(int frame, const PhantomResult&)>& sink);

// Ground-truth properties: area function with planes, volumes, branches, seams, landmarks, parameters.
nlohmann::json ground_truth_json(const PhantomResult& result, const PhantomOptions& options);

// Writes DIR/scene.json, DIR/<articulator>.ply, DIR/ground_truth_cavity.ply and DIR/ground_truth.json (meshes
// in `units`; JSON lengths stay in mm and say so). Creates DIR.
void write_phantom(const PhantomResult& result, const PhantomOptions& options, const std::filesystem::path& dir,
                   Units units = Units::mm);

}  // namespace vtrecon
