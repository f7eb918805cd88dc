// The `radiation` outlet of the 3D Helmholtz solver: the cylinder of the analytic duct tests (a = 1.5 cm,
// L = 17 cm) ends in an infinite rigid baffle; a half-ball of radius R beyond it carries a Bayliss-Turkel ABC.
// Air constants are the 1D model's (rho = 1.14 kg/m^3, c = 350 m/s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "structured_cylinder.hpp"
#include <vtrecon/acoustics/build_radiation_domain.hpp>
#include <vtrecon/acoustics/helmholtz_formants.hpp>
#include <vtrecon/acoustics/helmholtz_solver.hpp>
#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {
namespace {

constexpr double kA = 0.015, kL = 0.17;
const double kC = AirConstants{}.c;

Helmholtz3dOptions lossless(OutletCondition outlet) {
  Helmholtz3dOptions o;
  o.outlet = outlet;
  o.wall = WallCondition::rigid;
  return o;
}

// F1-F3 from |U_out/U_in| peaks (pole fit), 25 Hz grid to 2.8 kHz; the complex-mode path is not run.
std::vector<double> first_formants(const HelmholtzSystem& s) {
  std::vector<double> f;
  for (double x = 100; x <= 2800; x += 25) f.push_back(x);
  Formant3dOptions fo;
  fo.count = 3;
  fo.complex_modes = false;
  const Formant3dResult r = find_formants_3d(s, sweep_frequencies(s, f), fo);
  std::vector<double> out;
  for (const auto& fm : r.formants) out.push_back(fm.frequency);
  return out;
}

TEST(RadiationDomain, IsConformingAndFillsTheHalfBall) {
  const TetMesh cyl = test::structured_cylinder(kA * 1e3, kL * 1e3, 3, 34);
  RadiationDomain info;
  const AcousticMesh m = make_radiation_acoustic_mesh(cyl, {}, {1}, &info);
  EXPECT_NEAR(info.radius, 4 * info.outlet_radius, 1e-12);  // the default: 4 equivalent radii
  EXPECT_NEAR(info.outlet_radius / kA, 1.0, 0.02);            // the 18-gon's equivalent radius
  EXPECT_EQ(m.radiation_first_element, cyl.num_tets());
  const HelmholtzSystem s = build_helmholtz_system(m, lossless(OutletCondition::radiation));
  const auto& H = s.matrices;
  const double R = info.radius, a = info.outlet_radius;
  // Polygonal approximations: the half-ball and hemisphere within 3 %, the baffle annulus within 3 %.
  EXPECT_NEAR(H.radiation_volume / (2.0 / 3 * std::numbers::pi * R * R * R), 1.0, 0.03);
  EXPECT_NEAR(H.far_area / (2 * std::numbers::pi * R * R), 1.0, 0.03);
  EXPECT_NEAR(H.baffle_area / (std::numbers::pi * (R * R - a * a)), 1.0, 0.03);
  // Every outlet node is shared with the radiation domain (the outlet faces are interior now): the half-ball's
  // elements use all of them.
  std::vector<char> used(static_cast<size_t>(m.num_nodes()), 0);
  for (int t = m.radiation_first_element; t < m.num_elements(); ++t)
    for (int k = 0; k < 4; ++k) used[static_cast<size_t>(m.elements(t, k))] = 1;
  for (int i : s.interface_nodes) EXPECT_TRUE(used[static_cast<size_t>(i)]) << "outlet node " << i;
  EXPECT_EQ(s.interface_nodes.size(), 37u);  // the ring disk of 3 rings: 1 + 6 + 12 + 18
}

// A closed surface integral of the surface Laplacian's matrix is zero on constants; the ABC terms are symmetric.
TEST(RadiationDomain, FarFieldMatricesAreConsistent) {
  const AcousticMesh m = make_radiation_acoustic_mesh(test::structured_cylinder(15, 170, 2, 8), {}, {2});
  const HelmholtzSystem s = build_helmholtz_system(m, lossless(OutletCondition::radiation));
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(m.num_nodes());
  EXPECT_LT((s.matrices.far_stiffness * one).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(one.dot(s.matrices.far_mass * one), s.matrices.far_area, 1e-12);
  // Quadratic hemisphere: mid-edge nodes on the sphere make its area 2 pi R^2 to 0.5 %.
  EXPECT_NEAR(s.matrices.far_area / (2 * std::numbers::pi * m.far_radius * m.far_radius), 1.0, 0.005);
}

// Flanged quarter-wave resonances with the end correction 0.82 a: f_n = (2n - 1) c / (4 (L + 0.82 a)); the
// piston-impedance `baffle` outlet on the same cylinder within 1 %.
// Linear elements, 4 rings (3.75 mm) x 34 layers (5 mm): the lip edge's near field is the finest detail.
TEST(HelmholtzRadiation, BaffledCylinderHasTheFlangedEndCorrection) {
  const TetMesh cyl = test::structured_cylinder(kA * 1e3, kL * 1e3, 4, 34);
  const auto rad = first_formants(
      build_helmholtz_system(make_radiation_acoustic_mesh(cyl, {}, {1}), lossless(OutletCondition::radiation)));
  const auto baf = first_formants(build_helmholtz_system(make_acoustic_mesh(cyl, {1}), lossless(OutletCondition::baffle)));
  ASSERT_EQ(rad.size(), 3u);
  ASSERT_EQ(baf.size(), 3u);
  for (int n = 1; n <= 3; ++n) {
    const double flanged = (2 * n - 1) * kC / (4 * (kL + 0.82 * kA));
    EXPECT_NEAR(rad[n - 1] / flanged, 1.0, 0.02) << "F" << n << " radiation " << rad[n - 1] << " Hz";
    EXPECT_NEAR(rad[n - 1] / baf[n - 1], 1.0, 0.01) << "F" << n << " baffle " << baf[n - 1] << " Hz";
    std::printf("F%d: radiation %.1f Hz, baffle %.1f Hz, flanged (0.82 a) %.1f Hz\n", n, rad[n - 1], baf[n - 1], flanged);
  }
}

TEST(HelmholtzRadiation, OutletConditionMustMatchTheMesh) {
  const TetMesh cyl = test::structured_cylinder(15, 170, 2, 8);
  EXPECT_THROW(build_helmholtz_system(make_acoustic_mesh(cyl, {1}), lossless(OutletCondition::radiation)), InputError);
  EXPECT_THROW(build_helmholtz_system(make_radiation_acoustic_mesh(cyl, {}, {1}), lossless(OutletCondition::zero)),
               InputError);
  EXPECT_EQ(parse_outlet_condition("radiation"), OutletCondition::radiation);
}

TEST(HelmholtzRadiation, BadRadiusIsAOneLineInputError) {
  RadiationDomainOptions o;
  o.radius = 0.01;  // 10 mm < 1.5 x the 15 mm outlet
  try {
    build_radiation_domain(test::structured_cylinder(15, 170, 2, 8), o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("radius 10.0"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace vtrecon::acoustics
