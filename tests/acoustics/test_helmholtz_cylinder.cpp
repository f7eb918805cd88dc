// 3D Helmholtz solver against closed-form duct results: a cylinder of radius a = 1.5 cm and length L = 17 cm.
// Air constants are the 1D model's (rho = 1.14 kg/m^3, c = 350 m/s), shared through AirConstants.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "structured_cylinder.hpp"
#include <vtrecon/acoustics/helmholtz_formants.hpp>
#include <vtrecon/acoustics/helmholtz_modes.hpp>
#include <vtrecon/acoustics/helmholtz_solver.hpp>
#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {
namespace {

constexpr double kA = 0.015, kL = 0.17;
const double kC = AirConstants{}.c;

HelmholtzSystem cylinder_system(int order, int rings, int layers, OutletCondition outlet, WallCondition wall) {
  AcousticMesh m = make_acoustic_mesh(test::structured_cylinder(kA * 1e3, kL * 1e3, rings, layers), {order});
  if (order == 2) test::curve_cylinder_wall(m, kA);
  Helmholtz3dOptions o;
  o.outlet = outlet;
  o.wall = wall;
  return build_helmholtz_system(std::move(m), o);
}

// The largest relative deviation of a z-average: 0 for a mode that does not vary along the axis.
double axial_variation(const AcousticMesh& m, const Eigen::VectorXd& x) {
  std::map<std::pair<long, long>, std::pair<double, int>> mean;
  auto key = [&](int i) {
    return std::make_pair(std::lround(m.nodes(i, 0) * 1e7), std::lround(m.nodes(i, 1) * 1e7));
  };
  for (int i = 0; i < m.num_nodes(); ++i) {
    auto& e = mean[key(i)];
    e.first += x[i];
    e.second += 1;
  }
  double dev = 0;
  for (int i = 0; i < m.num_nodes(); ++i) {
    const auto& e = mean[key(i)];
    dev = std::max(dev, std::abs(x[i] - e.first / e.second));
  }
  return dev / x.cwiseAbs().maxCoeff();
}

TEST(HelmholtzCylinder, ZeroOutletModesQuadraticWithinPointThreePercent) {
  const auto s = cylinder_system(2, 3, 34, OutletCondition::zero, WallCondition::rigid);
  ModalOptions mo;
  mo.count = 5;
  const ModalResult r = compute_modes(s, mo);
  ASSERT_EQ(r.frequency.size(), 5u);
  for (int n = 1; n <= 5; ++n) {
    const double exact = (2 * n - 1) * kC / (4 * kL);
    EXPECT_NEAR(r.frequency[n - 1] / exact, 1.0, 0.003) << "n = " << n << ": " << r.frequency[n - 1] << " Hz";
  }
}

TEST(HelmholtzCylinder, ZeroOutletSweepPeaksMatchQuarterWaveResonances) {
  // Coarse quadratic mesh (10 mm layers, 6 nodes per wavelength at 5 kHz) and a 50 Hz grid: each peak is refined
  // by fresh solves, so the grid only has to separate the peaks.
  const auto s = cylinder_system(2, 2, 17, OutletCondition::zero, WallCondition::rigid);
  std::vector<double> f;
  for (double x = 20; x <= 5000; x += 50) f.push_back(x);
  const Sweep3d sweep = sweep_frequencies(s, f);
  Formant3dOptions fo;
  const Formant3dResult r = find_formants_3d(s, sweep, fo);
  ASSERT_EQ(r.formants.size(), 5u);
  for (int n = 1; n <= 5; ++n) {
    const double exact = (2 * n - 1) * kC / (4 * kL);
    const auto& fm = r.formants[static_cast<size_t>(n - 1)];
    EXPECT_NEAR(fm.frequency / exact, 1.0, 0.003) << "n = " << n;
    EXPECT_NEAR(fm.complex_frequency / exact, 1.0, 0.003) << "n = " << n;
    EXPECT_LT(fm.bandwidth, 1.0) << "lossless: the pole sits on the real axis";
  }
  // Below the first transverse mode the duct is 1D: U_out/U_in = 1/cos(kL) for p = 0 at the lips.
  const auto& mid = sweep.response[16];  // 820 Hz
  const double k = 2 * std::numbers::pi * mid.frequency / kC;
  EXPECT_NEAR(std::abs(mid.u_out), std::abs(1 / std::cos(k * kL)), 0.002 * std::abs(1 / std::cos(k * kL)));
}

TEST(HelmholtzCylinder, ClosedClosedModesAreHalfWaves) {
  const auto s = cylinder_system(2, 3, 34, OutletCondition::rigid, WallCondition::rigid);
  ModalOptions mo;
  mo.count = 6;
  const ModalResult r = compute_modes(s, mo);
  ASSERT_EQ(r.frequency.size(), 6u);
  EXPECT_LT(r.frequency[0], 1.0);  // the constant mode
  for (int n = 1; n <= 5; ++n)
    EXPECT_NEAR(r.frequency[static_cast<size_t>(n)] / (n * kC / (2 * kL)), 1.0, 0.003) << "n = " << n;
}

// The z-independent mode nearest `target` among `count` modes around it.
double transverse_mode_near(const HelmholtzSystem& s, double target, int count) {
  ModalOptions mo;
  mo.count = count;
  mo.target_hz = target;
  const ModalResult r = compute_modes(s, mo);
  double best = 0;
  for (size_t k = 0; k < r.frequency.size(); ++k)
    if (axial_variation(s.mesh, r.shapes.col(static_cast<Eigen::Index>(k))) < 0.02 &&
        std::abs(r.frequency[k] - target) < std::abs(best - target))
      best = r.frequency[k];
  return best;
}

TEST(HelmholtzCylinder, FirstTransverseModeWithinHalfPercent) {
  const auto s = cylinder_system(2, 4, 34, OutletCondition::rigid, WallCondition::rigid);
  const double exact = 1.8412 * kC / (2 * std::numbers::pi * kA);  // (1,1): first zero of J1'
  EXPECT_NEAR(transverse_mode_near(s, exact, 8) / exact, 1.0, 0.005);
}

TEST(HelmholtzCylinder, FirstRadialModeAtJ1Zero) {
  const auto s = cylinder_system(2, 5, 17, OutletCondition::rigid, WallCondition::rigid);
  const double exact = 3.8317 * kC / (2 * std::numbers::pi * kA);  // (0,2): first non-zero root of J0' = -J1
  EXPECT_NEAR(transverse_mode_near(s, exact, 12) / exact, 1.0, 0.005);
}

// With the 1D model's yielding walls on both sides, a plane-wave duct must give the 1D model's formants and
// bandwidths: the same constants per unit wall area enter both.
TEST(HelmholtzCylinder, ImpedanceWallsMatchTheOneDimensionalModel) {
  const auto s = cylinder_system(2, 2, 17, OutletCondition::zero, WallCondition::impedance);
  std::vector<double> f;
  for (double x = 20; x <= 3000; x += 50) f.push_back(x);
  const Formant3dResult r = find_formants_3d(s, sweep_frequencies(s, f));
  AreaFunction af;
  for (int i = 0; i < 34; ++i) {
    af.length.push_back(kL / 34);
    af.area.push_back(std::numbers::pi * kA * kA);
  }
  TubeModelOptions t = TubeModelOptions::lossless(Radiation::open_end);
  t.yielding_walls = true;
  FormantOptions fo;
  fo.f_max = 3000;
  fo.count = 3;
  const FormantResult one_d = find_formants(af, t, fo);
  ASSERT_GE(r.formants.size(), 3u);
  ASSERT_EQ(one_d.formants.size(), 3u);
  for (size_t n = 0; n < 3; ++n) {
    EXPECT_NEAR(r.formants[n].frequency / one_d.formants[n].frequency, 1.0, 0.003) << "F" << n + 1;
    EXPECT_NEAR(r.formants[n].bandwidth / one_d.formants[n].bandwidth, 1.0, 0.05) << "B" << n + 1;
    EXPECT_NEAR(r.formants[n].complex_frequency / r.formants[n].frequency, 1.0, 0.002) << "F" << n + 1;
    EXPECT_NEAR(r.formants[n].complex_bandwidth / r.formants[n].bandwidth, 1.0, 0.05) << "B" << n + 1;
  }
}

TEST(HelmholtzCylinder, LinearElementsConvergeAtSecondOrder) {
  // F5 of the zero-outlet duct (4632 Hz) on three axial refinements: the error falls ~4x per halving of h.
  std::vector<double> err;
  for (int layers : {17, 34, 68}) {
    const auto s = cylinder_system(1, 2, layers, OutletCondition::zero, WallCondition::rigid);
    ModalOptions mo;
    mo.count = 5;
    err.push_back(std::abs(compute_modes(s, mo).frequency[4] / (9 * kC / (4 * kL)) - 1));
  }
  EXPECT_GT(err[0] / err[1], 3.0);
  EXPECT_GT(err[1] / err[2], 3.0);
}

TEST(HelmholtzInput, MeshWithoutOutletIsAOneLineInputError) {
  TetMesh m = test::structured_cylinder(15, 170, 2, 8);
  for (int f = 0; f < m.num_boundary_faces(); ++f)
    if (m.boundary_labels[f] == surface_label::outlet) m.boundary_labels[f] = surface_label::wall(0);
  try {
    make_acoustic_mesh(m);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no boundary group named outlet"), std::string::npos) << what;
    EXPECT_NE(what.find("groups found: inlet, wall_0"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
}

TEST(HelmholtzInput, InvertedTetrahedronIsAnInputError) {
  TetMesh m = test::structured_cylinder(15, 170, 2, 8);
  std::swap(m.T(7, 0), m.T(7, 1));
  try {
    make_acoustic_mesh(m);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("1 of " + std::to_string(m.num_tets()) + " tetrahedra are inverted"), std::string::npos)
        << what;
    EXPECT_NE(what.find("element 7"), std::string::npos) << what;
  }
}

TEST(HelmholtzInput, FrequencyBeyondResolutionWarnsWithTheResolvableMaximum) {
  const AcousticMesh m = make_acoustic_mesh(test::structured_cylinder(15, 170, 2, 8), {1});  // 21 mm layers
  const MeshResolution r = mesh_resolution(m, kC);
  EXPECT_GT(r.longest_edge, 0.02125);                 // at least a layer
  EXPECT_LT(r.longest_edge, std::hypot(0.02125, 0.015));  // at most a layer and a ring-to-ring diagonal
  EXPECT_NEAR(r.f_max_resolved, kC / (6 * r.longest_edge), 1e-6);
  const std::string w = resolution_warning(m, kC, 10000);
  EXPECT_NE(w.find("resolves only up to " + std::to_string(std::lround(r.f_max_resolved)) + " Hz"),
            std::string::npos)
      << w;
  EXPECT_EQ(resolution_warning(m, kC, 0.9 * r.f_max_resolved), "");
}

}  // namespace
}  // namespace vtrecon::acoustics
