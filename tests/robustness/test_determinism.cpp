// Byte-identical outputs whatever the thread count: the built vtrecon runs the same job pinned to one core and
// to two (taskset; TBB, Embree and llvmpipe size their thread pools by the affinity mask) and every output file
// must be equal byte for byte -- surfaces, sections, area function, pictures, acoustics, tetrahedra. report.json
// holds every timing (times_s, the per-plane ones included) and is left out. (On a one-core machine both runs use
// one thread and the test is weaker.)
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <thread>

#include "test_paths.hpp"
#include <vtrecon/mesh/io.hpp>

namespace fs = std::filesystem;
using vtrecon::test::scratch_dir;
using vtrecon::test::source_dir;
using vtrecon::test::tool_path;

namespace {

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int run(const std::string& cores, const std::string& args, const fs::path& log) {
  const std::string cmd = "taskset -c " + cores + " '" + tool_path().string() + "' " + args + " > '" +
                          log.string() + "' 2>&1";
  return std::system(cmd.c_str());
}

std::set<std::string> outputs(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "report.json") names.insert(e.path().filename().string());
  return names;
}

void expect_same_files(const fs::path& a, const fs::path& b, const std::set<std::string>& must_have) {
  const std::set<std::string> na = outputs(a), nb = outputs(b);
  EXPECT_EQ(na, nb);
  for (const std::string& m : must_have) EXPECT_TRUE(na.count(m)) << m << " not written";
  for (const std::string& n : na) {
    if (!nb.count(n)) continue;
    const std::string x = bytes(a / n), y = bytes(b / n);
    EXPECT_FALSE(x.empty()) << n;
    EXPECT_TRUE(x == y) << n << " differs between one and two threads (" << x.size() << " vs " << y.size()
                        << " bytes)";
  }
}

bool two_cores() { return std::thread::hardware_concurrency() >= 2; }

}  // namespace

// Surfaces, sections, area function, every picture and the acoustics of the default phantom.
// (formants.json once named its input by the staging directory, sections.json held per-plane times: both fixed.)
TEST(Determinism, ReconstructionPicturesAndAcousticsOnOneAndTwoThreads) {
  const fs::path dir = scratch_dir("determinism_frame");
  const std::string scene = (source_dir() / "meshes" / "phantom_default" / "scene.json").string();
  for (const char* n : {"one", "two"}) {
    const std::string cores = std::string(n) == "one" || !two_cores() ? "0" : "0,1";
    const std::string args = "reconstruct '" + scene + "' --render --acoustics --out '" + (dir / n).string() + "'";
    ASSERT_EQ(run(cores, args, dir / (std::string(n) + ".log")), 0) << bytes(dir / (std::string(n) + ".log"));
  }
  expect_same_files(dir / "one", dir / "two",
                    {"cavity.ply", "cavity.stl", "sections.json", "area_function.csv", "lateral.png",
                     "cavity_oblique.png", "sections.png", "formants.json", "transfer_function.csv", "vowel.wav"});
  fs::remove_all(dir);
}

// Tetrahedra (Mesh_3 with perturbation and exudation) in every export format.
TEST(Determinism, VolumeMeshOnOneAndTwoThreads) {
  const fs::path dir = scratch_dir("determinism_volume");
  vtrecon::TriMesh m;
  // A closed labelled surface small enough for the suite: a 12 x 12 x 30 mm box.
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << 12.0 * (i & 1), 12.0 * ((i >> 1) & 1), 30.0 * ((i >> 2) & 1);
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  vtrecon::save_mesh(m, dir / "box.ply");
  for (const char* n : {"one", "two"}) {
    const std::string cores = std::string(n) == "one" || !two_cores() ? "0" : "0,1";
    fs::create_directories(dir / n);
    std::string args = "volume '" + (dir / "box.ply").string() + "' --feature-angle 30 --cell-size 2";
    for (const char* f : {"t.msh", "t.vtu", "t.mesh", "t.node"}) args += " -o '" + (dir / n / f).string() + "'";
    ASSERT_EQ(run(cores, args, dir / (std::string(n) + ".log")), 0) << bytes(dir / (std::string(n) + ".log"));
  }
  expect_same_files(dir / "one", dir / "two", {"t.msh", "t.vtu", "t.mesh", "t.node", "t.ele", "t.face"});
  fs::remove_all(dir);
}
