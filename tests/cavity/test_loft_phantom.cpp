// Lofting error on the default phantom, isolated from slicing and boundary detection: sections are cut exactly
// from the ground-truth cavity every 1 mm along the midline, lofted, certified and compared with the cavity.
#include <gtest/gtest.h>

#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/cavity/loft_branching.hpp>
#include <vtrecon/cavity/loft_tube.hpp>

#include "phantom_sections.hpp"

namespace vtrecon {
namespace {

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
  RecordProperty("mean_mm", std::to_string(c.mean));
  RecordProperty("p95_mm", std::to_string(c.p95));
  RecordProperty("max_mm", std::to_string(c.max));
  RecordProperty("volume_error", std::to_string(c.volume_error));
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
  RecordProperty("mean_mm", std::to_string(c.mean));
  RecordProperty("p95_mm", std::to_string(c.p95));
  RecordProperty("max_mm", std::to_string(c.max));
  RecordProperty("volume_error", std::to_string(c.volume_error));
  EXPECT_LE(c.mean, 0.08);
  EXPECT_LE(c.p95, 0.3);
  EXPECT_LE(std::abs(c.volume_error), 0.005);
  EXPECT_LE(c.max, 1.0);
  // Every point of the ground truth, branches included, is close to the loft: no branch is missing.
  EXPECT_LE(c.b_to_a.max, 1.0);
}

}  // namespace
}  // namespace vtrecon
