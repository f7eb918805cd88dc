// Phantoms with the defects of real models (issue 15): each defect is measured on the articulator meshes, and the
// ground-truth cavity is checked to be exactly the one of the same phantom without the defect.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "mesh_queries.hpp"
#include "test_paths.hpp"
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/io.hpp>

using namespace vtrecon;
using vtrecon::test::MeshQuery;

namespace {

constexpr double kPi = 3.14159265358979323846;

PhantomOptions base_options(const std::string& vowel) {
  PhantomOptions o;
  o.area_function = area_function_preset(vowel);
  o.gap_mm = 0.5;
  o.overlap_mm = 1.0;
  return o;
}

const PhantomResult& plain(const std::string& vowel) {
  static const PhantomResult a = make_phantom(base_options("a")), i = make_phantom(base_options("i"));
  return vowel == "a" ? a : i;
}

// The truth does not move by a bit: same vertices, faces, labels.
void expect_same_truth(const PhantomResult& r, const PhantomResult& ref) {
  EXPECT_TRUE(r.cavity.V == ref.cavity.V);
  EXPECT_TRUE(r.cavity.F == ref.cavity.F);
  EXPECT_TRUE(r.cavity.labels == ref.cavity.labels);
  EXPECT_EQ(r.cavity_volume_mesh_mm3, ref.cavity_volume_mesh_mm3);
}

const Articulator& art(const PhantomResult& r, const std::string& name) {
  for (const auto& a : r.scene.articulators)
    if (a.name == name) return a;
  throw std::runtime_error("no articulator " + name);
}

// Wall shape at s (the station nearest to s) and a point `depth` mm beyond the wall at polar angle psi.
const PhantomStation& station_near(const PhantomResult& r, double s) {
  size_t best = 0;
  for (size_t k = 0; k < r.stations.size(); ++k)
    if (std::abs(r.stations[k].s_mm - s) < std::abs(r.stations[best].s_mm - s)) best = k;
  return r.stations[best];
}
double wall_radius(const PhantomStation& st, double psi) {
  const double n = st.exponent;
  const double c = std::abs(std::cos(psi)) / st.semi_u_mm, s = std::abs(std::sin(psi)) / st.semi_v_mm;
  return std::pow(std::pow(c, n) + std::pow(s, n), -1.0 / n);
}
Eigen::Vector3d beyond_wall(const PhantomResult& r, double s, double psi, double depth) {
  const double rad = wall_radius(station_near(r, s), psi) + depth;
  const PhantomMidline& ml = r.midline;
  return ml.point(s) + rad * std::cos(psi) * ml.lateral() + rad * std::sin(psi) * ml.normal(s);
}
double wall_arc(const PhantomStation& st, double p0, double p1) {
  double len = 0;
  const int n = 4000;
  auto at = [&](double p) -> Eigen::Vector2d { return wall_radius(st, p) * Eigen::Vector2d(std::cos(p), std::sin(p)); };
  for (int q = 0; q < n; ++q) len += (at(p0 + (p1 - p0) * (q + 1) / n) - at(p0 + (p1 - p0) * q / n)).norm();
  return len;
}

// Smallest distance from the moving articulator's vertices near a seam to the fixed one.
double seam_gap(const PhantomResult& r, const PhantomSeam& s) {
  const TriMesh& mv = r.scene.articulators[s.moving].mesh;
  const MeshQuery fixed(r.scene.articulators[s.fixed].mesh);
  double best = 1e9;
  for (int i = 0; i < mv.num_vertices(); ++i) {
    const Eigen::Vector3d p = mv.V.row(i).transpose();
    const Eigen::Vector3d suv = r.to_tube(p);
    if (s.longitudinal) {
      if (std::abs(suv.x() - s.s_mm) > s.value_mm + 2.0) continue;
    } else {
      if (suv.x() < s.s_begin_mm + 3 || suv.x() > s.s_end_mm - 3) continue;
      const double phi = std::atan2(suv.z(), suv.y()) * 180.0 / kPi;
      if (std::abs(std::remainder(phi - s.angle_deg, 360.0)) > 40.0) continue;
    }
    best = std::min(best, fixed.distance(p));
  }
  return best;
}

int run_tool(const std::string& args) {
  const std::string cmd = "\"" + vtrecon::test::tool_path().string() + "\" " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST(PhantomDefects, WallPatchIsAWindowOfTheAskedSize) {
  PhantomOptions o = base_options("i");
  o.defects.wall_patch = true;
  const PhantomResult r = make_phantom(o);
  expect_same_truth(r, plain("i"));
  const auto& d = r.defects;
  ASSERT_EQ(d.applied, std::vector<std::string>{"wall_patch"});
  EXPECT_NEAR(d.patch_s_end_mm - d.patch_s_begin_mm, 30.0, 1e-9);
  for (const char* name : {"pharynx", "velum"}) {
    const MeshCheck c = check_mesh(art(r, name).mesh);
    EXPECT_TRUE(c.certified()) << name << ": " << to_json(c).dump();
  }
  const MeshQuery ph(art(r, "pharynx").mesh), ve(art(r, "velum").mesh);
  auto tissue = [&](const Eigen::Vector3d& p) { return ph.inside(p) || ve.inside(p); };
  const double psi_c = d.patch_angle_deg * kPi / 180.0, sc = 0.5 * (d.patch_s_begin_mm + d.patch_s_end_mm);
  // Along the midline, 3 mm deep in the tissue at the centre angle: no articulator over the patch's length.
  double lo = sc, hi = sc;
  while (!tissue(beyond_wall(r, lo - 0.01, psi_c, 3.0)) && lo > sc - 40) lo -= 0.01;
  while (!tissue(beyond_wall(r, hi + 0.01, psi_c, 3.0)) && hi < sc + 40) hi += 0.01;
  RecordProperty("patch_length_mm", std::to_string(hi - lo));
  EXPECT_NEAR(hi - lo, 30.0, 0.1);
  // Across, just beyond the wall, at a station in the pharynx part of the patch: the arc without a mesh is 15 mm.
  const PhantomStation& st = station_near(r, d.patch_s_begin_mm + 7.0);
  double a = psi_c, b = psi_c;
  while (!tissue(beyond_wall(r, st.s_mm, a - 0.0005, 0.2)) && a > psi_c - 3) a -= 0.0005;
  while (!tissue(beyond_wall(r, st.s_mm, b + 0.0005, 0.2)) && b < psi_c + 3) b += 0.0005;
  const double width = wall_arc(st, a, b);
  RecordProperty("patch_width_mm", std::to_string(width));
  EXPECT_NEAR(width, 15.0, 0.3);
  // Through the whole tissue: a ray from the wall to beyond the outer surface meets no articulator.
  for (double depth = 0.1; depth < r.tissue_mm + 3; depth += 0.25)
    EXPECT_FALSE(tissue(beyond_wall(r, st.s_mm, psi_c, depth))) << depth;
  // Outside the patch the wall is covered as before.
  EXPECT_TRUE(tissue(beyond_wall(r, d.patch_s_begin_mm - 2.0, psi_c, 3.0)));
  EXPECT_TRUE(tissue(beyond_wall(r, st.s_mm, psi_c - kPi / 3, 3.0)));
}

TEST(PhantomDefects, WallPatchTooWideForTheTractIsAnInputError) {
  PhantomOptions o = base_options("a");  // /a/ has a narrow pharynx (wall arc ~ 13 mm)
  o.defects.wall_patch = true;
  EXPECT_THROW(make_phantom(o), InputError);
}

TEST(PhantomDefects, GapsOf2And4And8mm) {
  PhantomOptions o = base_options("a");
  o.defects.gap = true;
  const PhantomResult r = make_phantom(o);
  expect_same_truth(r, plain("a"));
  int measured = 0;
  for (size_t k = 0; k < o.defects.gap_seams.size(); ++k)
    for (const auto& s : r.seams) {
      if (s.name != o.defects.gap_seams[k]) continue;
      EXPECT_EQ(s.kind, "gap");
      EXPECT_DOUBLE_EQ(s.value_mm, o.defects.gap_widths_mm[k]);
      const double g = seam_gap(r, s);
      RecordProperty("gap_" + s.name, std::to_string(g));
      EXPECT_NEAR(g, o.defects.gap_widths_mm[k], 0.05) << s.name;
      ++measured;
    }
  EXPECT_EQ(measured, 3);
  for (const auto& a : r.scene.articulators) EXPECT_TRUE(check_mesh(a.mesh).certified()) << a.name;
}

TEST(PhantomDefects, SeamCrossesTheSectionPlanesAtTheAskedAngle) {
  for (double angle : {10.0, 30.0}) {
    PhantomOptions o = base_options("a");
    o.defects.seam = true;
    o.defects.seam_angle_deg = angle;
    const PhantomResult r = make_phantom(o);
    expect_same_truth(r, plain("a"));
    EXPECT_DOUBLE_EQ(r.defects.seam_s_mm, 20.0);
    // End faces at the larynx seam: normals far from the wall's (|n.t| > 0.7); their angle to the midline tangent
    // is the seam's angle to the section planes.
    for (const char* name : {"larynx", "pharynx", "tongue"}) {
      const TriMesh& m = art(r, name).mesh;
      int count = 0;
      double worst = 0;
      for (int f = 0; f < m.num_faces(); ++f) {
        const Eigen::Vector3d A = m.V.row(m.F(f, 0)), B = m.V.row(m.F(f, 1)), C = m.V.row(m.F(f, 2));
        const Eigen::Vector3d cen = (A + B + C) / 3.0;
        const double s = r.to_tube(cen).x();
        if (std::abs(s - 20.0) > 12.0) continue;  // not the glottis end at s = 0
        const Eigen::Vector3d n = (B - A).cross(C - A).normalized();
        const double c = std::abs(n.dot(r.midline.tangent(s)));
        if (c < 0.7) continue;
        const double deg = std::acos(std::min(1.0, c)) * 180.0 / kPi;
        worst = std::max(worst, std::abs(deg - angle));
        ++count;
      }
      EXPECT_GT(count, 20) << name;
      EXPECT_LT(worst, 0.2) << name << " at " << angle << " deg";
      EXPECT_TRUE(check_mesh(m).certified()) << name;
    }
    // The slit stays 0.5 mm wide, measured perpendicular to the tilted seam.
    for (const auto& s : r.seams)
      if (s.name == "larynx-pharynx") {
        PhantomSeam wide = s;
        wide.value_mm = 20.0;  // the tilted seam spans +-(a + T) tan(angle) around s = 20 mm
        EXPECT_NEAR(seam_gap(r, wide), 0.5, 0.05) << angle;
      }
  }
}

TEST(PhantomDefects, VestibuleIsAPocketBehindASlitOutsideTheTruth) {
  PhantomOptions o = base_options("a");
  o.defects.vestibule = true;
  const PhantomResult r = make_phantom(o);
  expect_same_truth(r, plain("a"));
  const auto& d = r.defects;
  const PhantomStation& st = station_near(r, 0.5 * (d.vestibule_s_begin_mm + d.vestibule_s_end_mm));
  const MeshQuery md(art(r, "mandible").mesh), cav(r.cavity), md0(art(plain("a"), "mandible").mesh);
  EXPECT_TRUE(check_mesh(art(r, "mandible").mesh).certified());
  auto at = [&](double u) -> Eigen::Vector3d { return st.origin + u * st.u; };  // on the slit's mid-plane v = 0
  const double A = st.semi_u_mm;
  // The slit: air through the wall tissue, 1.5 mm wide.
  for (double u = A + 0.3; u < A + o.defects.vestibule_wall_mm - 0.3; u += 0.2) {
    EXPECT_FALSE(md.inside(at(u))) << u;
    EXPECT_NEAR(2.0 * md.distance(at(u)), 1.5, 0.05) << u;
    EXPECT_TRUE(md0.inside(at(u))) << u;  // tissue without the defect
  }
  // The pocket: air, closed by tissue beyond it, and not part of the truth.
  const double pocket = A + o.defects.vestibule_wall_mm + 0.5 * o.defects.vestibule_depth_mm;
  EXPECT_FALSE(md.inside(at(pocket)));
  EXPECT_FALSE(cav.inside(at(pocket)));
  EXPECT_NEAR(md.distance(at(pocket)), 2.0, 0.05);
  EXPECT_TRUE(md.inside(at(A + o.defects.vestibule_wall_mm + o.defects.vestibule_depth_mm + 1.0)));
  const double expected = o.defects.vestibule_length_mm *
                          (o.defects.vestibule_depth_mm * o.defects.vestibule_height_mm +
                           o.defects.vestibule_slit_mm * o.defects.vestibule_wall_mm);
  EXPECT_NEAR(d.vestibule_volume_mm3 / expected, 1.0, 0.02);
}

TEST(PhantomDefects, OpenSheetIsTheWallAlone) {
  PhantomOptions o = base_options("a");
  o.defects.open_sheet = "pharynx";
  const PhantomResult r = make_phantom(o);
  expect_same_truth(r, plain("a"));
  const TriMesh& m = art(r, "pharynx").mesh;
  const MeshCheck c = check_mesh(m, {false});
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.boundary_loops, 1);
  EXPECT_TRUE(c.manifold);
  EXPECT_TRUE(c.oriented);
  EXPECT_EQ(c.faces, 2 * r.counts.stations[1] * r.counts.columns[1]);
  // Every vertex on the true wall; normals towards the cavity.
  const MeshQuery cav(r.cavity);
  double worst = 0;
  for (int i = 0; i < m.num_vertices(); ++i) worst = std::max(worst, cav.distance(m.V.row(i).transpose()));
  EXPECT_LT(worst, 0.05);
  int towards = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d A = m.V.row(m.F(f, 0)), B = m.V.row(m.F(f, 1)), C = m.V.row(m.F(f, 2));
    const Eigen::Vector3d cen = (A + B + C) / 3.0;
    towards += (B - A).cross(C - A).dot(r.midline.point(r.to_tube(cen).x()) - cen) > 0;
  }
  EXPECT_EQ(towards, m.num_faces());
}

TEST(PhantomDefects, NonManifoldArticulatorHasAHoleAndFins) {
  PhantomOptions o = base_options("a");
  o.defects.nonmanifold = "velum";
  o.defects.fins = 6;
  o.defects.hole_mm = 4.0;
  const PhantomResult r = make_phantom(o);
  expect_same_truth(r, plain("a"));
  const MeshCheck c = check_mesh(art(r, "velum").mesh, {false});
  EXPECT_EQ(c.non_manifold_edges, 6);
  EXPECT_EQ(r.defects.nonmanifold_edges, 6);
  EXPECT_FALSE(c.closed);
  // The hole: one loop around hole_faces wall triangles of about 4 x 4 mm; each fin adds two border edges.
  EXPECT_GT(r.defects.hole_faces, 2);
  EXPECT_NEAR(r.defects.hole_area_mm2, 16.0, 6.0);
  EXPECT_GE(c.boundary_loops, 1);
  const MeshCheck c0 = check_mesh(art(plain("a"), "velum").mesh, {false});
  EXPECT_EQ(c0.non_manifold_edges, 0);
  EXPECT_TRUE(c0.closed);
}

TEST(PhantomDefects, BadDefectOptionsAreInputErrors) {
  PhantomOptions o = base_options("a");
  o.defects.seam = true;
  o.defects.seam_angle_deg = 60;
  EXPECT_THROW(make_phantom(o), InputError);
  o = base_options("a");
  o.defects.gap = true;
  o.defects.gap_widths_mm = {2.0};
  EXPECT_THROW(make_phantom(o), InputError);
  o = base_options("a");
  o.defects.open_sheet = "skull";
  EXPECT_THROW(make_phantom(o), InputError);
  o = base_options("a");
  o.defects.vestibule = true;
  o.branches = {"interdental"};
  EXPECT_THROW(make_phantom(o), InputError);
  o = base_options("a");
  o.defects.open_sheet = "pharynx";
  o.branches = {"piriform"};  // a boolean on an open sheet
  EXPECT_THROW(make_phantom(o), InputError);
}

TEST(PhantomDefects, ToolWritesTheDefectsAndTheSameTruth) {
  const auto dir = vtrecon::test::scratch_dir("phantom_defects_tool");
  ASSERT_EQ(run_tool("phantom --gap 0.5 --overlap 1.0 --out \"" + (dir / "plain").string() + "\""), 0);
  ASSERT_EQ(run_tool("phantom --gap 0.5 --overlap 1.0 --defect vestibule,open_sheet,nonmanifold,gap --out \"" +
                     (dir / "d").string() + "\""),
            0);
  std::ifstream in(dir / "d" / "ground_truth.json");
  const nlohmann::json gt = nlohmann::json::parse(in);
  ASSERT_TRUE(gt.contains("defects"));
  EXPECT_EQ(gt["defects"]["applied"].size(), 4u);
  EXPECT_FALSE(gt["defects"]["vestibule"]["in_truth"].get<bool>());
  EXPECT_EQ(gt["defects"]["nonmanifold"]["nonmanifold_edges"].get<int>(), 6);
  const TriMesh a = load_mesh(dir / "plain" / "ground_truth_cavity.ply"), b = load_mesh(dir / "d" / "ground_truth_cavity.ply");
  EXPECT_TRUE(a.V == b.V);
  EXPECT_TRUE(a.F == b.F);
  const TriMesh sheet = load_mesh(dir / "d" / "pharynx.ply");
  EXPECT_GT(check_mesh(sheet, {false}).boundary_edges, 0);
  EXPECT_EQ(run_tool("phantom --defect bogus --out \"" + (dir / "x").string() + "\""), 2);
  EXPECT_EQ(run_tool("phantom --defect wall_patch --out \"" + (dir / "x").string() + "\""), 2);  // /a/: too narrow
  EXPECT_FALSE(std::filesystem::exists(dir / "x" / "scene.json"));
}
