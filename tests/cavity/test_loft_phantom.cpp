// Lofting error on the default phantom, isolated from slicing and boundary detection: sections are cut exactly
// from the ground-truth cavity every 1 mm along the midline, lofted, certified and compared with the cavity.
#include <gtest/gtest.h>

#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/loft_branching.hpp>
#include <vtrecon/cavity/loft_tube.hpp>
#include <vtrecon/cavity/refine_sections.hpp>

#include "phantom_sections.hpp"

namespace vtrecon {
namespace {

// The figures go into the test report (--gtest_output=xml) as properties.
void record(const SurfaceComparison& c) {
  ::testing::Test::RecordProperty("mean_mm", std::to_string(c.mean));
  ::testing::Test::RecordProperty("p95_mm", std::to_string(c.p95));
  ::testing::Test::RecordProperty("max_mm", std::to_string(c.max));
  ::testing::Test::RecordProperty("volume_error", std::to_string(c.volume_error));
}

PhantomOptions default_phantom(bool branches) {
  PhantomOptions o;
  o.gap_mm = 0.5;
  o.overlap_mm = 1.0;
  if (branches) o.branches = phantom_branch_names();
  return o;
}

TEST(LoftPhantom, TubeLoftOfTheMainTractMatchesTheGroundTruth) {
  const PhantomResult ph = make_phantom(default_phantom(false));
  const std::vector<Section> s = test::phantom_sections(ph, 1.0);
  ASSERT_GT(s.size(), 100u);
  TubeLoftOptions o;
  o.samples = 128;
  const TubeLoftResult r = loft_tube(s, o);  // certified or throws
  ASSERT_TRUE(r.check.certified());
  const SurfaceComparison c = compare_surfaces(r.mesh, ph.cavity);
  record(c);
  EXPECT_LE(c.mean, 0.02);
  EXPECT_LE(c.p95, 0.06);
  EXPECT_LE(c.max, 0.3);
  EXPECT_LE(std::abs(c.volume_error), 0.002);
}

TEST(LoftPhantom, BranchingLoftKeepsEverySideBranch) {
  const PhantomResult ph = make_phantom(default_phantom(true));
  const std::vector<Section> s = test::phantom_sections(ph, 1.0);
  const BranchingLoftResult r = loft_branching(s);  // certified or throws
  ASSERT_TRUE(r.check.certified());
  EXPECT_EQ(r.check.components, 1);
  EXPECT_EQ(r.diagnostics.isolated_polygons, 0);
  EXPECT_EQ(r.diagnostics.dropped_links, 0);
  // Every branch begins blind below its opening and joins the tract: one capped start per branch.
  EXPECT_EQ(r.diagnostics.branch_starts, static_cast<int>(ph.branches.size()));
  const SurfaceComparison c = compare_surfaces(r.mesh, ph.cavity);
  record(c);
  EXPECT_LE(c.mean, 0.08);
  EXPECT_LE(c.p95, 0.3);
  EXPECT_LE(std::abs(c.volume_error), 0.005);
  EXPECT_LE(c.max, 1.0);
  // Every point of the ground truth, branches included, is close to the loft: no branch is missing.
  EXPECT_LE(c.b_to_a.max, 1.0);
}

// Adaptive planes at topology events and contour steps on exact sections 2 mm apart: each pocket's blind end, its
// opening and the flat top of a merged pocket get planes until they lie in a 0.25 mm slab, which takes the loft's
// largest error (flat caps up to 1.8 mm from the true end) below 0.5 mm.
TEST(LoftPhantom, RefinedBranchingLoftLocalisesTheBranchEnds) {
  const PhantomResult ph = make_phantom(default_phantom(true));
  const std::vector<Section> s = test::phantom_sections(ph, 2.0);
  const MeshView view{ph.cavity.V.data(), ph.cavity.num_vertices(), ph.cavity.F.data(), ph.cavity.num_faces()};
  int calls = 0;
  auto exact = [&](const Plane& plane, const Section&) {
    ++calls;
    return test::section_from_slice(slice_mesh(view, plane).slice, 0.0);
  };
  const RefineSectionsResult refined = refine_sections(s, exact);
  const RefineSectionsDiagnostics& d = refined.diagnostics;
  EXPECT_EQ(d.inserted_planes, calls);
  EXPECT_EQ(d.unresolved, 0);
  EXPECT_EQ(refined.sections.size(), s.size() + d.inserted_planes);
  // Topology: the blind starts of the piriform fossae (one slab for both), the vallecula, the interdental spaces
  // (one slab) and the sublingual cavity; the openings of piriform, vallecula and the oral pockets. Steps: the flat
  // tops of the piriform fossae, the vallecula, the sublingual cavity and the interdental spaces.
  EXPECT_EQ(d.topology_events, 7);
  EXPECT_EQ(d.step_events, 4);
  // Three bisections localise an event in a 2 mm slab; two events in one slab may need a few more.
  EXPECT_LE(d.inserted_planes, 3 * (d.topology_events + d.step_events) + 6);
  for (size_t i = 0; i + 1 < refined.sections.size(); ++i) ASSERT_LT(refined.sections[i].s, refined.sections[i + 1].s);
  const BranchingLoftResult r = loft_branching(refined.sections);  // certified or throws
  EXPECT_EQ(r.check.components, 1);
  EXPECT_EQ(r.diagnostics.branch_starts, static_cast<int>(ph.branches.size()));
  const SurfaceComparison c = compare_surfaces(r.mesh, ph.cavity);
  record(c);
  std::printf("[figures] refined branching loft, exact sections 2 mm apart + %d planes: mean %.4f p95 %.4f max %.4f "
              "volume %.3f%%\n", d.inserted_planes, c.mean, c.p95, c.max, 100 * c.volume_error);
  EXPECT_LE(c.mean, 0.06);
  EXPECT_LE(c.p95, 0.2);
  EXPECT_LE(c.max, 0.5);
  EXPECT_LE(std::abs(c.volume_error), 0.003);
}

}  // namespace
}  // namespace vtrecon
