// The transmission-line model on a uniform tube 17.5 cm, 4 cm^2 (issue 8 acceptance numbers).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <vtrecon/acoustics/find_formants.hpp>
#include <vtrecon/error.hpp>

using namespace vtrecon::acoustics;

namespace {
const AreaFunction kTube = uniform_tube(0.175, 4e-4, 10);

std::vector<Formant> formants_of(const TubeModelOptions& m, const AreaFunction& af = kTube) {
  return find_formants(af, m).formants;
}

void expect_formants(const std::vector<Formant>& f, const std::vector<double>& want, double rel) {
  ASSERT_GE(f.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k)
    EXPECT_NEAR(f[k].frequency, want[k], rel * want[k]) << "F" << k + 1;
}
}  // namespace

TEST(TubeModel, LosslessClosedOpenTubeQuarterWaveResonances) {
  const auto f = formants_of(TubeModelOptions::lossless(Radiation::open_end));
  expect_formants(f, {500, 1500, 2500, 3500, 4500}, 0.001);
}

TEST(TubeModel, LipInertanceOnly) {
  const auto f = formants_of(TubeModelOptions::lossless(Radiation::inertance));
  expect_formants(f, {474.1, 1423.6, 2376.5, 3334.3, 4297.4}, 0.002);
}

TEST(TubeModel, DefaultLossesAndRadiation) {
  const auto f = formants_of(TubeModelOptions{});
  expect_formants(f, {493.2, 1433.9, 2388.2, 3351.7, 4322.4}, 0.005);
  EXPECT_NEAR(f[0].bandwidth, 32.0, 3.2);
  for (const auto& x : f) EXPECT_FALSE(x.bandwidth_one_sided);
  // Bandwidths grow with frequency (radiation and boundary-layer losses rise with f).
  EXPECT_GT(f[4].bandwidth, f[2].bandwidth);
}

TEST(TubeModel, LumpedTSectionsConvergeToDistributed) {
  TubeModelOptions lumped;
  lumped.sections = SectionModel::lumped_t;
  const auto coarse = formants_of(lumped, uniform_tube(0.175, 4e-4, 10));
  const auto fine = formants_of(lumped, uniform_tube(0.175, 4e-4, 200));
  const auto exact = formants_of(TubeModelOptions{});
  // 10 sections of 1.75 cm are too coarse at F5; 200 sections match the exact line within 0.05 %.
  EXPECT_GT(std::abs(coarse[4].frequency - exact[4].frequency), 0.02 * exact[4].frequency);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(fine[k].frequency, exact[k].frequency, 5e-4 * exact[k].frequency);
}

TEST(TubeModel, EachLossCanBeSwitched) {
  TubeModelOptions all, rigid = all, inviscid = all;
  rigid.yielding_walls = false;
  inviscid.viscous = false;
  const auto fa = formants_of(all), fr = formants_of(rigid), fi = formants_of(inviscid);
  // Yielding walls raise F1 (474 -> 493 Hz) and widen B1; viscosity widens the higher bandwidths.
  EXPECT_GT(fa[0].frequency - fr[0].frequency, 15.0);
  EXPECT_GT(fa[0].bandwidth, fr[0].bandwidth * 2.0);
  EXPECT_GT(fa[3].bandwidth, fi[3].bandwidth + 5.0);
}

TEST(TubeModel, RadiationVariants) {
  TubeModelOptions rl, piston;
  piston.radiation = Radiation::piston_baffle;
  const auto a = formants_of(rl), b = formants_of(piston);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(a[k].frequency, b[k].frequency, 0.005 * a[k].frequency);
  // The baffled piston's resistance tends to rho c / A at high ka, its reactance to 0.
  TubeModelOptions o;
  o.radiation = Radiation::piston_baffle;
  const cplx z = radiation_impedance(o, 4e-4, 60000.0);
  EXPECT_NEAR(z.real(), 1.14 * 350 / 4e-4, 0.05 * 1.14 * 350 / 4e-4);
  // Low frequency: the R||L model and the piston share the inertance 8 rho / (3 pi sqrt(pi A)).
  const double L = 8 * 1.14 / (3 * std::numbers::pi * std::sqrt(std::numbers::pi * 4e-4));
  EXPECT_NEAR(radiation_impedance(o, 4e-4, 50.0).imag(), 2 * std::numbers::pi * 50 * L, 0.01 * 2 * std::numbers::pi * 50 * L);
}

TEST(TubeModel, InputImpedanceOfLosslessOpenTube) {
  // Z_in = j (rho c / A) tan(k L) for a lossless tube with p = 0 at the far end.
  const auto o = TubeModelOptions::lossless(Radiation::open_end);
  const double f = 700.0, k = 2 * std::numbers::pi * f / 350.0;
  const cplx z = evaluate_tract(kTube, o, f).z_in;
  const double want = 1.14 * 350 / 4e-4 * std::tan(k * 0.175);
  EXPECT_NEAR(z.imag(), want, 1e-6 * std::abs(want));
  EXPECT_NEAR(z.real(), 0.0, 1e-6 * std::abs(want));
}

TEST(TubeModel, FlowSourceGlottis) {
  TubeModelOptions closed, stiff, soft;
  stiff.glottis = soft.glottis = Glottis::flow_source;
  stiff.glottal.resistance = 1e15;  // an ideal source again
  soft.glottal.resistance = 2e6;
  const auto fc = formants_of(closed), fs = formants_of(stiff), fo = formants_of(soft);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(fs[k].frequency, fc[k].frequency, 1e-4 * fc[k].frequency);
  // A finite glottal impedance damps the resonances.
  EXPECT_GT(fo[0].bandwidth, fc[0].bandwidth + 5.0);
}

TEST(TubeModel, RefinementAgreesWithGridEstimate) {
  const auto f = formants_of(TubeModelOptions{});
  for (const auto& x : f) EXPECT_NEAR(x.frequency, x.grid_estimate, 1.0);
}

TEST(TubeModel, BadOptionsAreInputErrors) {
  TubeModelOptions o;
  o.air.c = 0.0;
  EXPECT_THROW(find_formants(kTube, o), vtrecon::InputError);
  FormantOptions fo;
  fo.df = -1;
  EXPECT_THROW(find_formants(kTube, TubeModelOptions{}, fo), vtrecon::InputError);
  fo = {};
  fo.quantity = FormantQuantity::p_lips;
  EXPECT_THROW(find_formants(kTube, TubeModelOptions::lossless(Radiation::open_end), fo), vtrecon::InputError);
  AreaFunction one;
  one.length = {0.1};
  one.area = {1e-4};
  EXPECT_THROW(find_formants(one, TubeModelOptions{}), vtrecon::InputError);
}
