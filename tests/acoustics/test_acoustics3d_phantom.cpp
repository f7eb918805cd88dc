// 3D Helmholtz against the 1D model on a phantom vocal tract (issue 18, "our cavities"), and the 3D outputs a
// person uses: vowel_3d.wav (read back by libsndfile, and by Praat when installed) and the |p| wall pictures.
//
// The phantom is the default phantom's tract (the bundled /a/, a 90-degree bend, superelliptic sections, wide and
// flat in the mouth) WITHOUT its six blind side branches: a side branch is a resonator the 1D area function cannot
// carry (docs/acoustics3d.md measures how far the branched phantom parts), so the 3 % agreement of the issue is a
// property of the tube. Meshed coarsely (5 mm) so the suite runs in seconds; the 1D model is the phantom's exact
// area function (the one the reconstruction recovers to 0.06 % median area error).
#include <gtest/gtest.h>

#include <run_command.hpp>
#include <sndfile.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include <test_paths.hpp>
#include <vtrecon/acoustics/analyse_cavity_3d.hpp>
#include <vtrecon/acoustics/compare_1d_3d.hpp>
#include <vtrecon/acoustics/synthesize_vowel_3d.hpp>
#include <vtrecon/acoustics/wall_pressure.hpp>
#include <vtrecon/biomech/make_phantom.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>
#include <vtrecon/mesh/write_tet_mesh.hpp>
#include <vtrecon/viewer_offscreen/image.hpp>
#include <vtrecon/viewer_offscreen/render_surface_field.hpp>

using namespace vtrecon;
using namespace vtrecon::acoustics;
namespace fs = std::filesystem;

namespace {

struct PhantomTract {
  TetMesh mesh;
  acoustics::AreaFunction area_function;
};

const PhantomTract& phantom_tract() {
  static const PhantomTract t = [] {
    PhantomOptions po;
    po.area_function = area_function_preset("a");  // no branches, no gaps: the designed tube and its articulators
    const PhantomResult ph = make_phantom(po);
    VolumeMeshOptions vo;  // coarse: 5 mm elements (6 linear nodes per wavelength to ~11 kHz along mean edges)
    vo.facet_size_mm = 5.0;
    vo.cell_size_mm = 5.0;
    vo.facet_distance_mm = 0.5;
    vo.edge_size_mm = 4.0;
    PhantomTract r;
    r.mesh = tetrahedralize(ph.cavity, vo).mesh;
    r.mesh.name = "phantom_a";
    std::vector<double> s, a;
    for (const auto& st : ph.stations) {
      s.push_back(st.s_mm);
      a.push_back(st.area_mm2);
    }
    r.area_function = sections_to_area_function(s, a, {}, "phantom /a/ stations");
    return r;
  }();
  return t;
}

Analysis3dOptions coarse_options(OutletCondition outlet) {
  Analysis3dOptions o;
  o.mesh.order = 1;
  o.solver.outlet = outlet;
  o.solver.wall = WallCondition::impedance;
  o.f_max = 4000;  // the "below 4 kHz"
  o.df = 50;
  o.formants.count = 4;
  o.modes = 0;
  o.fields = false;
  o.plot = false;
  o.vowel = false;
  return o;
}

// Runs a shell command: exit status and stdout.
std::pair<int, std::string> run(const std::string& cmd) { return vtrecon::test::run_command(cmd); }

}  // namespace

// F1-F3 of the 3D solver and of the 1D model of the same tract agree within the 3 % below 4 kHz, for the
// piston-in-a-baffle and the p = 0 lip conditions (measured: within 0.9 %, docs/acoustics3d.md).
TEST(Acoustics3dPhantom, F1ToF3AgreeWithThe1dModelWithin3PercentBelow4kHz) {
  const PhantomTract& t = phantom_tract();
  for (OutletCondition outlet : {OutletCondition::baffle, OutletCondition::zero}) {
    const Analysis3dOptions o = coarse_options(outlet);
    const Analysis3dResult r = analyse_cavity_3d(t.mesh, o);
    const Comparison1d3d c = compare_with_1d(t.area_function, r, o);
    ASSERT_GE(c.difference.size(), 3u) << to_string(outlet);
    for (int k = 0; k < 3; ++k) {
      const double f3 = r.formants.formants[k].frequency, f1 = c.one_d_formants.formants[k].frequency;
      std::printf("%s F%d: 3D %.1f Hz, 1D %.1f Hz (%+.2f %%)\n", to_string(outlet).c_str(), k + 1, f3, f1,
                  100 * c.difference[k]);
      EXPECT_LT(f3, 4000.0);
      EXPECT_LT(std::abs(c.difference[k]), 0.03) << to_string(outlet) << " F" << k + 1;
    }
  }
}

// The 3D vowel: a 1 s WAV at 44.1 kHz that libsndfile reads back, peak-normalised, and whose spectrum Praat's
// formant tracker reads with F1 and F2 within 5 % of the 3D formants (the 1D path's test, on the 3D response),
// here from a coarse 50 Hz sweep, which the interpolation of 1/H has to bridge.
TEST(Acoustics3dPhantom, SynthesizedVowelFrom3dResponseIsReadableAndHasThe3dFormants) {
  const PhantomTract& t = phantom_tract();
  Analysis3dOptions o = coarse_options(OutletCondition::baffle);
  o.f_max = 5000;
  o.vowel = true;
  const Analysis3dResult r = analyse_cavity_3d(t.mesh, o);
  ASSERT_FALSE(r.vowel.samples.empty());
  const fs::path dir = vtrecon::test::scratch_dir("vowel3d");
  write_analysis_3d_outputs(r, o, dir);
  ASSERT_TRUE(fs::exists(dir / "vowel_3d.wav"));
  EXPECT_FALSE(fs::exists(dir / "vowel_3d.wav.tmp"));
  SF_INFO info{};
  SNDFILE* f = sf_open((dir / "vowel_3d.wav").c_str(), SFM_READ, &info);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(info.samplerate, 44100);
  EXPECT_EQ(info.channels, 1);
  EXPECT_EQ(info.frames, 44100);
  std::vector<float> back(info.frames);
  EXPECT_EQ(sf_readf_float(f, back.data(), info.frames), info.frames);
  sf_close(f);
  float peak = 0.f;
  for (float v : back) peak = std::max(peak, std::abs(v));
  EXPECT_NEAR(peak, 0.9f, 0.001f);
  std::ifstream js(dir / "formants_3d.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["vowel_3d"]["pulses"], 100);  // f0 100 Hz for 1 s

  if (run("command -v praat >/dev/null 2>&1").first != 0) GTEST_SKIP() << "praat is not installed";
  const fs::path script = vtrecon::test::source_dir() / "tests/acoustics/praat_formants.praat";
  const auto [rc, out] = run("praat --run " + script.string() + " " + (dir / "vowel_3d.wav").string() + " 5000");
  ASSERT_EQ(rc, 0) << out;
  double p1 = 0, p2 = 0, p3 = 0;
  ASSERT_EQ(std::sscanf(out.c_str(), "%lf %lf %lf", &p1, &p2, &p3), 3) << out;
  const double F1 = r.formants.formants.at(0).frequency, F2 = r.formants.formants.at(1).frequency;
  std::printf("3D F1 %.1f F2 %.1f | Praat burg F1 %.1f F2 %.1f\n", F1, F2, p1, p2);
  EXPECT_NEAR(p1, F1, 0.05 * F1);
  EXPECT_NEAR(p2, F2, 0.05 * F2);
}

// The sampled response the vowel is made from: exact between samples for a one-pole H (the interpolation of 1/H),
// linear to 0 below the sweep, zero above f_max and tapered below it.
TEST(Acoustics3dPhantom, SampledResponseInterpolatesAPoleExactlyAndTapers) {
  const cplx pole(1000.0, 25.0), a(3e4, 1e3);
  auto exact = [&](double f) { return f * a / (f - pole); };  // P_rad = f x const x H, H one pole
  Sweep3d s;
  for (int k = 1; k <= 100; ++k) {
    Response3d x;
    x.frequency = 50.0 * k;
    x.p_radiated = exact(x.frequency);
    s.response.push_back(x);
  }
  const SampledRadiatedResponse h(s, 0.05);
  for (double f : {1000.0, 1012.5, 987.0, 2222.2})
    EXPECT_NEAR(std::abs(h(f) / exact(f) - 1.0), 0.0, 1e-9) << f;  // 50 Hz steps, B = 50 Hz: still exact
  EXPECT_NEAR(std::abs(h(25.0) / (0.5 * exact(50.0)) - 1.0), 0.0, 1e-12);  // below the sweep: linear to DC
  EXPECT_EQ(std::abs(h(5001.0)), 0.0);
  EXPECT_NEAR(std::abs(h(4875.0) / exact(4875.0)), 0.5, 1e-9);  // the taper's midpoint (4750..5000 Hz)
  EXPECT_THROW(SampledRadiatedResponse(Sweep3d{}, 0.05), InputError);
}

// |p| on the wall: every cavity boundary triangle, |p| ~ 0 on the p = 0 lips and largest at the glottis end at F1;
// the command writes pressure_F<k>.png next to pressure_F<k>.vtu and vowel_3d.wav, and the PNGs read back.
TEST(Acoustics3dPhantom, WallPressurePicturesAndVowelFromTheCommand) {
  const PhantomTract& t = phantom_tract();
  Analysis3dOptions o = coarse_options(OutletCondition::zero);
  o.fields = true;
  o.formants.count = 2;
  o.f_max = 1500;
  const Analysis3dResult r = analyse_cavity_3d(t.mesh, o);
  ASSERT_EQ(r.fields.size(), 2u);
  const WallPressure w = wall_pressure(r.system.mesh, r.fields[0]);
  EXPECT_EQ(w.surface.num_faces(), r.system.mesh.num_faces());
  double p_out = 0, p_in = 0, p_max = 0;
  for (int f = 0; f < w.surface.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const double v = w.abs_p[w.surface.F(f, k)];
      p_max = std::max(p_max, v);
      if (w.surface.labels[f] == surface_label::outlet) p_out = std::max(p_out, v);
      if (w.surface.labels[f] == surface_label::inlet) p_in = std::max(p_in, v);
    }
  EXPECT_LT(p_out, 1e-9 * p_max);
  EXPECT_GT(p_in, 0.5 * p_max);

  const fs::path dir = vtrecon::test::scratch_dir("wall_png");
  write_tet_mesh(t.mesh, dir / "phantom_a.msh");
  const auto [rc, out] = run(vtrecon::test::tool_path().string() + " acoustics3d " + (dir / "phantom_a.msh").string() +
                             " -o " + (dir / "out").string() +
                             " --order 1 --outlet zero --fmax 1500 --df 50 --formants 2 --modes 0 --duration 0.2 2>&1");
  ASSERT_EQ(rc, 0) << out;
  for (int k = 1; k <= 2; ++k) {
    const fs::path png = dir / "out" / ("pressure_F" + std::to_string(k) + ".png");
    ASSERT_TRUE(fs::exists(png)) << out;
    EXPECT_TRUE(fs::exists(dir / "out" / ("pressure_F" + std::to_string(k) + ".vtu")));
    const Image img = read_png(png);
    EXPECT_EQ(img.width, 1400);
    EXPECT_EQ(img.height, 1000);
  }
  EXPECT_TRUE(fs::exists(dir / "out/vowel_3d.wav"));
  EXPECT_NE(out.find("vowel_3d.wav"), std::string::npos) << out;
}

// The colour map and the field picture: viridis' end and middle anchors; two squares facing the lateral camera,
// one at the field's minimum and one at its maximum, fill the picture with violet and yellow (lit, so scaled),
// far more than the colour bar alone could; a value per vertex is required.
TEST(SurfaceFieldPicture, ColoursFacesByTheirValues) {
  EXPECT_EQ(viridis(0.0).to8(), (Rgb8{0x44, 0x01, 0x54}));
  EXPECT_EQ(viridis(1.0).to8(), (Rgb8{0xFD, 0xE7, 0x25}));
  EXPECT_EQ(viridis(0.5).to8(), (Rgb8{0x21, 0x91, 0x8C}));
  EXPECT_EQ(viridis(7.0).to8(), viridis(1.0).to8());  // clamped
  TriMesh sq;  // x-z plane (y = 0): the default frame's lateral camera looks along +y
  sq.V.resize(8, 3);
  sq.V << 0, 0, 0, 10, 0, 0, 10, 0, 10, 0, 0, 10, 12, 0, 0, 22, 0, 0, 22, 0, 10, 12, 0, 10;
  sq.F.resize(4, 3);
  sq.F << 0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7;
  sq.name = "squares";
  const std::vector<double> v = {0, 0, 0, 0, 5, 5, 5, 5};
  SurfaceFieldOptions o;
  o.width = 600;
  o.height = 400;
  o.unit = "|p|, Pa";
  const SurfaceFieldImage img = render_surface_field(sq, v, o);
  EXPECT_EQ(img.value_min, 0.0);
  EXPECT_EQ(img.value_max, 5.0);
  long violet = 0, yellow = 0;
  for (int y = 0; y < img.image.height; ++y)
    for (int x = 0; x < img.image.width; ++x) {
      const Rgb8 c = img.image.at(x, y);
      if (c.b > 30 && c.g * 5 < c.b && c.r > c.g) ++violet;
      if (c.g > 100 && c.b * 3 < c.g && c.r > c.b) ++yellow;
    }
  const double n = static_cast<double>(img.image.width) * img.image.height;
  EXPECT_GT(violet / n, 0.05) << violet;
  EXPECT_GT(yellow / n, 0.05) << yellow;
  EXPECT_THROW(render_surface_field(sq, {0, 1}, o), InputError);
}
