// Every seed of tests/fuzz/corpus/<target>/ and every fuzz finding kept in tests/fuzz/regressions/<target>/ goes
// through the same reader calls as the libFuzzer harness (tests/fuzz/fuzz_targets.hpp): each must end normally or
// with a vtrecon::Error -- never another exception, a crash or a sanitizer report (the ASan+UBSan suite runs this).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "fuzz_targets.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> out;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = vtrecon::test::source_dir() / "tests" / "fuzz" / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class FuzzInputs : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzInputs, EndNormallyOrWithAVtreconError) {
  const auto target = vtrecon::fuzz::targets().at(GetParam());
  const std::vector<fs::path> files = inputs(GetParam());
  ASSERT_FALSE(files.empty()) << "no seeds for " << GetParam();
  int accepted = 0, rejected = 0;
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      target(reinterpret_cast<const uint8_t*>(data.data()), data.size());
      ++accepted;
    } catch (const vtrecon::Error& e) {
      ++rejected;
      EXPECT_FALSE(std::string(e.what()).empty()) << f;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "message of " << f << " spans lines";
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": a non-vtrecon exception escaped: " << e.what();
    }
  }
  // The seeds are valid files of their format except the deliberate near-misses: some must be accepted.
  EXPECT_GT(accepted, 0) << GetParam();
  std::error_code ec;
  fs::remove_all(vtrecon::fuzz::scratch_dir(), ec);
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzInputs,
                         ::testing::Values("obj", "ply", "assimp", "scene", "fem_ansys", "fem_tetgen", "msh",
                                           "area_function"));

}  // namespace
