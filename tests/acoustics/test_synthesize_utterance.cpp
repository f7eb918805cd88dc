// The time-domain line analog of a moving tract: stable, deterministic, and its sound has the formants of the
// frequency-domain model of the same area functions (Praat's Burg tracker on the WAV, in the steady holds).
#include <gtest/gtest.h>

#include <run_command.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "test_paths.hpp"
#include <vtrecon/acoustics/find_formants.hpp>
#include <vtrecon/acoustics/synthesize_utterance.hpp>
#include <vtrecon/error.hpp>

namespace vtrecon::acoustics {
namespace {

namespace fs = std::filesystem;

// Runs a shell command: exit status and stdout.
std::pair<int, std::string> run(const std::string& cmd) { return vtrecon::test::run_command(cmd); }

// Two-tube vowels (Fant's nomograms): /a/ narrow back, wide front; /i/ wide back, narrow front. 1 cm sections.
AreaFunction two_tube(double back_cm2, double front_cm2, int back_cm, int front_cm) {
  AreaFunction af;
  for (int k = 0; k < back_cm + front_cm; ++k) {
    af.length.push_back(0.01);
    af.area.push_back((k < back_cm ? back_cm2 : front_cm2) * 1e-4);
  }
  af.source = "two-tube";
  return af;
}

std::vector<double> formants(const AreaFunction& af) {
  FormantOptions fo;
  fo.count = 3;
  std::vector<double> f;
  for (const Formant& x : find_formants(af, TubeModelOptions{}, fo).formants) f.push_back(x.frequency);
  return f;
}

std::vector<double> praat(const fs::path& wav, double t0, double t1) {
  const fs::path script = test::source_dir() / "tests/acoustics/praat_formants_range.praat";
  std::ostringstream cmd;
  cmd << "praat --run " << script << " " << wav << " 5000 " << t0 << " " << t1;
  const auto [rc, out] = run(cmd.str());
  EXPECT_EQ(rc, 0) << out;
  std::istringstream in(out);
  std::vector<double> f(3, 0.0);
  in >> f[0] >> f[1] >> f[2];
  return f;
}

TEST(SynthesizeUtterance, StableAndDeterministic) {
  const std::vector<UtteranceFrame> frames = {{0.0, two_tube(1, 7, 9, 8)}, {0.2, two_tube(7, 1, 10, 6)}};
  UtteranceOptions o;
  o.hold_start_s = o.hold_end_s = 0.1;
  const UtteranceResult a = synthesize_utterance(frames, o), b = synthesize_utterance(frames, o);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_NEAR(a.duration_s, 0.4, 1e-12);
  EXPECT_NEAR(static_cast<double>(a.samples.size()), 0.4 * 44100, 2);
  EXPECT_LE(a.max_cfl, 0.5 + 1e-12);
  EXPECT_EQ(a.internal_rate % 44100, 0);
  float peak = 0;
  for (float s : a.samples) {
    ASSERT_TRUE(std::isfinite(s));
    peak = std::max(peak, std::abs(s));
  }
  EXPECT_NEAR(peak, 0.9f, 1e-6);
  EXPECT_THROW(synthesize_utterance(std::vector<UtteranceFrame>{}, o), InputError);
  const std::vector<UtteranceFrame> backwards = {{0.2, two_tube(1, 7, 9, 8)}, {0.1, two_tube(7, 1, 10, 6)}};
  EXPECT_THROW(synthesize_utterance(backwards, o), InputError);
}

TEST(SynthesizeUtterance, PraatFollowsTheModelInTheSteadyParts) {
  if (run("command -v praat >/dev/null 2>&1").first != 0) GTEST_SKIP() << "praat is not installed";
  const AreaFunction a = two_tube(1, 7, 9, 8), i = two_tube(7, 1, 10, 6);
  const std::vector<UtteranceFrame> frames = {{0.0, a}, {0.25, i}};
  UtteranceOptions o;
  o.hold_start_s = o.hold_end_s = 0.3;
  const UtteranceResult u = synthesize_utterance(frames, o);
  const fs::path dir = test::scratch_dir("utterance");
  write_wav(u.samples, u.sample_rate, dir / "ai.wav");
  const auto fa = formants(a), fi = formants(i);
  const auto pa = praat(dir / "ai.wav", 0.05, 0.25), pi = praat(dir / "ai.wav", 0.6, 0.8);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(pa[k], fa[k], 0.05 * fa[k]) << "/a/ F" << k + 1;
    EXPECT_NEAR(pi[k], fi[k], 0.05 * fi[k]) << "/i/ F" << k + 1;
  }
  // The transition is gradual: in its middle F2 lies between the end vowels' (no per-frame concatenation jump).
  const auto mid = praat(dir / "ai.wav", 0.40, 0.45);
  EXPECT_GT(mid[1], std::min(fa[1], fi[1]));
  EXPECT_LT(mid[1], std::max(fa[1], fi[1]));
  std::printf("/a/ model %.0f %.0f %.0f praat %.0f %.0f %.0f; /i/ model %.0f %.0f %.0f praat %.0f %.0f %.0f\n", fa[0],
              fa[1], fa[2], pa[0], pa[1], pa[2], fi[0], fi[1], fi[2], pi[0], pi[1], pi[2]);
}

}  // namespace
}  // namespace vtrecon::acoustics
