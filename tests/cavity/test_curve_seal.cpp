// curve_seal: a seal that continues the walls it joins where they run on into the opening, and the straight chord
// where they meet it steeply.
#include <gtest/gtest.h>

#include <cmath>
#include <vtrecon/cavity/curve_seal.hpp>
#include <vtrecon/error.hpp>

namespace vtrecon {
namespace {

constexpr double kPi = 3.14159265358979323846;

// An ellipse (semi-axes rx, ry, centred at the origin) without the arc between angles gap_from and gap_to
// (radians, counter-clockwise), sampled every `step` radians, as one open chain from gap_to round to gap_from.
PlaneSlice ellipse_with_gap(double rx, double ry, double gap_from, double gap_to, double step) {
  SlicePolyline c;
  c.articulator = 0;
  const double span = 2 * kPi - (gap_to - gap_from);
  const int n = static_cast<int>(std::ceil(span / step));
  for (int k = 0; k <= n; ++k) {
    const double t = gap_to + span * k / n;
    c.points.emplace_back(rx * std::cos(t), ry * std::sin(t));
  }
  PlaneSlice s;
  s.chains.push_back(c);
  return s;
}

Point2 on_ellipse(double rx, double ry, double t) { return {rx * std::cos(t), ry * std::sin(t)}; }

// Largest distance of the curve's samples from the ellipse (by the radial scaling x/rx, y/ry: exact on a circle).
double off_ellipse(const std::vector<Point2>& pts, double rx, double ry) {
  double worst = 0;
  for (const Point2& p : pts) {
    const double t = std::atan2(p.y() / ry, p.x() / rx);
    worst = std::max(worst, (p - on_ellipse(rx, ry, t)).norm());
  }
  return worst;
}

TEST(CurveSeal, ContinuesARoundWallAcrossAMissingArc) {
  // A tube 12 mm in radius with 80 degrees of its wall missing, as the wall patch phantom's pharynx: the straight
  // chord's sagitta is R (1 - cos 40 deg) = 2.8 mm; the curve follows the circle.
  const double r = 12.0, from = -60 * kPi / 180, to = 20 * kPi / 180;
  const PlaneSlice walls = ellipse_with_gap(r, r, from, to, 0.02);
  const Point2 a = on_ellipse(r, r, from), b = on_ellipse(r, r, to);
  const SealCurve c = curve_seal(walls, a, b, Point2::Zero(), 1.0);
  ASSERT_GT(c.points.size(), 8u);
  EXPECT_EQ(c.points.front(), a);
  EXPECT_EQ(c.points.back(), b);
  EXPECT_NEAR(c.sagitta, r * (1 - std::cos(40 * kPi / 180)), 0.05);
  EXPECT_LT(off_ellipse(c.points, r, r), 0.05);
}

TEST(CurveSeal, StraightChordWhenCurvingIsOff) {
  const double r = 12.0, from = -60 * kPi / 180, to = 20 * kPi / 180;
  SealCurveOptions o;
  o.enabled = false;
  const SealCurve c = curve_seal(ellipse_with_gap(r, r, from, to, 0.02), on_ellipse(r, r, from), on_ellipse(r, r, to),
                                 Point2::Zero(), 1.0, o);
  EXPECT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.sagitta, 0.0);
}

TEST(CurveSeal, FollowsAnEllipseTurnedAndScaled) {
  // Not a circle, not axis-aligned, not at the phantom's scale: the same rule, within a few percent of the sagitta.
  const double rx = 30.0, ry = 18.0, from = 100 * kPi / 180, to = 150 * kPi / 180;
  PlaneSlice walls = ellipse_with_gap(rx, ry, from, to, 0.01);
  const double turn = 0.7;
  auto rot = [&](const Point2& p) {
    return Point2(std::cos(turn) * p.x() - std::sin(turn) * p.y(), std::sin(turn) * p.x() + std::cos(turn) * p.y());
  };
  for (auto& p : walls.chains[0].points) p = rot(p);
  const SealCurve c =
      curve_seal(walls, rot(on_ellipse(rx, ry, from)), rot(on_ellipse(rx, ry, to)), Point2::Zero(), 2.0);
  ASSERT_GT(c.points.size(), 8u);
  std::vector<Point2> back;  // the curve turned back into the ellipse's own frame
  for (const Point2& p : c.points)
    back.emplace_back(std::cos(turn) * p.x() + std::sin(turn) * p.y(),
                      -std::sin(turn) * p.x() + std::cos(turn) * p.y());
  // The straight chord is 2-3 mm inside this ellipse at its middle; the curve is within a fifth of that.
  const Point2 mid_chord = 0.5 * (on_ellipse(rx, ry, from) + on_ellipse(rx, ry, to));
  const double chord_off = (mid_chord - on_ellipse(rx, ry, 0.5 * (from + to))).norm();
  EXPECT_GT(chord_off, 2.0);
  EXPECT_LT(off_ellipse(back, rx, ry), 0.2 * chord_off);
}

TEST(CurveSeal, SlitMouthStaysStraight) {
  // Two parallel walls 3 mm apart meeting the chord at 90 degrees (a slit's mouth): their continuation says
  // nothing about the tract's wall, so the seal is the chord.
  PlaneSlice s;
  SlicePolyline w1, w2;
  w1.articulator = 0;
  w2.articulator = 1;
  for (int k = 0; k <= 20; ++k) {
    w1.points.emplace_back(0.0, 10.0 - 0.5 * k);  // x = 0, from y = 10 down to the mouth at y = 0
    w2.points.emplace_back(3.0, 10.0 - 0.5 * k);
  }
  s.chains = {w1, w2};
  const SealCurve c = curve_seal(s, Point2(0, 0), Point2(3, 0), Point2(1.5, -10), 1.0);
  EXPECT_EQ(c.points.size(), 2u);
}

TEST(CurveSeal, FadesNearTheSteepestAngle) {
  // A circle missing an arc of 2 alpha: the seal leaves each end at alpha. 55 degrees is followed (max_angle 80:
  // in full up to 60), 65 is faded, 85 is the chord.
  const double r = 10.0;
  auto seal_for = [&](double deg) {
    const double half = deg * kPi / 180;
    const PlaneSlice walls = ellipse_with_gap(r, r, -half, half, 0.01);
    return curve_seal(walls, on_ellipse(r, r, -half), on_ellipse(r, r, half), Point2(-r / 2, 0), 1.0);
  };
  auto arc_sagitta = [&](double deg) { return r * (1 - std::cos(deg * kPi / 180)); };
  EXPECT_NEAR(seal_for(55).sagitta, arc_sagitta(55), 0.05 * arc_sagitta(55));
  EXPECT_GT(seal_for(65).sagitta, 0.5);
  EXPECT_LT(seal_for(65).sagitta, arc_sagitta(65) - 0.5);
  EXPECT_EQ(seal_for(85).sagitta, 0.0);
}

TEST(CurveSeal, StraightWallsFlaringOutOfAnOpeningGiveTheChord) {
  // Straight walls ending at (0,0) and (10,0) that meet the chord at 40 degrees, flaring outwards: their
  // continuation runs away from the tract, so they support no bow.
  const double a = 40 * kPi / 180;
  PlaneSlice s;
  SlicePolyline w1, w2;
  w1.articulator = 0;
  w2.articulator = 1;
  for (int k = 20; k >= 0; --k) w1.points.emplace_back(-0.5 * k * std::cos(a), -0.5 * k * std::sin(a));
  for (int k = 20; k >= 0; --k) w2.points.emplace_back(10.0 + 0.5 * k * std::cos(a), -0.5 * k * std::sin(a));
  s.chains = {w1, w2};
  SealCurveOptions o;
  o.support = 0.5;
  EXPECT_EQ(curve_seal(s, Point2(0, 0), Point2(10, 0), Point2(5, -6), 1.0, o).sagitta, 0.0);
  // Without the curvature bound the tangents alone make it bow (c / 2 tan(20 deg) = 1.8 mm for a 40 degree arc).
  o.support = 0.0;
  EXPECT_GT(curve_seal(s, Point2(0, 0), Point2(10, 0), Point2(5, -6), 1.0, o).sagitta, 1.5);
}

TEST(CurveSeal, FollowsTheLumenSideAtAWindowsCorner) {
  // A tissue ring (lumen radius 12 mm, 6 mm thick) with a window through it: the wall ends at corners where the
  // cut turns outwards along the window's side faces. The seal continues the lumen's circle, not the side faces.
  const double r = 12.0, t = 6.0, from = -60 * kPi / 180, to = 20 * kPi / 180;
  SlicePolyline ring;
  ring.articulator = 0;
  ring.closed = true;
  const double span = 2 * kPi - (to - from);
  const int n = 400;
  for (int k = 0; k <= n; ++k) ring.points.push_back(on_ellipse(r, r, to + span * k / n));
  for (int k = n; k >= 0; --k) ring.points.push_back(on_ellipse(r + t, r + t, to + span * k / n));
  PlaneSlice walls;
  walls.chains = {ring};
  const SealCurve c = curve_seal(walls, on_ellipse(r, r, from), on_ellipse(r, r, to), Point2(1, 1), 1.0);
  EXPECT_NEAR(c.sagitta, r * (1 - std::cos(40 * kPi / 180)), 0.1);
  EXPECT_LT(off_ellipse(c.points, r, r), 0.1);
}

TEST(CurveSeal, NeverCrossesAnotherWall) {
  // A circle's missing arc with a wall stub poking into where the continuation would run: the curve is flattened
  // until it clears it, and the chord is the floor.
  const double r = 12.0, from = -60 * kPi / 180, to = 20 * kPi / 180;
  PlaneSlice walls = ellipse_with_gap(r, r, from, to, 0.02);
  SlicePolyline stub;
  stub.articulator = 1;
  const Point2 m = on_ellipse(r, r, -20 * kPi / 180);
  stub.points = {m * 1.2, m * 0.97};  // crosses the circle but not the chord
  walls.chains.push_back(stub);
  const SealCurve c = curve_seal(walls, on_ellipse(r, r, from), on_ellipse(r, r, to), Point2::Zero(), 1.0);
  EXPECT_LT(c.sagitta, r * (1 - std::cos(40 * kPi / 180)) - 0.3);
}

TEST(CurveSeal, BadOptionsAreAnInputError) {
  SealCurveOptions o;
  o.max_angle_deg = 95;
  EXPECT_THROW(curve_seal(PlaneSlice{}, Point2(0, 0), Point2(1, 0), Point2(0, -1), 0.1, o), InputError);
}

}  // namespace
}  // namespace vtrecon
