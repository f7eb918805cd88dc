// The free-field (unflanged) variant of the `radiation` outlet: the cylinder of the analytic duct tests
// (a = 1.5 cm, L = 17 cm) radiates into a whole ball of radius R = 4 a about its open end, meshed in front of the
// lip plane as the baffled half-ball and behind it around the outside of the thin rigid pipe; Bayliss-Turkel on
// the sphere. Air constants are the 1D model's (rho = 1.14 kg/m^3, c = 350 m/s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "structured_cylinder.hpp"
#include <vtrecon/acoustics/build_radiation_domain.hpp>
#include <vtrecon/acoustics/helmholtz_formants.hpp>
#include <vtrecon/acoustics/helmholtz_solver.hpp>

namespace vtrecon::acoustics {
namespace {

constexpr double kA = 0.015, kL = 0.17;
const double kC = AirConstants{}.c;
constexpr double kPi = std::numbers::pi;

Helmholtz3dOptions lossless_radiation() {
  Helmholtz3dOptions o;
  o.outlet = OutletCondition::radiation;
  o.wall = WallCondition::rigid;
  return o;
}

RadiationDomainOptions free_field() {
  RadiationDomainOptions o;
  o.baffle = false;
  return o;
}

// F1-F3 from |U_out/U_in| peaks (pole fit), 50 Hz grid to 2.8 kHz.
std::vector<double> first_formants(const HelmholtzSystem& s) {
  std::vector<double> f;
  for (double x = 100; x <= 2800; x += 50) f.push_back(x);  // 50 Hz: the pole fit refines; half the cost
  Formant3dOptions fo;
  fo.count = 3;
  fo.complex_modes = false;
  const Formant3dResult r = find_formants_3d(s, sweep_frequencies(s, f), fo);
  std::vector<double> out;
  for (const auto& fm : r.formants) out.push_back(fm.frequency);
  return out;
}

// The ball minus the pipe behind the lip plane: volume and sphere area of the polyhedral mesh within 3 %, no
// baffle faces, and every tetrahedron positive (build_radiation_domain throws otherwise).
TEST(FreeFieldRadiation, DomainIsTheBallAroundThePipe) {
  const TetMesh cyl = test::structured_cylinder(kA * 1e3, kL * 1e3, 3, 34);
  RadiationDomain info;
  const AcousticMesh m = make_radiation_acoustic_mesh(cyl, free_field(), {1}, &info);
  EXPECT_FALSE(info.baffle);
  EXPECT_EQ(info.baffle_faces, 0);
  const HelmholtzSystem s = build_helmholtz_system(m, lossless_radiation());
  const double R = info.radius, a = info.outlet_radius, h = std::sqrt(R * R - a * a);
  const double pipe_in_ball = 2 * kPi / 3 * (R * R * R - h * h * h);  // {rho < a, behind the plane} in the ball
  EXPECT_NEAR(s.matrices.radiation_volume / (4.0 / 3 * kPi * R * R * R - pipe_in_ball), 1.0, 0.03);
  EXPECT_NEAR(s.matrices.far_area / (4 * kPi * R * R - 2 * kPi * R * (R - h)), 1.0, 0.03);
  EXPECT_EQ(s.matrices.baffle_area, 0.0);
}

// Unflanged quarter-wave resonances with the end correction 0.61 a: f_n = (2n - 1) c / (4 (L + 0.61 a)), and above
// the flanged (0.82 a) ones of the baffled half-ball on the same cavity mesh.
// Linear elements, 4 rings (3.75 mm) x 34 layers (5 mm), as the baffled test.
TEST(FreeFieldRadiation, UnflangedCylinderHasTheUnflangedEndCorrection) {
  const TetMesh cyl = test::structured_cylinder(kA * 1e3, kL * 1e3, 4, 34);
  const auto free = first_formants(
      build_helmholtz_system(make_radiation_acoustic_mesh(cyl, free_field(), {1}), lossless_radiation()));
  const auto baffled =
      first_formants(build_helmholtz_system(make_radiation_acoustic_mesh(cyl, {}, {1}), lossless_radiation()));
  ASSERT_EQ(free.size(), 3u);
  ASSERT_EQ(baffled.size(), 3u);
  for (int n = 1; n <= 3; ++n) {
    const double unflanged = (2 * n - 1) * kC / (4 * (kL + 0.61 * kA));
    std::printf("F%d: free field %.1f Hz (%+.2f %% vs 0.61 a: %.1f Hz), baffled %.1f Hz\n", n, free[n - 1],
                100 * (free[n - 1] / unflanged - 1), unflanged, baffled[n - 1]);
    EXPECT_NEAR(free[n - 1] / unflanged, 1.0, 0.02) << "F" << n;
    EXPECT_GT(free[n - 1], baffled[n - 1]) << "F" << n;  // the shorter end correction
  }
}

}  // namespace
}  // namespace vtrecon::acoustics
