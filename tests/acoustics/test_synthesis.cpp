// Synthesis (glottal pulses, WAV) and the `vtrecon acoustics` command, with Praat as the independent analyser.
#include <gtest/gtest.h>

#include <run_command.hpp>
#include <sndfile.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include <test_paths.hpp>
#include <vtrecon/acoustics/synthesize_vowel.hpp>
#include <vtrecon/error.hpp>

using namespace vtrecon::acoustics;
namespace fs = std::filesystem;

namespace {

// Runs a shell command: exit status and stdout.
std::pair<int, std::string> run(const std::string& cmd) { return vtrecon::test::run_command(cmd); }

std::string tool() { return vtrecon::test::tool_path().string(); }

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

bool have_praat() { return run("command -v praat >/dev/null 2>&1").first == 0; }

}  // namespace

TEST(Synthesis, RosenbergPulseTrain) {
  GlottalPulseOptions g;
  g.f0 = 100.0;
  g.open_quotient = 0.6;
  g.amplitude = 3e-4;
  int pulses = 0;
  const auto u = rosenberg_pulse_train(g, 44100, 0.5, &pulses);
  EXPECT_EQ(pulses, 50);
  ASSERT_EQ(u.size(), 22050u);
  double peak = 0.0;
  long zeros = 0;
  for (double v : u) {
    peak = std::max(peak, v);
    if (v == 0.0) ++zeros;
  }
  EXPECT_NEAR(peak, 3e-4, 1e-6);
  EXPECT_NEAR(static_cast<double>(zeros) / u.size(), 0.4, 0.01);  // closed phase = 1 - OQ
  // The flow peaks at Tp = OQ * SQ / (1 + SQ) of the period.
  long imax = 0;
  for (long i = 0; i < 441; ++i)
    if (u[i] > u[imax]) imax = i;
  EXPECT_NEAR(imax / 441.0, 0.6 * 2.5 / 3.5, 0.005);
}

TEST(Synthesis, WavRoundTripAndBadOptions) {
  const AreaFunction af = uniform_tube(0.175, 4e-4, 10);
  SynthesisOptions o;
  o.duration = 0.3;
  const auto s = synthesize_vowel(af, TubeModelOptions{}, o);
  ASSERT_EQ(s.samples.size(), static_cast<size_t>(0.3 * 44100));
  const fs::path dir = vtrecon::test::scratch_dir("wav");
  write_wav(s.samples, s.sample_rate, dir / "t.wav");
  EXPECT_FALSE(fs::exists(dir / "t.wav.tmp"));
  SF_INFO info{};
  SNDFILE* f = sf_open((dir / "t.wav").c_str(), SFM_READ, &info);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(info.samplerate, 44100);
  EXPECT_EQ(info.channels, 1);
  EXPECT_EQ(info.frames, static_cast<sf_count_t>(s.samples.size()));
  std::vector<float> back(info.frames);
  sf_readf_float(f, back.data(), info.frames);
  sf_close(f);
  float peak = 0.f;
  for (float v : back) peak = std::max(peak, std::abs(v));
  EXPECT_NEAR(peak, 0.9f, 0.001f);

  o.glottis.f0 = -1;
  EXPECT_THROW(synthesize_vowel(af, TubeModelOptions{}, o), vtrecon::InputError);
  o = {};
  o.impulse_response_samples = 1000;
  EXPECT_THROW(synthesize_vowel(af, TubeModelOptions{}, o), vtrecon::InputError);
}

TEST(AcousticsCommand, WritesAllOutputsForCsvAndResultDirectory) {
  const fs::path dir = vtrecon::test::scratch_dir("cli");
  // A reconstruction result directory: area_function.csv with one row per section (uniform 17.5 cm, 4 cm^2).
  fs::create_directories(dir / "result");
  {
    std::ofstream af(dir / "result/area_function.csv");
    af << "s_mm,area_mm2\n";
    for (int k = 0; k <= 35; ++k) af << k * 5.0 << ",400\n";
  }
  const auto [rc, out] = run(tool() + " acoustics " + (dir / "result").string() + " --out " +
                             (dir / "out").string() + " --duration 0.3 2>&1");
  ASSERT_EQ(rc, 0) << out;
  for (const char* f : {"transfer_function.csv", "formants.json", "vowel.wav", "spectrum.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const auto j = read_json(dir / "out/formants.json");
  EXPECT_NEAR(j["formants_Hz"]["F1"].get<double>(), 493.2, 0.005 * 493.2);
  EXPECT_NEAR(j["formants_Hz"]["F5"].get<double>(), 4322.4, 0.005 * 4322.4);
  EXPECT_TRUE(j["bandwidths_Hz"]["B1"].is_number());
  EXPECT_EQ(j["options"]["model"]["loss_model"], "standard");
  EXPECT_EQ(j["options"]["model"]["wall"]["mass_kg_m2"], 24.0);
  EXPECT_NEAR(j["area_function"]["length_cm"].get<double>(), 17.5, 1e-9);
  std::ifstream csv(dir / "out/transfer_function.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("frequency_Hz,u_lips_over_u_glottis_magnitude_dB,u_lips_over_u_glottis_phase_rad", 0),
            0u);
  std::ifstream png(dir / "out/spectrum.png", std::ios::binary);
  char sig[8] = {};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");

  // Bad input: exit code 2 and a message naming the row.
  {
    std::ofstream bad(dir / "bad.csv");
    bad << "x_cm_from_glottis,area_cm2\n0.25,1\n0.75,0\n";
  }
  const auto [rc2, out2] = run(tool() + " acoustics " + (dir / "bad.csv").string() + " --out " +
                               (dir / "out_bad").string() + " 2>&1");
  EXPECT_EQ(rc2, 2);
  EXPECT_NE(out2.find("row 3"), std::string::npos) << out2;
  const auto [rc3, out3] = run(tool() + " acoustics " + (dir / "result").string() + " --out " +
                               (dir / "out_bad").string() + " --model nonsense 2>&1");
  EXPECT_EQ(rc3, 2);
  EXPECT_NE(out3.find("sondhi_schroeter"), std::string::npos) << out3;
}

// Praat's Burg formant tracker on the synthesized /a/ and /i/: F1 and F2 within 5 % of the model's formants.
TEST(AcousticsCommand, PraatFindsTheModelFormantsInTheSynthesizedVowels) {
  VTRECON_REQUIRE_SHARED();
  if (!have_praat()) GTEST_SKIP() << "praat is not installed";
  const fs::path dir = vtrecon::test::scratch_dir("praat");
  const fs::path script = vtrecon::test::source_dir() / "tests/acoustics/praat_formants.praat";
  for (const std::string vowel : {"aa", "iy"}) {
    const fs::path in = vtrecon::test::shared_dir() / ("reference/areafunctions/story2008_2002set_" + vowel + ".csv");
    const fs::path out = dir / vowel;
    const auto [rc, log] = run(tool() + " acoustics " + in.string() + " --out " + out.string() + " --no-png 2>&1");
    ASSERT_EQ(rc, 0) << log;
    const auto j = read_json(out / "formants.json");
    const double F1 = j["formants_Hz"]["F1"], F2 = j["formants_Hz"]["F2"];
    const auto [prc, pout] = run("praat --run " + script.string() + " " + (out / "vowel.wav").string() + " 5000");
    ASSERT_EQ(prc, 0) << pout;
    double p1 = 0, p2 = 0, p3 = 0;
    ASSERT_EQ(std::sscanf(pout.c_str(), "%lf %lf %lf", &p1, &p2, &p3), 3) << pout;
    std::printf("/%s/ model F1 %.1f F2 %.1f | Praat burg F1 %.1f F2 %.1f (%+.1f%%, %+.1f%%)\n", vowel.c_str(), F1,
                F2, p1, p2, 100 * (p1 - F1) / F1, 100 * (p2 - F2) / F2);
    EXPECT_NEAR(p1, F1, 0.05 * F1) << vowel;
    EXPECT_NEAR(p2, F2, 0.05 * F2) << vowel;
  }
}
