// Published area functions against the formants published with them (../shared/reference/areafunctions).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <test_paths.hpp>
#include <vtrecon/acoustics/find_formants.hpp>

using namespace vtrecon::acoustics;
namespace fs = std::filesystem;

namespace {

struct Reported {
  std::string file, kind;
  double F[4];
};

// reported_formants.csv: file,kind,F1,F2,F3,F4,ref; kind may be quoted and hold commas; F4 may be empty.
std::vector<Reported> read_reported() {
  std::ifstream in(vtrecon::test::shared_dir() / "reference/areafunctions/reported_formants.csv");
  std::string line;
  std::getline(in, line);
  std::vector<Reported> out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cur;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) cells.push_back(cur), cur.clear();
      else cur += ch;
    }
    cells.push_back(cur);
    if (cells.size() < 7) continue;
    Reported r;
    r.file = cells[0];
    r.kind = cells[1];
    for (int k = 0; k < 4; ++k) r.F[k] = cells[2 + k].empty() ? std::nan("") : std::stod(cells[2 + k]);
    out.push_back(r);
  }
  return out;
}

AreaFunction load(const std::string& file) {
  return read_area_function_csv(vtrecon::test::shared_dir() / "reference/areafunctions" / file);
}

}  // namespace

TEST(ReferenceFormants, Story2008SondhiSchroeterWithinOnePercent) {
  VTRECON_REQUIRE_SHARED();
  const auto reported = read_reported();
  FormantOptions fo;
  fo.quantity = FormantQuantity::p_lips;  // Story's h = P_lips/U_glottis
  int files = 0;
  double worst[4] = {0, 0, 0, 0}, worst_default[4] = {0, 0, 0, 0};
  std::string worst_default_file;
  for (const auto& r : reported) {
    if (r.file.rfind("story2008_", 0) != 0) continue;
    ++files;
    const AreaFunction af = load(r.file);
    const auto f = find_formants(af, TubeModelOptions::sondhi_schroeter(), fo).formants;
    const auto d = find_formants(af, TubeModelOptions{}).formants;
    ASSERT_GE(f.size(), 4u) << r.file;
    ASSERT_GE(d.size(), 4u) << r.file;
    std::printf("%-26s SS:", r.file.c_str());
    for (int k = 0; k < 4; ++k) {
      const double e = (f[k].frequency - r.F[k]) / r.F[k], ed = (d[k].frequency - r.F[k]) / r.F[k];
      EXPECT_NEAR(f[k].frequency, r.F[k], 0.01 * r.F[k]) << r.file << " F" << k + 1;
      worst[k] = std::max(worst[k], std::abs(e));
      if (std::abs(ed) > worst_default[k]) {
        worst_default[k] = std::abs(ed);
        if (k == 0) worst_default_file = r.file;
      }
      std::printf(" %7.1f (%+.2f%%)", f[k].frequency, 100 * e);
    }
    std::printf("  default:");
    for (int k = 0; k < 4; ++k) std::printf(" %+.1f%%", 100 * (d[k].frequency - r.F[k]) / r.F[k]);
    std::printf("\n");
  }
  EXPECT_EQ(files, 25);
  std::printf("max |error| Sondhi-Schroeter: F1 %.2f%% F2 %.2f%% F3 %.2f%% F4 %.2f%%\n", 100 * worst[0],
              100 * worst[1], 100 * worst[2], 100 * worst[3]);
  std::printf("max |difference| default model: F1 %.1f%% (%s) F2 %.1f%% F3 %.1f%% F4 %.1f%%\n",
              100 * worst_default[0], worst_default_file.c_str(), 100 * worst_default[1], 100 * worst_default[2],
              100 * worst_default[3]);
  // The standard wall model (24 kg/m^2) raises F1 of closed vowels much less than Sondhi's f_t = 200 Hz:
  // the default model's F1 of /i/ and /u/ lies >10 % below Story's, its F3-F4 stay within 1 %.
  EXPECT_GT(worst_default[0], 0.10);
  EXPECT_LT(worst_default[2], 0.01);
  EXPECT_LT(worst_default[3], 0.01);
}

TEST(ReferenceFormants, Story1996TableIIIAgainstTableIV) {
  VTRECON_REQUIRE_SHARED();
  const auto reported = read_reported();
  std::map<std::string, const Reported*> natural, simulated;
  for (const auto& r : reported) {
    if (r.file.rfind("story1996_", 0) != 0) continue;
    (r.kind.rfind("measured", 0) == 0 ? natural : simulated)[r.file] = &r;
  }
  ASSERT_EQ(simulated.size(), 12u);
  FormantOptions ss_fo;
  ss_fo.quantity = FormantQuantity::p_lips;
  double sum_sim[2][3] = {}, sum_nat[2][3] = {};
  for (const auto& [file, sim] : simulated) {
    const AreaFunction af = load(file);
    const auto models = {TubeModelOptions{}, TubeModelOptions::sondhi_schroeter()};
    int m = 0;
    std::printf("%-18s", file.c_str());
    for (const auto& model : models) {
      const auto f = find_formants(af, model, m == 0 ? FormantOptions{} : ss_fo).formants;
      ASSERT_GE(f.size(), 3u) << file;
      std::printf(m == 0 ? " default" : "  SS");
      for (int k = 0; k < 3; ++k) {
        sum_sim[m][k] += std::abs(f[k].frequency - sim->F[k]) / sim->F[k];
        sum_nat[m][k] += std::abs(f[k].frequency - natural.at(file)->F[k]) / natural.at(file)->F[k];
        std::printf(" %6.0f", f[k].frequency);
      }
      ++m;
    }
    std::printf("  | Table IV S %4.0f %4.0f %4.0f  N %4.0f %4.0f %4.0f\n", sim->F[0], sim->F[1], sim->F[2],
                natural.at(file)->F[0], natural.at(file)->F[1], natural.at(file)->F[2]);
  }
  for (int m = 0; m < 2; ++m)
    std::printf("%s: mean |diff| vs simulated F1 %.1f%% F2 %.1f%% F3 %.1f%%; vs natural F1 %.1f%% F2 %.1f%% F3 "
                "%.1f%%\n",
                m == 0 ? "default" : "Sondhi-Schroeter", 100 * sum_sim[m][0] / 12, 100 * sum_sim[m][1] / 12,
                100 * sum_sim[m][2] / 12, 100 * sum_nat[m][0] / 12, 100 * sum_nat[m][1] / 12,
                100 * sum_nat[m][2] / 12);
  // Story's 1996 simulation used a time-domain model of its own; the frequency-domain Sondhi-Schroeter model
  // on the same table lands within a few percent of it on average.
  for (int k = 0; k < 3; ++k) EXPECT_LT(sum_sim[1][k] / 12, 0.10) << "F" << k + 1;
}
