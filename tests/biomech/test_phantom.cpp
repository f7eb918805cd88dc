// Phantom generator: the ground truth every accuracy figure is measured against, so each property is measured here.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "mesh_queries.hpp"
#include "test_paths.hpp"
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/scene_io.hpp>

using namespace vtrecon;
using vtrecon::test::cut_mesh;
using vtrecon::test::MeshQuery;

namespace {

PhantomOptions default_options() {
  PhantomOptions o;
  o.area_function = area_function_preset("a");
  o.branches = phantom_branch_names();
  o.gap_mm = 0.5;
  o.overlap_mm = 1.0;
  return o;
}

// The default phantom (branches all, gap 0.5, overlap 1.0) is built once for the suite: it is the expensive one.
const PhantomResult& default_phantom() {
  static const PhantomResult r = make_phantom(default_options());
  return r;
}

int run_tool(const std::string& args) {
  const std::string cmd = "\"" + vtrecon::test::tool_path().string() + "\" " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST(AreaFunctionMm, PresetsAndInterpolation) {
  const AreaFunctionMm a = area_function_preset("a");
  ASSERT_EQ(a.s_mm.size(), 44u);
  EXPECT_NEAR(a.length_mm, 174.603, 1e-3);
  EXPECT_NEAR(a.area_at(a.s_mm[10]), 63.0, 1e-9);          // 0.63 cm^2 at section 11
  EXPECT_NEAR(a.area_at(0.5 * (a.s_mm[0] + a.s_mm[1])), 32.5, 1e-9);
  EXPECT_NEAR(a.area_at(0.0), 45.0, 1e-12);
  // Integral of the piecewise-linear function: close to the uniform-tube sum, not equal.
  double sum = 0;
  for (double x : a.area_mm2) sum += x * 3.96825;
  EXPECT_NEAR(a.integral_mm3() / sum, 1.0, 0.01);
  EXPECT_EQ(area_function_preset("i").s_mm.size(), 42u);
  EXPECT_EQ(area_function_preset("u").s_mm.size(), 46u);
  EXPECT_THROW(area_function_preset("y"), InputError);
}

TEST(AreaFunctionMm, ReadsReferenceCsv) {
  VTRECON_REQUIRE_SHARED();
  const AreaFunctionMm f =
      load_area_function_csv(vtrecon::test::shared_dir() / "reference/areafunctions/story1996_aa.csv");
  const AreaFunctionMm p = area_function_preset("a");
  ASSERT_EQ(f.s_mm.size(), p.s_mm.size());
  for (size_t k = 0; k < f.s_mm.size(); ++k) EXPECT_NEAR(f.area_mm2[k], p.area_mm2[k], 1e-9);
  EXPECT_NEAR(f.length_mm, p.length_mm, 0.01);
}

TEST(AreaFunctionMm, MalformedCsvIsInputError) {
  const auto dir = vtrecon::test::scratch_dir("af_bad");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  EXPECT_THROW(load_area_function_csv(write("h.csv", "foo,bar\n1,2\n3,4\n")), InputError);
  EXPECT_THROW(load_area_function_csv(write("n.csv", "x_cm_from_glottis,area_cm2\n0.2,abc\n0.6,1\n")), InputError);
  EXPECT_THROW(load_area_function_csv(write("z.csv", "x_cm_from_glottis,area_cm2\n0.2,0\n0.6,1\n")), InputError);
  EXPECT_THROW(load_area_function_csv(write("o.csv", "x_cm_from_glottis,area_cm2\n0.6,1\n0.2,1\n")), InputError);
  EXPECT_THROW(load_area_function_csv(write("1.csv", "x_cm_from_glottis,area_cm2\n0.6,1\n")), InputError);
  EXPECT_THROW(load_area_function_csv(dir / "missing.csv"), InputError);
  const AreaFunctionMm ok = load_area_function_csv(write("ok.csv", "s_mm,area_mm2\n2,100\n6,200\n"));
  EXPECT_NEAR(ok.length_mm, 8.0, 1e-12);
  EXPECT_NEAR(ok.integral_mm3(), 2 * 100 + 0.5 * 300 * 4 + 2 * 200, 1e-9);
}

TEST(Phantom, EveryMeshIsCertified) {
  const PhantomResult& r = default_phantom();
  ASSERT_GE(r.scene.articulators.size(), 7u);
  for (const auto& a : r.scene.articulators) {
    const MeshCheck c = check_mesh(a.mesh);
    EXPECT_TRUE(c.certified()) << a.name << ": " << to_json(c).dump();
    EXPECT_GT(c.volume, 1000.0) << a.name;
  }
  const MeshCheck c = check_mesh(r.cavity);
  EXPECT_TRUE(c.certified()) << "cavity: " << to_json(c).dump();
  EXPECT_EQ(r.branches.size(), 6u);
  // Labels: inlet and outlet caps, and a wall label for every articulator that touches the cavity.
  ASSERT_TRUE(r.cavity.has_labels());
  std::set<int> labels(r.cavity.labels.data(), r.cavity.labels.data() + r.cavity.labels.size());
  EXPECT_TRUE(labels.count(surface_label::inlet));
  EXPECT_TRUE(labels.count(surface_label::outlet));
  for (size_t k = 0; k < r.scene.articulators.size(); ++k) EXPECT_TRUE(labels.count(surface_label::wall(int(k)))) << k;
}

TEST(Phantom, VolumeMatchesAreaFunctionIntegral) {
  const PhantomResult& r = default_phantom();
  double added = 0;
  for (const auto& b : r.branches) {
    EXPECT_GT(b.added_volume_mm3, 50.0) << b.name;          // each pocket adds a real cavity
    EXPECT_LT(b.added_volume_mm3, b.pocket_volume_mm3) << b.name;
    added += b.added_volume_mm3;
  }
  const double expected = r.area_function.integral_mm3() + added;
  EXPECT_NEAR(r.cavity_volume_mesh_mm3 / expected, 1.0, 0.005);
  // Without branches the mesh volume is the integral alone.
  PhantomOptions o = default_options();
  o.branches.clear();
  const PhantomResult plain = make_phantom(o);
  EXPECT_NEAR(check_mesh(plain.cavity, {false}).volume / r.area_function.integral_mm3(), 1.0, 0.005);
}

TEST(Phantom, CutAreasMatchTheAreaFunction) {
  const PhantomResult& r = default_phantom();
  int tested = 0, multi = 0;
  double worst = 0;
  for (const auto& st : r.stations) {
    const double radius = 3.0 * std::max(st.semi_u_mm, st.semi_v_mm) + 12.0;
    const auto cut = cut_mesh(r.cavity, st.origin, st.normal, radius);
    if (st.near_branch) {
      multi += cut.loops > 1;
      continue;
    }
    EXPECT_EQ(cut.loops, 1) << "s = " << st.s_mm;
    const double err = std::abs(cut.area / st.area_mm2 - 1.0);
    worst = std::max(worst, err);
    EXPECT_LT(err, 0.01) << "s = " << st.s_mm << " cut " << cut.area << " expected " << st.area_mm2;
    ++tested;
  }
  EXPECT_GT(tested, 100);
  EXPECT_GT(multi, 10);  // sections through the blind pockets show several polygons
  // The tabulated sections themselves (section centres of the CSV), away from the branches.
  const PhantomMidline& ml = r.midline;
  for (size_t k = 0; k < r.area_function.s_mm.size(); ++k) {
    const double s = r.area_function.s_mm[k];
    bool near = false;
    for (const auto& b : r.branches) near |= (s >= b.s_begin_mm - 2 && s <= b.s_end_mm + 2);
    if (near) continue;
    const auto cut = cut_mesh(r.cavity, ml.point(s), ml.tangent(s), 60.0);
    EXPECT_NEAR(cut.area / r.area_function.area_mm2[k], 1.0, 0.01) << "section " << k;
  }
  RecordProperty("worst_area_error", std::to_string(worst));
}

TEST(Phantom, PiriformSectionShowsThreePolygons) {
  const PhantomResult& r = default_phantom();
  const PhantomMidline& ml = r.midline;
  const auto closed = cut_mesh(r.cavity, ml.point(10.1), ml.tangent(10.1), 60.0);
  EXPECT_EQ(closed.loops, 3);  // tube + two piriform fossae
  const auto open = cut_mesh(r.cavity, ml.point(20.1), ml.tangent(20.1), 60.0);
  EXPECT_EQ(open.loops, 1);    // one polygon with two lateral pockets: the fossae open upwards
  EXPECT_GT(open.area, r.area_function.area_at(20.1) * 1.2);
}

TEST(Phantom, LandmarksAtTheTubeEnds) {
  const PhantomResult& r = default_phantom();
  const auto& lm = r.scene.landmarks;
  EXPECT_LT((lm.glottis - r.midline.point(0)).norm(), 1e-9);
  EXPECT_LT((lm.lips - r.midline.point(r.midline.length())).norm(), 1e-9);
  ASSERT_GE(lm.midline.size(), 50u);
  EXPECT_LT((lm.midline.front() - lm.glottis).norm(), 1e-9);
  EXPECT_LT((lm.midline.back() - lm.lips).norm(), 1e-9);
  // The midline bends by 90 degrees: pharynx along +z, mouth along +y.
  EXPECT_NEAR(r.midline.tangent(1.0).dot(Eigen::Vector3d::UnitZ()), 1.0, 1e-12);
  EXPECT_NEAR(r.midline.tangent(r.midline.length() - 1).dot(Eigen::Vector3d::UnitY()), 1.0, 1e-12);
  EXPECT_NEAR(r.midline.length(), r.area_function.length_mm, 1e-9);
}

TEST(Phantom, ArticulatorsAndCavityTileTheBlock) {
  PhantomOptions o = default_options();
  o.branches.clear();
  o.gap_mm = 0;
  o.overlap_mm = 0;
  // Neighbours' chords differ by their sagitta, which falls with the square of the sampling density.
  o.resolution = 1.5;
  const PhantomResult r = make_phantom(o);
  std::vector<MeshQuery> q;
  for (const auto& a : r.scene.articulators) q.emplace_back(a.mesh);
  q.emplace_back(r.cavity);
  Eigen::Vector3d lo = r.cavity.V.colwise().minCoeff(), hi = r.cavity.V.colwise().maxCoeff();
  for (const auto& a : r.scene.articulators) {
    lo = lo.cwiseMin(a.mesh.V.colwise().minCoeff().transpose());
    hi = hi.cwiseMax(a.mesh.V.colwise().maxCoeff().transpose());
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y()), uz(lo.z(), hi.z());
  int n = 0, exactly_one = 0, none = 0;
  while (n < 1000000) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    if (!r.in_block(p)) continue;
    ++n;
    int c = 0;
    for (const auto& m : q) c += m.inside(p);
    exactly_one += c == 1;
    none += c == 0;
  }
  const double frac = static_cast<double>(exactly_one) / n;
  RecordProperty("tile_fraction", std::to_string(frac));
  EXPECT_GE(frac, 0.999) << "in none: " << none << " of " << n;
}

TEST(Phantom, GapAndOverlapWidthsAtEverySeam) {
  const PhantomResult& r = default_phantom();
  const auto& arts = r.scene.articulators;
  std::vector<MeshQuery> q;
  for (const auto& a : arts) q.emplace_back(a.mesh);
  for (const auto& s : r.seams) {
    const TriMesh& mv = arts[s.moving].mesh;
    const MeshQuery& fixed = q[s.fixed];
    // Vertices of the moving articulator's seam face, away from the face's border: tube coordinates tell.
    double min_gap = 1e9, max_pen = 0;
    int count = 0;
    for (int i = 0; i < mv.num_vertices(); ++i) {
      const Eigen::Vector3d p = mv.V.row(i).transpose();
      const Eigen::Vector3d suv = r.to_tube(p);
      if (suv.x() < s.s_begin_mm + 3 || suv.x() > s.s_end_mm - 3) {
        if (!s.longitudinal) continue;
      }
      if (s.longitudinal && std::abs(suv.x() - s.s_mm) > 2.0) continue;
      if (!s.longitudinal) {
        const double phi = std::atan2(suv.z(), suv.y()) * 180.0 / M_PI;
        if (std::abs(std::remainder(phi - s.angle_deg, 360.0)) > 20.0) continue;
      }
      const double d = fixed.distance(p);
      if (d > 3.0) continue;
      if (s.kind == "gap") {
        min_gap = std::min(min_gap, d);
      } else if (fixed.inside(p)) {
        max_pen = std::max(max_pen, d);
      }
      ++count;
    }
    ASSERT_GT(count, 10) << s.name;
    if (s.kind == "gap") {
      EXPECT_NEAR(min_gap, s.value_mm, 0.05) << s.name;
    } else {
      EXPECT_NEAR(max_pen, s.value_mm, 0.05) << s.name;
    }
  }
}

TEST(Phantom, SequenceKeepsConnectivityAndVariesSmoothly) {
  PhantomOptions o;
  o.gap_mm = 0.5;
  o.overlap_mm = 1.0;
  std::vector<PhantomResult> frames;
  make_phantom_sequence(o, area_function_preset("a"), area_function_preset("i"), 30,
                        [&](int, const PhantomResult& r) { frames.push_back(r); });
  ASSERT_EQ(frames.size(), 30u);
  for (size_t k = 1; k < frames.size(); ++k) {
    for (size_t a = 0; a < frames[0].scene.articulators.size(); ++a) {
      const auto& f0 = frames[0].scene.articulators[a].mesh;
      const auto& fk = frames[k].scene.articulators[a].mesh;
      ASSERT_EQ(f0.num_vertices(), fk.num_vertices()) << "frame " << k << " " << f0.name;
      ASSERT_TRUE(f0.F == fk.F) << "frame " << k << " " << f0.name;
    }
    EXPECT_TRUE(frames[0].cavity.F == frames[k].cavity.F);
    const double v0 = frames[k - 1].cavity_volume_mesh_mm3, v1 = frames[k].cavity_volume_mesh_mm3;
    EXPECT_LT(std::abs(v1 / v0 - 1.0), 0.05) << "frame " << k;
  }
  // The sequence really moves: /a/ and /i/ differ in volume by more than 5%.
  EXPECT_GT(std::abs(frames.back().cavity_volume_mesh_mm3 / frames.front().cavity_volume_mesh_mm3 - 1.0), 0.05);
  EXPECT_TRUE(check_mesh(frames[15].scene.articulators[3].mesh).certified());
}

TEST(Phantom, PlacementMovesEverythingRigidly) {
  PhantomOptions o = default_options();
  o.branches.clear();
  const PhantomResult base = make_phantom(o);
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  M.topRightCorner<3, 1>() = Eigen::Vector3d(100, -40, 12);
  o.placement = M;
  const PhantomResult moved = make_phantom(o);
  EXPECT_NEAR(moved.cavity_volume_mesh_mm3, base.cavity_volume_mesh_mm3, 1e-6 * base.cavity_volume_mesh_mm3);
  const Eigen::Vector3d g = M.topLeftCorner<3, 3>() * base.scene.landmarks.glottis + M.topRightCorner<3, 1>();
  EXPECT_LT((moved.scene.landmarks.glottis - g).norm(), 1e-9);
  const Eigen::Vector3d p = moved.stations[80].origin + 2.0 * moved.stations[80].u;
  const Eigen::Vector3d suv = moved.to_tube(p);
  EXPECT_NEAR(suv.x(), moved.stations[80].s_mm, 1e-9);
  EXPECT_NEAR(suv.y(), 2.0, 1e-9);
  EXPECT_TRUE(moved.in_block(moved.stations[80].origin));
}

TEST(Phantom, BadOptionsAreInputErrors) {
  PhantomOptions o;
  o.gap_mm = -0.1;
  EXPECT_THROW(make_phantom(o), InputError);
  o.gap_mm = 6.0;  // wider than the tissue allows
  EXPECT_THROW(make_phantom(o), InputError);
  o.gap_mm = 0;
  o.branches = {"nasal"};
  EXPECT_THROW(make_phantom(o), InputError);
  o.branches.clear();
  o.seams = {{"tongue-nowhere", "gap", 0.2}};
  EXPECT_THROW(make_phantom(o), InputError);
  o.seams = {{"tongue-pharynx", "slit", 0.2}};
  EXPECT_THROW(make_phantom(o), InputError);
}

TEST(PhantomTool, WritesSceneAndGroundTruth) {
  const auto dir = vtrecon::test::scratch_dir("phantom_tool");
  ASSERT_EQ(run_tool("phantom --vowel i --branches piriform --gap 0.3 --units m --out \"" + dir.string() + "\""), 0);
  const Scene scene = load_scene(dir / "scene.json");
  ASSERT_EQ(scene.articulators.size(), 7u);
  std::ifstream in(dir / "ground_truth.json");
  const nlohmann::json gt = nlohmann::json::parse(in);
  EXPECT_EQ(gt["branches"].size(), 2u);
  EXPECT_GT(gt["area_function"].size(), 150u);
  // Meshes in metres; the scene says so, and loading converts back to mm.
  const TriMesh cav = load_mesh(dir / "ground_truth_cavity.ply", {Units::m});
  EXPECT_NEAR(check_mesh(cav, {false}).volume / gt["cavity_volume_mesh_mm3"].get<double>(), 1.0, 1e-6);
  EXPECT_TRUE(cav.has_labels());
  const double glottis_dist = (scene.landmarks.glottis - Eigen::Vector3d::Zero()).norm();
  EXPECT_LT(glottis_dist, 1e-9);
}

TEST(PhantomTool, BadOptionsExitWithCode2) {
  const auto dir = vtrecon::test::scratch_dir("phantom_bad");
  const std::string out = " --out \"" + dir.string() + "/x\"";
  EXPECT_EQ(run_tool("phantom --vowel y" + out), 2);
  EXPECT_EQ(run_tool("phantom --gap -0.5" + out), 2);
  EXPECT_EQ(run_tool("phantom --gap 7" + out), 2);
  std::ofstream(dir / "bad.csv") << "x_cm_from_glottis,area_cm2\n0.2,1.0\n0.6,oops\n";
  EXPECT_EQ(run_tool("phantom --areafunction \"" + (dir / "bad.csv").string() + "\"" + out), 2);
  EXPECT_EQ(run_tool("phantom --from a --to q --frames 3" + out), 2);
  EXPECT_EQ(run_tool("phantom --branches nose" + out), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "x" / "scene.json"));
}

TEST(PhantomTool, DefaultPhantomInTheTreeIsCurrent) {
  const auto scene_file = vtrecon::test::source_dir() / "meshes/phantom_default/scene.json";
  ASSERT_TRUE(std::filesystem::exists(scene_file));
  const Scene scene = load_scene(scene_file);
  const PhantomResult& r = default_phantom();
  ASSERT_EQ(scene.articulators.size(), r.scene.articulators.size());
  for (size_t k = 0; k < scene.articulators.size(); ++k)
    EXPECT_EQ(scene.articulators[k].mesh.num_faces(), r.scene.articulators[k].mesh.num_faces()) << k;
}
