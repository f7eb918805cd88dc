// Adaptive planes at topology events and contour steps (refine_sections.hpp) on analytic cavities whose events are
// known exactly: where planes go, how far the loft's caps end up from the true event, and how failures are counted.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include <vtrecon/cavity/loft_branching.hpp>
#include <vtrecon/cavity/refine_sections.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>

namespace vtrecon {
namespace {

constexpr double kPi = std::numbers::pi;

SectionPolygon disk(double cx, double cy, double r, int n) {
  SectionPolygon p;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n;
    p.shape.outer.emplace_back(cx + r * std::cos(t), cy + r * std::sin(t));
  }
  p.shape.outer_labels.assign(n, 0);
  return p;
}

// A cavity given as a function z -> polygons on the plane z (normal +z, u = x).
using Cavity = std::function<std::vector<SectionPolygon>(double)>;

Section section_of(const Cavity& cavity, const Plane& plane) {
  Section s;
  s.plane = plane;
  s.s = plane.origin.z();
  s.polygons = cavity(plane.origin.z());
  update_measures(s);
  return s;
}

std::vector<Section> sections_of(const Cavity& cavity, double z0, double z1, double step) {
  std::vector<Section> out;
  for (double z = z0; z <= z1 + 1e-9; z += step)
    out.push_back(section_of(cavity, Plane::from_normal({0, 0, z}, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX())));
  return out;
}

DetectSectionFn detector(const Cavity& cavity, int* calls = nullptr) {
  return [cavity, calls](const Plane& plane, const Section&) {
    if (calls) ++*calls;
    return section_of(cavity, plane);
  };
}

// Main tract r = 5 from z = 0 to 20; a side branch r = 1.5 beside it that begins blind at z = 3.3 and runs on to
// the end (planes every 2 mm: the event lies in the slab 2..4).
std::vector<SectionPolygon> branch_cavity(double z) {
  std::vector<SectionPolygon> p{disk(0, 0, 5, 120)};
  if (z >= 3.3) p.push_back(disk(8.5, 0, 1.5, 48));
  return p;
}

TEST(RefineSections, InterpolatedPlaneTurnsHalfwayWithoutTwist) {
  const Plane a = Plane::from_normal({0, 0, 0}, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  const Eigen::Vector3d n = Eigen::AngleAxisd(40 * kPi / 180, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  const Plane b = Plane::from_normal({0, 0, 10}, n, Eigen::Vector3d::UnitX());
  const Plane m = interpolate_planes(a, b, 0.5);
  EXPECT_NEAR((m.origin - Eigen::Vector3d(0, 0, 5)).norm(), 0, 1e-12);
  EXPECT_NEAR(std::acos(m.normal.dot(Eigen::Vector3d::UnitZ())) * 180 / kPi, 20.0, 1e-9);
  EXPECT_NEAR((m.u - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);  // the rotation axis: u does not turn
  EXPECT_NEAR((m.u.cross(m.v) - m.normal).norm(), 0, 1e-12);       // right-handed
  EXPECT_NEAR((interpolate_planes(a, b, 0).normal - a.normal).norm(), 0, 1e-12);
  EXPECT_NEAR((interpolate_planes(a, b, 1).normal - b.normal).norm(), 0, 1e-12);
}

TEST(RefineSections, BranchStartIsLocalisedAndTheCapFollowsIt) {
  const std::vector<Section> s = sections_of(branch_cavity, 0, 20, 2);
  int calls = 0;
  const RefineSectionsResult r = refine_sections(s, detector(branch_cavity, &calls));
  EXPECT_EQ(r.diagnostics.topology_events, 1);
  EXPECT_EQ(r.diagnostics.step_events, 0);
  // 2 mm -> 1 -> 0.5 -> 0.25: three planes, at z = 3, 3.5 and 3.25.
  EXPECT_EQ(r.diagnostics.inserted_planes, 3);
  EXPECT_EQ(calls, 3);
  ASSERT_EQ(r.sections.size(), s.size() + 3);
  EXPECT_NEAR(r.sections[2].s, 3.0, 1e-9);
  EXPECT_NEAR(r.sections[3].s, 3.25, 1e-9);
  EXPECT_NEAR(r.sections[4].s, 3.5, 1e-9);
  EXPECT_EQ(r.inserted[3], 1);
  EXPECT_EQ(r.inserted[5], 0);
  // Without refinement the branch's blind cap sits in the plane z = 4; now in z = 3.5, within 0.25 mm of 3.3.
  const BranchingLoftResult loft = loft_branching(r.sections);
  EXPECT_EQ(loft.diagnostics.branch_starts, 1);
  int caps = 0;
  for (int f = 0; f < loft.mesh.num_faces(); ++f) {
    if (loft.mesh.labels[f] != surface_label::cap) continue;
    ++caps;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(loft.mesh.V(loft.mesh.F(f, c), 2), 3.5, 1e-9);
  }
  EXPECT_GT(caps, 0);
}

TEST(RefineSections, StepIsFollowedButAStraightSteepWallIsNot) {
  // Radius 6 up to z = 11.1, then 3: a 3 mm step inside the slab 10..12.
  const Cavity step = [](double z) { return std::vector<SectionPolygon>{disk(0, 0, z < 11.1 ? 6 : 3, 160)}; };
  const RefineSectionsResult r = refine_sections(sections_of(step, 0, 20, 2), detector(step));
  EXPECT_EQ(r.diagnostics.step_events, 1);
  EXPECT_EQ(r.diagnostics.inserted_planes, 3);  // 11, 11.5, 11.25: the step lies in 11.0..11.25
  EXPECT_EQ(r.diagnostics.unresolved, 0);
  // A cone r = 2 + 3 z: the wall is steeper than max_wall_slope = 1, but a straight wall is lofted exactly; one
  // plane per slab shows the change is spread evenly and nothing more is inserted.
  const Cavity cone = [](double z) { return std::vector<SectionPolygon>{disk(0, 0, 2 + 3 * z, 400)}; };
  const RefineSectionsResult c = refine_sections(sections_of(cone, 0, 4, 2), detector(cone));
  EXPECT_EQ(c.diagnostics.step_events, 2);
  EXPECT_EQ(c.diagnostics.inserted_planes, 2);
  // Step events off: only topology counts.
  RefineSectionsOptions o;
  o.max_wall_slope = 0;
  EXPECT_EQ(refine_sections(sections_of(step, 0, 20, 2), detector(step), o).diagnostics.inserted_planes, 0);
}

TEST(RefineSections, FailedPlanesAndTheBudgetLeaveEventsUnresolved) {
  const std::vector<Section> s = sections_of(branch_cavity, 0, 20, 2);
  // Detection fails on every inserted plane (a leak, say): nothing is inserted, the event stays in its slab.
  const DetectSectionFn fails = [](const Plane&, const Section&) { return Section{}; };
  const RefineSectionsResult f = refine_sections(s, fails);
  EXPECT_EQ(f.diagnostics.inserted_planes, 0);
  EXPECT_EQ(f.diagnostics.failed_planes, 1);
  EXPECT_EQ(f.diagnostics.unresolved, 1);
  EXPECT_EQ(f.sections.size(), s.size());
  // Planes 30 degrees apart meet 3.5 mm from the axis: the section of a plane inserted between them (r = 5) would
  // cross its neighbours' planes, so it is refused as well.
  const double th = 30 * kPi / 180;
  std::vector<Section> fan{
      section_of(branch_cavity, Plane::from_normal({0, 0, 2}, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX())),
      section_of(branch_cavity, Plane::from_normal({0, 0, 4}, Eigen::Vector3d(0, -std::sin(th), std::cos(th)),
                                                   Eigen::Vector3d::UnitX()))};
  const RefineSectionsResult x = refine_sections(fan, detector(branch_cavity));
  EXPECT_EQ(x.diagnostics.topology_events, 1);
  EXPECT_EQ(x.diagnostics.failed_planes, 1);
  EXPECT_EQ(x.diagnostics.inserted_planes, 0);
  // Budget of one plane.
  RefineSectionsOptions o;
  o.max_inserted_planes = 1;
  const RefineSectionsResult b = refine_sections(s, detector(branch_cavity), o);
  EXPECT_EQ(b.diagnostics.inserted_planes, 1);
  EXPECT_EQ(b.diagnostics.unresolved, 1);
}

TEST(RefineSections, RejectsBadInput) {
  const std::vector<Section> s = sections_of(branch_cavity, 0, 20, 2);
  RefineSectionsOptions o;
  o.event_resolution_mm = 0;
  EXPECT_THROW(refine_sections(s, detector(branch_cavity), o), InputError);
  o = {};
  o.max_wall_slope = -1;
  EXPECT_THROW(refine_sections(s, detector(branch_cavity), o), InputError);
  EXPECT_THROW(refine_sections(s, DetectSectionFn{}), InputError);
  std::vector<Section> reversed(s.rbegin(), s.rend());
  try {
    refine_sections(reversed, detector(branch_cavity));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s increasing"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vtrecon
