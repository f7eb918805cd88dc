// Issue 15's real-data criterion on the ArtiSynth Badin meshes (../shared/meshes/artisynth-badin/, scene
// meshes/artisynth_badin/scene.json) run as a new user would: only the glottis and lip landmarks, grid
// "auto_midline", default options. One certified surface from the glottis to the lips; per-plane areas and the
// volume by sections against the watertight lumen (airway_reference_lumen.obj) cut by the same planes; distances to
// the model's own airway wall (airway_reference.obj) where an articulator is within 1.5 mm of it. The targets
// (95 % of the planes, one surface, median area error <= 15 %, volume 0.8-1.2) are NOT met yet: the bounds below are
// the figures measured on 2026-12-17 plus a margin, so the test guards them against getting worse; docs/reconstruct.md
// ("Real data: ArtiSynth Badin") gives the figures and what is missing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <iostream>

#include "section_dump.hpp"
#include "test_paths.hpp"
#include <vtrecon/cavity/compare_near_walls.hpp>
#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/compare_sections.hpp>
#include <vtrecon/cavity/find_stretches.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/cavity/trace_clearance_path.hpp>
#include <vtrecon/geom/point_segment.hpp>
#include <vtrecon/geom/slice_mesh.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/self_intersections.hpp>
#include <map>
#include <vtrecon/mesh/scene_io.hpp>

using namespace vtrecon;

namespace {

struct Badin {
  Scene scene;
  ReconstructOptions options;
  FrameResult result;
  SectionsComparison vs_lumen;
};

std::filesystem::path badin_file() { return test::source_dir() / "meshes" / "artisynth_badin" / "scene.json"; }

// hand_midline false: the scene's midline is removed and the grid is auto_midline (the setting).
Badin run_badin(bool hand_midline, bool tube = false) {
  Badin x;
  x.scene = load_scene(badin_file());
  x.options = reconstruct_options_from_json(x.scene.reconstruction, badin_file().string());
  if (tube) x.options.loft = LoftMethod::tube;
  if (!hand_midline) {
    x.scene.landmarks.midline.clear();
    x.options.grid = GridKind::auto_midline;
  }
  EmbreeScene bvh = build_scene_bvh(x.scene);
  x.result = reconstruct_frame(x.scene, bvh, x.options);
  const TriMesh lumen = load_mesh(test::shared_dir() / "meshes" / "artisynth-badin" / "airway_reference_lumen.obj");
  CompareSectionsOptions co;
  co.window_radius_mm = x.options.window_radius_mm;
  x.vs_lumen = compare_sections(x.result.sections, lumen, co);
  return x;
}

const Badin& badin_auto() {
  static const Badin b = run_badin(false);
  return b;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<size_t>(std::floor(q * (v.size() - 1) + 0.5)))];
}

struct AreaFigures {
  int compared = 0;
  double median = 0, p90 = 0, volume_ratio = 0;
};

// Over planes where the lumen has air: |area error| median and p90, and the volume by sections ratio.
AreaFigures area_figures(const Badin& b) {
  AreaFigures f;
  std::vector<double> err, s, a, t;
  for (size_t i = 0; i < b.vs_lumen.sections.size(); ++i) {
    const SectionTruth& st = b.vs_lumen.sections[i];
    if (!(st.truth_area > 0)) continue;
    err.push_back(std::abs(st.area - st.truth_area) / st.truth_area);
    s.push_back(b.result.sections[i].s);
    a.push_back(st.area);
    t.push_back(st.truth_area);
  }
  f.compared = static_cast<int>(err.size());
  f.median = quantile(err, 0.5);
  f.p90 = quantile(err, 0.9);
  if (s.size() >= 2) f.volume_ratio = volume_by_sections(s, a) / volume_by_sections(s, t);
  return f;
}

int reconstructed_planes(const FrameResult& r) {
  int n = 0;
  for (const Section& s : r.sections) n += s.polygons.empty() ? 0 : 1;
  return n;
}

}  // namespace

TEST(Badin, FindStretchesSplitsAtLeakedPlanes) {
  // Pure logic, no data: runs of >= 2 non-empty sections; a lone plane between leaks is no stretch.
  std::vector<Section> s(9);
  for (int i : {1, 2, 3, 5, 7, 8}) s[i].polygons.resize(1);
  const std::vector<PlaneRun> runs = find_stretches(s, 2);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].first, 1);
  EXPECT_EQ(runs[0].last, 3);
  EXPECT_EQ(runs[1].first, 7);
  EXPECT_EQ(runs[1].last, 8);
  EXPECT_EQ(find_stretches(s, 1).size(), 3u);
  EXPECT_DOUBLE_EQ(volume_by_sections(std::vector<double>{0, 2, 4}, std::vector<double>{10, 20, 10}), 60.0);
}

TEST(Badin, AutoMidlineConvergesFromTheTwoLandmarks) {
  VTRECON_REQUIRE_SHARED();
  const FrameResult& r = badin_auto().result;
  ASSERT_TRUE(r.midline.has_value());
  std::cout << "[badin] midline: " << r.midline->iterations << " iterations, converged " << r.midline->converged
            << ", last change " << (r.midline->change.empty() ? -1.0 : r.midline->change.back()) << " mm, "
            << r.midline->message << "\n";
  if (r.midline->symmetry)
    std::cout << "[badin] symmetry plane normal " << r.midline->symmetry->normal.transpose() << ", mean mirror error "
              << r.midline->symmetry->mean_error << " mm\n";
  EXPECT_TRUE(r.midline->converged) << r.midline->message;
  // The mid-sagittal plane of the (symmetric) Badin skeleton is y = 0.
  ASSERT_TRUE(r.midline->symmetry.has_value());
  EXPECT_GT(std::abs(r.midline->symmetry->normal.y()), 0.999);
  EXPECT_LT(r.midline->symmetry->mean_error, 0.5);
  // Through the landmarks of the README: the pharynx at x ~ 136-139 between z 55 and 90, the palate vault near
  // (90, 0, 116-118). Measured: 176 mm long (the hand-placed midline: 178 mm).
  double length = 0, max_x_pharynx = 0, z_vault = 0;
  for (size_t i = 1; i < r.midline->midline.size(); ++i) length += (r.midline->midline[i] - r.midline->midline[i - 1]).norm();
  for (const Eigen::Vector3d& p : r.midline->midline) {
    if (p.z() > 55 && p.z() < 90) max_x_pharynx = std::max(max_x_pharynx, p.x());
    if (std::abs(p.x() - 90) < 3) z_vault = std::max(z_vault, p.z());
  }
  std::cout << "[badin] midline length " << length << " mm, pharynx x " << max_x_pharynx << ", vault z " << z_vault
            << ", crossing plane pairs " << r.crossing_sections.size() << ":";
  for (int c : r.crossing_sections) std::cout << " " << c;
  std::cout << "\n";
  EXPECT_NEAR(length, 176.0, 12.0);
  EXPECT_NEAR(max_x_pharynx, 138.0, 3.0);
  EXPECT_NEAR(z_vault, 116.5, 3.0);
  // Measured: no pair of consecutive planes crosses inside the sections (before uncross_planes: 11 pairs, at the
  // pharynx-oral bend and behind the lips).
  EXPECT_TRUE(r.crossing_sections.empty());
}

TEST(Badin, PlanesReconstructIntoOneCertifiedSurface) {
  VTRECON_REQUIRE_SHARED();
  const FrameResult& r = badin_auto().result;
  const int n = static_cast<int>(r.sections.size());
  const int ok = reconstructed_planes(r);
  int seals = 0;
  for (const Section& s : r.sections) seals += static_cast<int>(s.diagnostics.seals.size());
  std::cout << "[badin] " << ok << " of " << n << " planes reconstructed, " << seals << " seals, "
            << r.stretches.size() << " stretch(es)\n";
  for (const Section& s : r.sections)
    if (s.polygons.empty())
      std::cout << "[badin]   plane " << s.index << " s " << s.s << " leaked (passage " << s.diagnostics.leak_width
                << " mm): " << s.diagnostics.message << "\n";
  // Measured: 89 of 89 (the issue asks for 95 %), in one stretch from the glottis to the lips, certified as lofted
  // by the branching loft (before the neck rules of detect_boundary_sealed it folded where side polygons touch the
  // main one, and the run fell back to a tube through the main polygons).
  EXPECT_GE(ok, 85);
  // Every plane without polygons says why, and a leak names the passage's width.
  for (const Section& s : r.sections) {
    if (s.polygons.empty()) EXPECT_FALSE(s.diagnostics.message.empty()) << "plane " << s.index;
  }
  ASSERT_EQ(r.stretches.size(), 1u);
  int certified = 0;
  for (const Stretch& st : r.stretches) {
    certified += st.certified() ? 1 : 0;
    std::cout << "[badin] stretch " << st.first_plane << ".." << st.last_plane << " certified " << st.certified()
              << ": " << st.loft_error
              << (st.certification && !st.certification->problems.empty() ? st.certification->problems.front() : "")
              << "\n";
    EXPECT_GT(st.surface.num_faces(), 1000);
    ASSERT_TRUE(st.certification.has_value());
    std::cout << "[badin]   self-intersecting pairs " << st.certification->check.self_intersections << "\n";
  }
  ASSERT_TRUE(r.certification.has_value());
  EXPECT_TRUE(r.certification->certified());
  EXPECT_EQ(r.stretches[0].first_plane, 0);
  EXPECT_EQ(r.stretches[0].last_plane, n - 1);
  EXPECT_GE(seals, 60);
  (void)certified;
}

TEST(Badin, AreasAndVolumeAgainstTheLumen) {
  VTRECON_REQUIRE_SHARED();
  const AreaFigures f = area_figures(badin_auto());
  std::cout << "[badin] vs lumen over " << f.compared << " planes: |area error| median " << f.median << ", p90 "
            << f.p90 << ", volume by sections ratio " << f.volume_ratio << "\n";
  // Measured: median 0.55, p90 1.45, volume ratio 1.49 (before the neck rules of detect_boundary_sealed: 0.64,
  // 2.19, 1.60; before the open-chain, seed and virtual-wall rules: 1.00, 3.13, 2.06; with GC's pocket rule on,
  // gc.pocket_neck_ratio 0.5, which is off by default: 0.47, 1.35, 1.47). The sections are still larger than the
  // lumen: the model's airway skin runs inside the space the articulators bound (narrower than the tongue-palate
  // space in the oral cavity, no lateral pharynx walls), and no articulator marks where (targets: 0.15, 0.50,
  // 0.8-1.2).
  EXPECT_GE(f.compared, 78);
  EXPECT_LE(f.median, 0.65);
  EXPECT_LE(f.p90, 1.7);
  EXPECT_GE(f.volume_ratio, 1.2);
  EXPECT_LE(f.volume_ratio, 1.7);
}

TEST(Badin, WallsWhereTheModelHasThem) {
  VTRECON_REQUIRE_SHARED();
  const Badin& b = badin_auto();
  ASSERT_GT(b.result.surface.num_faces(), 0);
  const TriMesh reference = load_mesh(test::shared_dir() / "meshes" / "artisynth-badin" / "airway_reference.obj");
  const EmbreeScene bvh = build_scene_bvh(b.scene);
  const NearWallComparison c = compare_near_walls(b.result.surface, reference, bvh);
  const WallFractions w = wall_fractions(b.result.surface);
  std::cout << "[badin] reference wall within 1.5 mm of an articulator: " << c.reference_fraction_near
            << "; -> reconstruction mean " << c.reference_to_reconstruction.mean << " p95 "
            << c.reference_to_reconstruction.p95 << " mm; reconstruction (near) -> reference mean "
            << c.reconstruction_to_reference.mean << " p95 " << c.reconstruction_to_reference.p95
            << " mm; wall fraction " << w.wall_fraction << "\n";
  // Measured on the one surface (branching, no tube fallback since the neck rules): its samples near an articulator
  // lie 2.45 mm (p95 8.3) from the model's airway skin (target 0.5 / 2; with the tube fallback before: 2.20 / 7.4;
  // before that 3.12 / 10.0); reference -> reconstruction covers the whole reference, side branches
  // (the piriform fossae, left out by the tube) included, so it is reported, not bounded.
  EXPECT_LE(c.reconstruction_to_reference.mean, 2.8);
  EXPECT_LE(c.reconstruction_to_reference.p95, 9.5);
  EXPECT_GT(w.wall_fraction, 0.5);
  EXPECT_LT(w.wall_fraction, 1.0);
}

// Stable under motion (issue 15): moving the tongue by 0.1 mm moves the reconstructed surface by about that much.
// The grid is held fixed (the first run's planes, as a sequence does) so only the detection and the loft can react.
TEST(Badin, TenthOfAMillimetreOfTongueMotionMovesTheSurfaceByAboutThat) {
  VTRECON_REQUIRE_SHARED();
  const Badin& b = badin_auto();
  ASSERT_TRUE(b.result.certification && b.result.certification->certified());
  Scene moved = b.scene;
  for (Articulator& a : moved.articulators)
    if (a.role == Role::tongue) a.mesh.V.col(0).array() += 0.1;
  ReconstructOptions o = b.options;
  o.grid = GridKind::midline;
  moved.landmarks.midline.clear();
  for (const GridPlane& gp : b.result.grid.planes) moved.landmarks.midline.push_back(gp.plane.origin);
  Scene same = b.scene;
  same.landmarks.midline = moved.landmarks.midline;
  const FrameResult r0 = reconstruct_frame(same, build_scene_bvh(same), o);
  const FrameResult r1 = reconstruct_frame(moved, build_scene_bvh(moved), o);
  ASSERT_TRUE(r0.certification && r0.certification->certified());
  ASSERT_TRUE(r1.certification && r1.certification->certified());
  const SurfaceComparison c = compare_surfaces(r1.surface, r0.surface);
  int changed_seals = 0;
  for (size_t i = 0; i < r0.sections.size() && i < r1.sections.size(); ++i)
    changed_seals += r0.sections[i].diagnostics.seals.size() != r1.sections[i].diagnostics.seals.size() ? 1 : 0;
  // Per plane: the in-plane distance from the moved section's outline to the first one (where neither plane's seals
  // changed in number, no seal event happened there).
  double worst_steady = 0;
  int steady = 0;
  for (size_t i = 0; i < r0.sections.size() && i < r1.sections.size(); ++i) {
    const Section& a = r0.sections[i];
    const Section& m = r1.sections[i];
    if (a.polygons.empty() || m.polygons.empty() || a.diagnostics.seals.size() != m.diagnostics.seals.size()) continue;
    ++steady;
    double far = 0;
    for (const SectionPolygon& mp : m.polygons)
      for (const Point2& q : mp.shape.outer) {
        double best = 1e300;
        for (const SectionPolygon& ap : a.polygons)
          for (size_t k = 0; k < ap.shape.outer.size(); ++k)
            best = std::min(best, point_segment_distance(q, ap.shape.outer[k],
                                                         ap.shape.outer[(k + 1) % ap.shape.outer.size()]));
        far = std::max(far, best);
      }
    if (far > worst_steady) std::cout << "[badin]   plane " << i << " outline moved up to " << far << " mm\n";
    worst_steady = std::max(worst_steady, far);
  }
  std::cout << "[badin] " << steady << " planes without a seal event: outlines moved at most " << worst_steady
            << " mm\n";
  std::cout << "[badin] tongue moved 0.1 mm: surface moved mean " << c.mean << " p95 " << c.p95 << " max " << c.max
            << " mm; planes whose seal count changed " << changed_seals << "\n";
  // Measured: mean 0.12 mm, p95 0.55, max 6.8 mm, 1 plane changes its seal count (before the neck rules of
  // detect_boundary_sealed: 1.0, 6.3, 18 mm and 9 planes: the seal carried from a neighbour landed elsewhere when
  // the escape route jumped between candidate chords). The issue asks for about 0.1 mm away from reported events:
  // the mean is there, the tail is not; the bounds guard the figures measured on 2026-12-17.
  EXPECT_LE(c.mean, 0.3);
  EXPECT_LE(c.p95, 1.2);
}

// Development aid (skipped unless VTRECON_DUMP_SECTIONS names a folder): each plane's cut, region and seals as JSON.
TEST(Badin, DumpSections) {
  const char* dir = std::getenv("VTRECON_DUMP_SECTIONS");
  if (!dir) GTEST_SKIP() << "set VTRECON_DUMP_SECTIONS=DIR to write the sections";
  VTRECON_REQUIRE_SHARED();
  static const Badin tube = std::getenv("VTRECON_DUMP_TUBE") ? run_badin(false, true) : Badin{};
  const Badin& b = std::getenv("VTRECON_DUMP_TUBE") ? tube : badin_auto();
  const TriMesh lumen = load_mesh(test::shared_dir() / "meshes" / "artisynth-badin" / "airway_reference_lumen.obj");
  const MeshView lv{lumen.V.data(), lumen.num_vertices(), lumen.F.data(), lumen.num_faces()};
  for (size_t i = 0; i < b.result.sections.size(); ++i) {
    const Section& s = b.result.sections[i];
    nlohmann::json j = test::section_dump_json(s, b.result.slices[i]);
    j["lumen"] = b.vs_lumen.sections[i].truth_area;
    for (const SlicePolyline& c : slice_mesh(lv, s.plane, 99).slice.chains)
      j["lumen_chains"].push_back(test::points_json(c.points));
    std::ofstream(std::string(dir) + "/plane_" + std::to_string(i) + ".json") << j.dump();
  }
  // Where the surface intersects itself: per pair, the plane whose midline point is nearest to the first face.
  std::map<int, int> per_plane;
  const TriMesh& m = b.result.surface;
  for (const auto& [f, g] : find_self_intersections(m)) {
    (void)g;
    const Eigen::Vector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0;
    int best = 0;
    for (size_t i = 0; i < b.result.sections.size(); ++i)
      if ((b.result.sections[i].plane.origin - c).norm() < (b.result.sections[best].plane.origin - c).norm())
        best = static_cast<int>(i);
    ++per_plane[best];
  }
  std::ofstream out(std::string(dir) + "/self_intersections.txt");
  for (const auto& [k, v] : per_plane) out << k << " " << v << "\n";
}

// The clearance path on Badin's articulators, from the two landmarks: up the pharynx and under the palate, about as
// long as the hand-placed midline (178 mm), never through the tongue. Measured: 185 mm, min clearance 1.12 mm.
TEST(Badin, ClearancePathRunsUpThePharynxAndUnderThePalate) {
  VTRECON_REQUIRE_SHARED();
  Scene scene = load_scene(badin_file());
  scene.landmarks.midline.clear();
  const EmbreeScene bvh = build_scene_bvh(scene);
  const ClearancePath p = trace_clearance_path(bvh, scene.landmarks, {0, 1, 0});
  ASSERT_TRUE(p.found) << p.message;
  double max_x_pharynx = 0, z_vault = 0;
  for (const Eigen::Vector3d& q : p.points) {
    if (q.z() > 55 && q.z() < 90) max_x_pharynx = std::max(max_x_pharynx, q.x());
    if (std::abs(q.x() - 90) < 3) z_vault = std::max(z_vault, q.z());
  }
  std::cout << "[badin] clearance path " << p.length_mm << " mm, pharynx x " << max_x_pharynx << ", vault z "
            << z_vault << ", min clearance " << p.min_clearance_on_path_mm << " mm\n";
  EXPECT_NEAR(p.length_mm, 178.0, 18.0);
  EXPECT_NEAR(max_x_pharynx, 138.0, 4.0);
  EXPECT_NEAR(z_vault, 116.5, 4.0);
  EXPECT_GT(p.min_clearance_on_path_mm, 0.5);
}

// Badin scaled by 0.9 about the origin (a smaller head): the march from the glottis turns into the valleculae and
// never reaches the lips, or (with the meshes rounded to 9 digits) its estimate loops through the tongue (363 mm
// for a 92 mm glottis-lips distance); the chord it fell back to runs through the tongue. The automatic first guess
// takes the clearance path in both cases; the estimate converges and the surface is certified.
TEST(Badin, ScaledByNineTenthsStartsFromTheClearancePath) {
  VTRECON_REQUIRE_SHARED();
  Scene scene = load_scene(badin_file());
  ReconstructOptions o = reconstruct_options_from_json(scene.reconstruction, badin_file().string());
  scene.landmarks.midline.clear();
  o.grid = GridKind::auto_midline;
  const double k = 0.9;
  for (Articulator& a : scene.articulators) a.mesh.V *= k;
  scene.landmarks.glottis *= k;
  scene.landmarks.lips *= k;
  o.window_radius_mm *= k;
  const EmbreeScene bvh = build_scene_bvh(scene);
  const FrameResult r = reconstruct_frame(scene, bvh, o);
  ASSERT_TRUE(r.midline.has_value());
  std::cout << "[badin 0.9] midline: first guess " << r.midline->first_guess << ", " << r.midline->iterations
            << " iterations, length ratio " << r.midline->length_ratio << "; " << r.midline->message << "\n";
  EXPECT_EQ(r.midline->first_guess, "clearance_path");
  EXPECT_TRUE(r.midline->converged) << r.midline->message;
  EXPECT_NE(r.midline->message.find("from the clearance path"), std::string::npos);
  EXPECT_LT(r.midline->length_ratio, 1.8);
  ASSERT_EQ(r.stretches.size(), 1u);
  ASSERT_TRUE(r.certification.has_value()) << r.loft_error;
  EXPECT_TRUE(r.certification->certified()) << r.loft_error;
  EXPECT_TRUE(r.leaked_planes.empty());
}
