// Issue 5's real-data criterion on the ArtiSynth Badin meshes (../shared/meshes/artisynth-badin/, scene
// meshes/artisynth_badin/scene.json): every stretch of consecutive reconstructed planes is lofted and certified on
// its own, and each is measured against the model's own airway (airway_reference.obj, an open tube: distances from
// the stretch's walls to the reference cropped to the stretch's s range and back) and against the watertight lumen
// (volumes by the same planes). The bounds are the figures measured on 2026-12-13 plus a margin; docs/reconstruct.md
// ("Real data: ArtiSynth Badin") explains them. They are loose where the data have no wall (open lateral pharynx,
// no cheeks): the test guards the behaviour, not an accuracy the data cannot give.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_paths.hpp"
#include <vtrecon/cavity/compare_sections.hpp>
#include <vtrecon/cavity/find_stretches.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/scene_io.hpp>

using namespace vtrecon;

namespace {

struct Badin {
  Scene scene;
  ReconstructOptions options;
  FrameResult result;
};

const Badin& badin() {
  static const Badin b = [] {
    Badin x;
    const auto file = test::source_dir() / "meshes" / "artisynth_badin" / "scene.json";
    x.scene = load_scene(file);
    x.options = reconstruct_options_from_json(x.scene.reconstruction, file.string());
    EmbreeScene bvh = build_scene_bvh(x.scene);
    x.result = reconstruct_frame(x.scene, bvh, x.options);
    return x;
  }();
  return b;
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

TEST(Badin, EveryStretchCertifiedAndPlanesDoNotDrop) {
  VTRECON_REQUIRE_SHARED();
  const FrameResult& r = badin().result;
  ASSERT_EQ(r.sections.size(), 87u);
  // Measured: 24 of 87 planes reconstructed (lower pharynx and larynx 1..10, velopharynx 41..45, oral 64..67,
  // 80, 82..85); the rest leak through the open lateral pharynx or the window.
  EXPECT_GE(reconstructed_planes(r), 24);
  // Measured: 4 stretches (planes 1..10, 41..45, 64..67, 82..84 after trimming plane 85), all certified.
  ASSERT_GE(r.stretches.size(), 4u);
  int planes_in_stretches = 0;
  for (const Stretch& st : r.stretches) {
    EXPECT_TRUE(st.certified()) << "planes " << st.first_plane << ".." << st.last_plane << ": " << st.loft_error;
    ASSERT_TRUE(st.certification.has_value());
    EXPECT_TRUE(st.certification->check.closed);
    EXPECT_TRUE(st.certification->check.outward);
    EXPECT_EQ(st.certification->check.self_intersections, 0);
    EXPECT_GT(st.certification->check.volume, 0.0);
    EXPECT_LT(st.s_begin, st.s_end);
    planes_in_stretches += st.last_plane - st.first_plane + 1;
  }
  EXPECT_GE(planes_in_stretches, 22);
  ASSERT_GE(r.longest_stretch, 0);
  EXPECT_EQ(r.surface.num_faces(), r.stretches[r.longest_stretch].surface.num_faces());
  EXPECT_EQ(r.stretches[r.longest_stretch].first_plane, 1);
  EXPECT_EQ(r.stretches[r.longest_stretch].last_plane, 10);
}

TEST(Badin, StretchDistancesToTheAirwayReference) {
  VTRECON_REQUIRE_SHARED();
  const Badin& b = badin();
  const TriMesh reference = load_mesh(test::shared_dir() / "meshes" / "artisynth-badin" / "airway_reference.obj");
  // Measured (mean / p95, mm): stretch -> reference, reference in range -> stretch.
  //   0 (s 2..20, larynx; reference only above z = 40.6)  4.18 / 11.3,  3.80 / 11.7
  //   1 (s 82..89)                                        4.46 / 10.0,  0.90 /  2.9
  //   2 (s 129..134, oral)                                9.92 / 24.9,  0.45 /  1.35
  //   3 (s 164..168, front of the mouth)                 13.9  / 32.4,  8.02 / 18.5
  const double max_to_ref_mean[] = {5.0, 5.5, 12.0, 17.0}, max_to_ref_p95[] = {14.0, 12.5, 30.0, 40.0};
  const double max_from_ref_mean[] = {4.6, 1.2, 0.7, 10.0}, max_from_ref_p95[] = {14.0, 3.6, 1.8, 22.0};
  ASSERT_GE(b.result.stretches.size(), 4u);
  for (size_t k = 0; k < 4; ++k) {
    const Stretch& st = b.result.stretches[k];
    ASSERT_TRUE(st.certified());
    const StretchComparison c = compare_stretch(st.surface, reference, b.result.sections,
                                                {st.first_plane, st.last_plane}, b.options.window_radius);
    EXPECT_GT(c.reference_faces_in_range, 200) << "stretch " << k;
    EXPECT_LT(c.stretch_to_reference.mean, max_to_ref_mean[k]) << "stretch " << k;
    EXPECT_LT(c.stretch_to_reference.p95, max_to_ref_p95[k]) << "stretch " << k;
    EXPECT_LT(c.reference_to_stretch.mean, max_from_ref_mean[k]) << "stretch " << k;
    EXPECT_LT(c.reference_to_stretch.p95, max_from_ref_p95[k]) << "stretch " << k;
  }
}

TEST(Badin, StretchVolumesAgainstTheLumen) {
  VTRECON_REQUIRE_SHARED();
  const Badin& b = badin();
  const TriMesh lumen = load_mesh(test::shared_dir() / "meshes" / "artisynth-badin" / "airway_reference_lumen.obj");
  CompareSectionsOptions co;
  co.window_radius = b.options.window_radius;
  const SectionsComparison sc = compare_sections(b.result.sections, lumen, co);
  ASSERT_EQ(sc.sections.size(), b.result.sections.size());
  // Measured: the three planes of stretch 0 above the lumen's cut (s 16..20 mm) agree within 20 %: 76 / 83,
  // 125 / 154, 202 / 213 mm^2 (reconstruction / lumen).
  for (int i = 8; i <= 10; ++i) {
    ASSERT_GT(sc.sections[i].truth_area, 0.0);
    EXPECT_NEAR(b.result.sections[i].area / sc.sections[i].truth_area, 1.0, 0.25) << "plane " << i;
  }
  // Volumes by the same planes (trapezoids over s), measured (reconstruction / lumen, mm^3): 1463 / 782,
  // 2856 / 883, 2192 / 797, 1900 / 165 -- far too large where the data lack the lateral walls. Bounds guard
  // against that getting worse and against the stretch surfaces drifting from their own sections.
  const double max_ratio[] = {2.2, 3.9, 3.3, 14.0};
  for (size_t k = 0; k < 4; ++k) {
    const Stretch& st = b.result.stretches[k];
    std::vector<double> s, a, t;
    for (int i = st.first_plane; i <= st.last_plane; ++i) {
      s.push_back(b.result.sections[i].s);
      a.push_back(b.result.sections[i].area);
      t.push_back(sc.sections[i].truth_area);
    }
    const double v = volume_by_sections(s, a), vt = volume_by_sections(s, t);
    ASSERT_GT(vt, 0.0) << "stretch " << k;
    EXPECT_LT(v / vt, max_ratio[k]) << "stretch " << k;
    EXPECT_GT(v / vt, 1.0) << "stretch " << k;
    // The lofted surface encloses about what its sections say (ends are flat caps, so within 20 %).
    EXPECT_NEAR(st.certification->check.volume / v, 1.0, 0.2) << "stretch " << k;
  }
}
