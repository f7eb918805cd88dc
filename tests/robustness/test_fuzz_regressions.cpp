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

// The findings one by one, with the message each must now give (the replay above only proves "no crash", and
// only the sanitizer build sees an undefined cast).
namespace {

std::string error_of(const std::string& target, const std::string& data) {
  try {
    vtrecon::fuzz::targets().at(target)(reinterpret_cast<const uint8_t*>(data.data()), data.size());
  } catch (const vtrecon::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FuzzFindings, PlyFaceIndexBeyondIntIsRejectedBeforeTheCast) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2.2e61\n";
  const std::string m = error_of("ply", ply);
  EXPECT_NE(m.find("face 0 refers to vertex"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a vertex index"), std::string::npos) << m;
}

TEST(FuzzFindings, FemNodeIdBeyondTwoToThe53IsRejected) {
  const std::string m = error_of("fem_ansys", std::string("1 0 0 0\n4.4e112 1 0 0\n") + '\0' + "1 2 3 3 4 4 4 4\n");
  EXPECT_NE(m.find("m.node:2: node id is not an integer within +-2^53"), std::string::npos) << m;
  const std::string t = error_of("fem_tetgen", std::string("2 3 0 0\n1 0 0 0\n2 1 0 0\n") + '\0' +
                                                 "1 4 0\n1 1 2 8.9e31 2\n");
  EXPECT_NE(t.find("m.ele:2: node id is not an integer within +-2^53"), std::string::npos) << t;
}

TEST(FuzzFindings, SceneNumberBeyondDoubleRangeIsAnInputError) {
  const std::string m = error_of("scene", R"({"version": 1, "landmarks": {"glottis": [1e400, 0, 0]}})");
  EXPECT_NE(m.find("not valid JSON"), std::string::npos) << m;
  EXPECT_NE(m.find("1e400"), std::string::npos) << m;
}

TEST(FuzzFindings, SceneKeyRepeatedInOneObjectIsAnInputError) {
  const std::string m = error_of("scene", R"({"version": 1, "landmarks": {"glottis": [0, 0, 0], "glottis": [1, 1, 1]}})");
  EXPECT_NE(m.find("/landmarks/glottis: found the key \"glottis\" a second time"), std::string::npos) << m;
}

TEST(FuzzFindings, OffFaceWithoutCornersNeverReachesAssimpPostProcessing) {
  // The fuzzer's input: a cube whose fifth face says it has 0 corners; assimp's post-processing aborted on it.
  const std::string off = std::string(1, '\1') + "OFF\n8 6 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n"
                          "1 1 1\n4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n0 6 2\n4 1 3 7 5\n";
  const std::string m = error_of("assimp", off);
  EXPECT_FALSE(m.empty());
}
