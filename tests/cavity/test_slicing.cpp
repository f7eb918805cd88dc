#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <vtrecon/cavity/estimate_midline.hpp>
#include <vtrecon/cavity/slicing_grid.hpp>
#include <vtrecon/cavity/trace_clearance_path.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/geom/slice_mesh.hpp>
#include <vtrecon/mesh/io.hpp>

#include "slicing_test_shapes.hpp"
#include "test_paths.hpp"

using namespace vtrecon;

namespace {

// An L-shaped tract centre line: up the "pharynx" (+z) from z = z0, a quarter arc of radius rho, then along +x
// (the "oral cavity"), sampled every `step` mm.
struct BentLine {
  double z_bend = 40.0, rho = 25.0, x_end = 75.0;
  std::vector<Eigen::Vector3d> sample(double z0, double step) const {
    std::vector<Eigen::Vector3d> p;
    for (double z = z0; z < z_bend; z += step) p.emplace_back(0, 0, z);
    const int n = static_cast<int>(std::ceil(0.5 * M_PI * rho / step));
    for (int k = 0; k <= n; ++k) {
      const double a = 0.5 * M_PI * k / n;
      p.emplace_back(rho - rho * std::cos(a), 0, z_bend + rho * std::sin(a));
    }
    for (double x = rho + step; x <= x_end + 1e-9; x += step) p.emplace_back(x, 0, z_bend + rho);
    return p;
  }
};

double distance_to_polyline(const Eigen::Vector3d& q, const std::vector<Eigen::Vector3d>& p) {
  double best = 1e300;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const Eigen::Vector3d d = p[i + 1] - p[i];
    const double t = std::clamp((q - p[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (p[i] + t * d - q).norm());
  }
  return best;
}

// The BentLine as a tube of radius 10 mm (96 facets around), starting 5 mm below the glottis, in an EmbreeScene.
struct BentTube {
  BentLine line;
  test::Shape tube = test::tube(line.sample(-5.0, 0.5), 10.0, 96);
  std::vector<MeshView> views{tube.view()};
  EmbreeScene scene{views};
};

Landmarks l_landmarks() {
  Landmarks lm;
  lm.glottis = {0, 0, 0};
  lm.lips = {70, 0, 65};
  return lm;
}

}  // namespace

TEST(SemiPolarGrid, PharynxFanAndOralPlanesFromLandmarks) {
  SemiPolarGridOptions o;
  o.pharynx_direction = {0, 0, 1};
  o.oral_direction = {1, 0, 0};
  o.bend_radius_mm = 20.0;
  o.spacing_mm = 2.0;
  const SlicingGrid g = semi_polar_grid(l_landmarks(), o);
  ASSERT_GT(g.planes.size(), 50u);
  // Corner at (0, 0, 65): the fan axis runs laterally through (20, 0, 45).
  EXPECT_NEAR((g.fan_center - Eigen::Vector3d(20, 0, 45)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(g.fan_axis.y()), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(g.bend_radius, 20.0);
  EXPECT_NEAR((g.planes.front().plane.origin - Eigen::Vector3d(0, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((g.planes.back().plane.origin - Eigen::Vector3d(70, 0, 65)).norm(), 0.0, 1e-9);
  int counts[3] = {0, 0, 0};
  for (const GridPlane& p : g.planes) {
    switch (p.part) {
      case GridPart::pharynx: EXPECT_NEAR(p.plane.normal.z(), 1.0, 1e-12); ++counts[0]; break;
      case GridPart::oral: EXPECT_NEAR(p.plane.normal.x(), 1.0, 1e-12); ++counts[2]; break;
      case GridPart::fan:
        // Every fan plane contains the fan axis, and its midline point is rho from it.
        EXPECT_NEAR(p.plane.signed_distance(g.fan_center), 0.0, 1e-9);
        EXPECT_NEAR(std::abs(p.plane.normal.dot(g.fan_axis)), 0.0, 1e-12);
        EXPECT_NEAR((p.plane.origin - g.fan_center).norm(), 20.0, 1e-9);
        ++counts[1];
        break;
      default: ADD_FAILURE() << "unexpected part";
    }
    EXPECT_NEAR(std::abs(p.plane.u.dot(g.fan_axis)), 1.0, 1e-12);  // u is lateral everywhere: no twist
  }
  EXPECT_EQ(counts[0], 23);  // 45 mm of pharynx at ~2 mm (45 / 2 rounds to 23 intervals)
  EXPECT_EQ(counts[1], 16);  // 31.4 mm of arc at ~2 mm
  EXPECT_EQ(counts[2], 26);  // 50 mm of oral cavity, both ends included
  // Midline length: 45 + 10*pi + 50.
  EXPECT_NEAR(g.length, 45.0 + 10.0 * M_PI + 50.0, 0.05);
  for (size_t i = 1; i < g.planes.size(); ++i) {
    const double ds = g.planes[i].s - g.planes[i - 1].s;
    EXPECT_GT(ds, 1.5);
    EXPECT_LT(ds, 2.5);
  }
  // The fan planes meet on the axis, 20 mm from the midline: fine for a cavity 15 mm deep, not for 25 mm.
  const GridCheck ok = check_grid(g, 15.0);
  EXPECT_TRUE(ok.ok);
  EXPECT_NEAR(ok.min_distance, 20.0, 1e-6);
  const GridCheck bad = check_grid(g, 25.0);
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.crossings.size(), 16u);  // the fan pairs, and the pair (last fan, first oral)
  EXPECT_TRUE(bad.backwards.empty());
}

TEST(SemiPolarGrid, DirectionsFromTheMidlineAndRadiusThatDoesNotFit) {
  Landmarks lm = l_landmarks();
  lm.midline = {{0, 0, 0}, {0, 0, 30}, {0, 0, 65}, {35, 0, 65}, {70, 0, 65}};
  SemiPolarGridOptions o;
  o.bend_radius_mm = 200.0;  // larger than the 65 mm pharynx leg allows
  const SlicingGrid g = semi_polar_grid(lm, o);
  EXPECT_NEAR(g.bend_radius, 65.0, 1e-9);
  EXPECT_FALSE(g.note.empty());
  EXPECT_TRUE(check_grid(g, 30.0).ok);
  lm.midline.clear();
  EXPECT_THROW(semi_polar_grid(lm, {}), InputError);  // no directions from anywhere
  o.pharynx_direction = {0, 0, 1};
  o.oral_direction = {-1, 0, 0};  // lips behind the bend
  EXPECT_THROW(semi_polar_grid(l_landmarks(), o), InputError);
}

TEST(MidlinePlanes, NormalToAnArcWithoutTwistAndCrossingAtItsCentre) {
  std::vector<Eigen::Vector3d> arc;
  for (int k = 0; k <= 90; ++k) {
    const double a = M_PI * k / 180.0;  // quarter circle of radius 30 in the x-z plane
    arc.emplace_back(30 * std::cos(a), 0, 30 * std::sin(a));
  }
  MidlinePlanesOptions o;
  o.spacing_mm = 3.0;
  o.u_hint = {0, 1, 0};
  const SlicingGrid g = planes_along_midline(arc, o);
  EXPECT_EQ(g.planes.size(), 17u);  // 47.1 mm / 3 mm = 16 intervals
  for (const GridPlane& p : g.planes) {
    // Normal = tangent of the circle: orthogonal to the radius.
    EXPECT_NEAR(p.plane.normal.dot(p.plane.origin.normalized()), 0.0, 2e-3);
    EXPECT_NEAR(p.plane.u.y(), 1.0, 1e-9);  // transported frame keeps u lateral
  }
  // Consecutive planes meet on the circle's axis: 30 mm from the midline (up to the polyline's chords).
  EXPECT_NEAR(check_grid(g, 10.0).min_distance, 30.0, 0.1);
  EXPECT_FALSE(check_grid(g, 31.0).ok);
  // A zigzag folds planes back on each other.
  const std::vector<Eigen::Vector3d> zig = {{0, 0, 0}, {0, 0, 10}, {6, 0, 10}, {6, 0, 0}};
  const SlicingGrid z = planes_along_midline(zig, {2.0, {0, 1, 0}});
  const GridCheck c = check_grid(z, 5.0);
  EXPECT_FALSE(c.ok);
  EXPECT_FALSE(c.crossings.empty());
  EXPECT_THROW(planes_along_midline({{1, 1, 1}, {1, 1, 1}}), InputError);
}

// Without a hint, the planes' in-plane axes come from the midline's own plane (its normal: the lateral axis), not from
// the world axes: a rotated midline gives the rotated frames, so whatever is laid out on the planes (GC's lattice,
// LoS's rays) turns with the scene. Before, u was an arbitrary orthogonal axis, 70 degrees apart on a rotated Badin.
TEST(PlanesAlongMidline, FramesTurnWithARotatedMidline) {
  std::vector<Eigen::Vector3d> bend;
  for (int k = 0; k <= 40; ++k) {  // glottis up the pharynx, a quarter turn, forward to the lips (x-z plane)
    const double t = k / 40.0 * M_PI / 2;
    bend.emplace_back(30.0 * (1 - std::cos(t)) - 5.0 * (k == 0), 0.0, 30.0 * std::sin(t));
  }
  const SlicingGrid g = planes_along_midline(bend, {2.0, Eigen::Vector3d::Zero()});
  ASSERT_GT(g.planes.size(), 20u);
  for (const GridPlane& p : g.planes) EXPECT_NEAR(std::abs(p.plane.u.y()), 1.0, 1e-9);  // lateral
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.5, 0.8), Eigen::Vector3d(0, 0, 1)}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(1.234, axis.normalized()).toRotationMatrix();
    std::vector<Eigen::Vector3d> turned;
    for (const Eigen::Vector3d& p : bend) turned.push_back(R * p + Eigen::Vector3d(3, -4, 5));
    const SlicingGrid h = planes_along_midline(turned, {2.0, Eigen::Vector3d::Zero()});
    ASSERT_EQ(h.planes.size(), g.planes.size());
    for (size_t i = 0; i < g.planes.size(); ++i) {
      EXPECT_LT((h.planes[i].plane.u - R * g.planes[i].plane.u).norm(), 1e-9) << "plane " << i;
      EXPECT_LT((h.planes[i].plane.v - R * g.planes[i].plane.v).norm(), 1e-9) << "plane " << i;
    }
  }
  // A straight midline has no plane: some orthogonal axis, still a valid frame.
  const SlicingGrid s = planes_along_midline({{0, 0, 0}, {0, 0, 20}}, {2.0, Eigen::Vector3d::Zero()});
  EXPECT_NEAR(s.planes[0].plane.u.dot(s.planes[0].plane.normal), 0.0, 1e-12);
  EXPECT_TRUE(midline_lateral_axis({{0, 0, 0}, {0, 0, 10}, {0, 0, 20}}).isZero());
}

// The damped iteration always stops moving; a line longer than max_length_ratio times the glottis-lips distance has
// left the lumen and must not be reported converged. The bent tube's centre line is 1.2 times its chord: accepted at
// the default 2.0, refused (with where it strays) when the bound is set below that.
TEST(EstimateMidline, ALineMuchLongerThanTheLandmarksDistanceIsNotConverged) {
  const BentTube bent;
  const EmbreeScene& scene = bent.scene;
  const Landmarks lm = l_landmarks();
  MidlineEstimateOptions o;
  const MidlineEstimate ok = estimate_midline(scene, lm, o);
  EXPECT_TRUE(ok.converged) << ok.message;
  EXPECT_GT(ok.length_ratio, 1.05);
  EXPECT_LT(ok.length_ratio, 2.0);
  o.max_length_ratio = 1.05;
  const MidlineEstimate bad = estimate_midline(scene, lm, o);
  EXPECT_FALSE(bad.converged);
  EXPECT_NE(bad.message.find("it has left the lumen"), std::string::npos) << bad.message;
  EXPECT_NE(bad.message.find("strays farthest"), std::string::npos) << bad.message;
  EXPECT_EQ(bad.message.find("not converged after"), std::string::npos) << "it did settle: " << bad.message;
}

TEST(EstimateMidline, BentTubeConvergesToItsCentreLine) {
  const BentTube bent;
  const BentLine& line = bent.line;
  const EmbreeScene& scene = bent.scene;
  // The straight first guess from glottis to lips runs up to 37 mm off the true centre line, far outside the
  // 10 mm tube around the bend.
  const Landmarks lm = l_landmarks();
  MidlineEstimateOptions o;
  o.spacing_mm = 2.0;
  const MidlineEstimate m = estimate_midline(scene, lm, o);
  EXPECT_TRUE(m.converged) << m.message;
  EXPECT_GT(m.iterations, 2);
  ASSERT_EQ(m.change.size(), static_cast<size_t>(m.iterations));
  EXPECT_LT(m.change.back(), o.tolerance_mm);
  EXPECT_GT(m.tracking_steps, 50);  // the first guess came from the march, not the chord
  EXPECT_LT(m.change.back(), m.change.front());
  const std::vector<Eigen::Vector3d> truth = line.sample(0.0, 0.05);
  double worst = 0.0;
  for (const auto& p : m.midline) worst = std::max(worst, distance_to_polyline(p, truth));
  EXPECT_LT(worst, 0.3) << "iterations " << m.iterations;
  std::printf("bent tube: march %d steps, %d iterations, changes %.3f .. %.4f mm, worst distance %.4f mm, %d rays\n",
              m.tracking_steps, m.iterations, m.change.front(), m.change.back(), worst, m.rays_cast);
  // From a rough hand-placed polyline (glottis, corner of the L, lips) it settles on the same line.
  Landmarks rough = lm;
  rough.midline = {{0, 0, 0}, {0, 0, 65}, {70, 0, 65}};
  const MidlineEstimate m2 = estimate_midline(scene, rough, o);
  EXPECT_TRUE(m2.converged) << m2.message;
  EXPECT_EQ(m2.tracking_steps, 0);
  // The corner is 10 mm outside the tube: the first iterations move by the full max_move_mm.
  EXPECT_NEAR(m2.change.front(), o.max_move_mm, 1e-9);
  double worst2 = 0.0;
  for (const auto& p : m2.midline) worst2 = std::max(worst2, distance_to_polyline(p, truth));
  EXPECT_LT(worst2, 0.4) << "iterations " << m2.iterations;
  std::printf("rough polyline: %d iterations, changes %.3f .. %.4f mm, worst distance %.4f mm\n", m2.iterations,
              m2.change.front(), m2.change.back(), worst2);
  EXPECT_EQ(m.unenclosed_points, 0);
  EXPECT_NEAR((m.midline.front() - lm.glottis).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m.midline.back() - lm.lips).norm(), 0.0, 1e-12);
  // Its normal planes do not cross within the tube.
  const SlicingGrid g = planes_along_midline(m.midline, {2.0, {0, 1, 0}});
  EXPECT_TRUE(check_grid(g, 10.0).ok);
  // And the sections through them are circles of the tube's radius.
  for (size_t i = 5; i + 5 < g.planes.size(); i += 7) {
    const SliceResult r = slice_scene(scene, g.planes[i].plane);
    ASSERT_EQ(r.slice.chains.size(), 1u);
    double a = 0.0;
    const auto& pts = r.slice.chains[0].points;
    for (size_t k = 0; k < pts.size(); ++k) {
      const auto& p = pts[k];
      const auto& q = pts[(k + 1) % pts.size()];
      a += 0.5 * (p.x() * q.y() - q.x() * p.y());
    }
    EXPECT_NEAR(std::abs(a), M_PI * 100.0, 0.01 * M_PI * 100.0) << "plane " << i;
  }
}

TEST(EstimateMidline, BadLandmarksAndEmptySceneAreInputErrors) {
  const test::Shape box = test::box({0, 0, 0}, {10, 10, 10});
  const std::vector<MeshView> views = {box.view()};
  const EmbreeScene scene(views);
  Landmarks lm;
  lm.glottis = {5, 5, 1};
  lm.lips = {5, 5, 500};
  try {
    estimate_midline(scene, lm);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("landmarks.lips"), std::string::npos) << e.what();
  }
  lm.lips = lm.glottis;
  EXPECT_THROW(estimate_midline(scene, lm), InputError);
  const EmbreeScene empty(std::span<const MeshView>{});
  lm.lips = {5, 5, 9};
  EXPECT_THROW(estimate_midline(empty, lm), InputError);
  // Inside the box, every ray hits its back faces and nothing lies beyond: no plane sees any air boundary.
  EXPECT_THROW(estimate_midline(scene, lm), RunError);
}

TEST(EstimateMidline, ArtisynthAirwayLumen) {
  VTRECON_REQUIRE_SHARED();
  // The watertight lumen of the ArtiSynth airway (normals leave the air, so its walls are seen from behind:
  // skip_back_faces off). Frame: +x posterior, +z superior; larynx inlet (126, 0, 40.6), lips near (45, 0, 97).
  const TriMesh lumen = load_mesh(test::shared_dir() / "meshes/artisynth-badin/airway_reference_lumen.obj");
  const std::vector<MeshView> views = {{lumen.V.data(), lumen.num_vertices(), lumen.F.data(), lumen.num_faces()}};
  const EmbreeScene scene(views);
  Landmarks lm;
  lm.glottis = {126, 0, 42};
  lm.lips = {47, 0, 97};
  MidlineEstimateOptions o;
  o.skip_back_faces = false;
  const MidlineEstimate m = estimate_midline(scene, lm, o);
  EXPECT_TRUE(m.converged) << m.message;
  EXPECT_EQ(m.unenclosed_points, 0);
  double length = 0.0, max_x = -1e9, max_z = -1e9;
  for (size_t i = 1; i < m.midline.size(); ++i) length += (m.midline[i] - m.midline[i - 1]).norm();
  for (const auto& p : m.midline) {
    max_x = std::max(max_x, p.x());
    max_z = std::max(max_z, p.z());
    EXPECT_LT(std::abs(p.y()), 3.0);  // a symmetric airway: the line stays near the mid-sagittal plane
  }
  // It goes up the pharynx (posterior wall at x = 143.5) and under the palate (vault at z = 122), not straight
  // through the tongue from the larynx to the lips.
  EXPECT_GT(max_x, 132.0);
  EXPECT_GT(max_z, 110.0);
  EXPECT_GT(length, 150.0);
  EXPECT_LT(length, 230.0);
  std::printf("ArtiSynth lumen: march %d steps, %d iterations, last change %.4f mm, length %.1f mm, %.2f s\n",
              m.tracking_steps, m.iterations, m.change.back(), length, m.seconds);
}

// The minimal path of ds / clearance^2 in the tube's mid-plane runs down the middle of the bent tube, from the
// glottis to the lips, and never touches its wall. The tube is open at both ends: the convex hull of the cut keeps
// the path from leaving through an end and running round the outside of the bend, which is shorter.
TEST(ClearancePath, FollowsTheBentTubesMiddle) {
  const BentTube bent;
  const BentLine& line = bent.line;
  const EmbreeScene& scene = bent.scene;
  const Landmarks lm = l_landmarks();
  const ClearancePath p = trace_clearance_path(scene, lm, {0, 1, 0});
  ASSERT_TRUE(p.found) << p.message;
  EXPECT_NEAR((p.points.front() - lm.glottis).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p.points.back() - lm.lips).norm(), 0.0, 1e-12);
  const std::vector<Eigen::Vector3d> truth = line.sample(0.0, 0.05);
  double worst = 0.0, truth_length = 0.0;
  for (size_t i = 1; i < truth.size(); ++i) truth_length += (truth[i] - truth[i - 1]).norm();
  for (const auto& q : p.points) {
    EXPECT_NEAR(q.y(), 0.0, 1e-9);  // in the plane
    worst = std::max(worst, distance_to_polyline(q, truth));
  }
  // Within a grid step of the centre line (a 10 mm tube; measured 0.22 mm).
  EXPECT_LT(worst, 0.5);
  EXPECT_GT(p.min_clearance_on_path_mm, 8.0);
  // The centre line from the glottis to the lips is truth_length - 5 mm long (the tube runs 5 mm past the lips).
  EXPECT_NEAR(p.length_mm, truth_length - 5.0, 0.06 * truth_length);
  EXPECT_GT(p.free_cells, 0);
  EXPECT_LT(p.free_cells, p.grid_cells);
  std::printf("clearance path: %.1f mm (centre line %.1f), worst %.2f mm off, %d of %d cells free\n", p.length_mm,
              truth_length - 5.0, worst, p.free_cells, p.grid_cells);
  // Rotated with the scene: the same path, turned.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  test::Shape turned = bent.tube;
  for (int i = 0; i < turned.num_vertices(); ++i) {
    const Eigen::Vector3d q = R * turned.vertex(i);
    for (int k = 0; k < 3; ++k) turned.V[3 * i + k] = q[k];
  }
  const std::vector<MeshView> tviews = {turned.view()};
  const EmbreeScene tscene(tviews);
  Landmarks tlm = lm;
  tlm.glottis = R * lm.glottis;
  tlm.lips = R * lm.lips;
  const ClearancePath tp = trace_clearance_path(tscene, tlm, R * Eigen::Vector3d(0, 1, 0));
  ASSERT_TRUE(tp.found) << tp.message;
  EXPECT_NEAR(tp.length_mm, p.length_mm, 0.02 * p.length_mm);
  double tworst = 0.0;
  for (const auto& q : tp.points) tworst = std::max(tworst, distance_to_polyline(R.transpose() * q, truth));
  EXPECT_LT(tworst, 0.5);
}

// Walls everywhere between the landmarks: no path, and a message that says so; bad options are input errors.
TEST(ClearancePath, NoRouteIsReportedAndBadOptionsAreInputErrors) {
  test::Shape a = test::box({-5, -5, -5}, {5, 5, 5}), b = test::box({20, -5, -5}, {30, 5, 5});
  const std::vector<MeshView> views = {a.view(), b.view()};
  const EmbreeScene scene(views);
  Landmarks lm;
  lm.glottis = {0, 0, 0};  // inside box a (its inside is free: far from its walls) ...
  lm.lips = {25, 0, 0};    // ... and inside box b: the walls of both lie between
  ClearancePathOptions o;
  o.end_radius_mm = 1.0;
  const ClearancePath p = trace_clearance_path(scene, lm, {0, 1, 0}, o);
  EXPECT_FALSE(p.found);
  EXPECT_NE(p.message.find("no route"), std::string::npos) << p.message;
  o.min_clearance_mm = 0.25;  // below the grid step: a wall band diagonal steps can cross
  EXPECT_THROW(trace_clearance_path(scene, lm, {0, 1, 0}, o), InputError);
  EXPECT_THROW(trace_clearance_path(scene, lm, {0, 2, 0}), InputError);
}

// first_guess clearance_path settles on the bent tube's centre line as the march does; automatic keeps the march's
// estimate when it converges, and when it does not (here: a length bound the true line breaks), restarts from the
// clearance path and says so.
TEST(EstimateMidline, FromTheClearancePath) {
  const BentTube bent;
  const BentLine& line = bent.line;
  const EmbreeScene& scene = bent.scene;
  const Landmarks lm = l_landmarks();
  MidlineEstimateOptions o;
  o.first_guess = MidlineFirstGuess::clearance_path;
  const MidlineEstimate m = estimate_midline(scene, lm, o);
  ASSERT_TRUE(m.symmetry.has_value());
  EXPECT_EQ(m.first_guess, "clearance_path");
  EXPECT_EQ(m.tracking_steps, 0);
  EXPECT_TRUE(m.converged) << m.message;
  const std::vector<Eigen::Vector3d> truth = line.sample(0.0, 0.05);
  double worst = 0.0;
  for (const auto& p : m.midline) worst = std::max(worst, distance_to_polyline(p, truth));
  EXPECT_LT(worst, 0.3);
  o.first_guess = MidlineFirstGuess::automatic;
  const MidlineEstimate a = estimate_midline(scene, lm, o);
  EXPECT_EQ(a.first_guess, "march");
  EXPECT_TRUE(a.converged);
  EXPECT_FALSE(a.clearance_path.found);  // not traced: the march's estimate was kept
  o.max_length_ratio = 1.05;
  const MidlineEstimate r = estimate_midline(scene, lm, o);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.clearance_path.found);
  EXPECT_NE(r.message.find("restarted from the clearance path, which did not converge either"), std::string::npos)
      << r.message;
}
