// `vtrecon reconstruct` end to end on a small phantom: exit codes, the files written, and report.json's fields
// against the phantom's ground truth (issue 14).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_paths.hpp"
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/io.hpp>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

int run_tool(const std::string& args, const fs::path& log) {
  std::string cmd = "'";
  cmd += vtrecon::test::tool_path().string();
  cmd += "' ";
  cmd += args;
  cmd += " > '";
  cmd += log.string();
  cmd += "' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

json read_json(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

// A small phantom (coarse meshes, no side branches), made once by the tool itself.
const fs::path& phantom_dir() {
  static const fs::path dir = [] {
    const fs::path d = vtrecon::test::scratch_dir("tool_reconstruct_phantom");
    const int rc = run_tool("phantom --resolution 0.5 --gap 0.5 --overlap 1.0 --out '" + d.string() + "'", d / "log");
    EXPECT_EQ(rc, 0);
    return d;
  }();
  return dir;
}

}  // namespace

TEST(ToolReconstruct, SmallPhantomEndToEnd) {
  const fs::path out = vtrecon::test::scratch_dir("tool_reconstruct_out");
  // Lower-case method and loft names are accepted (and reported in their canonical spelling).
  ASSERT_EQ(run_tool("reconstruct '" + (phantom_dir() / "scene.json").string() + "' --out '" + out.string() +
                         "' --method gc --loft tube --spacing 2",
                     out / "log"),
            0);
  for (const char* f : {"sections.json", "area_function.csv", "cavity.ply", "cavity.stl", "report.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const auto& e : fs::directory_iterator(out)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  const json r = read_json(out / "report.json");
  EXPECT_EQ(r.at("options").at("method"), "GC");
  EXPECT_EQ(r.at("options").at("loft"), "tube");
  EXPECT_EQ(r.at("units").at("length"), "mm");
  const int planes = r.at("planes").get<int>();
  EXPECT_GT(planes, 70);  // ~170 mm of tract at 2 mm
  EXPECT_LT(planes, 95);
  EXPECT_TRUE(r.at("leaked_planes").empty());
  EXPECT_TRUE(r.at("surface").at("certified").get<bool>());
  // The scene names its ground truth: the tool compares with it unasked.
  const json& vs = r.at("surface_vs_truth");
  EXPECT_LT(vs.at("mean_mm").get<double>(), 0.2);
  EXPECT_LT(std::abs(vs.at("volume_error").get<double>()), 0.03);
  EXPECT_EQ(r.at("sections_vs_truth").at("compared_sections").get<int>(), planes);
  // The files are what the report says: the surface reads back closed, with the reported face count.
  const vtrecon::TriMesh cavity = vtrecon::load_mesh(out / "cavity.ply");
  const vtrecon::MeshCheck c = vtrecon::check_mesh(cavity, {false});
  EXPECT_TRUE(c.closed && c.outward);
  EXPECT_EQ(c.faces, r.at("surface").at("faces").get<int>());
  const json sections = read_json(out / "sections.json");
  EXPECT_EQ(static_cast<int>(sections.at("sections").size()), planes);
  std::ifstream csv(out / "area_function.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("mm"), std::string::npos) << header;  // the unit is in the header
}

TEST(ToolReconstruct, ExitCodes) {
  const fs::path out = vtrecon::test::scratch_dir("tool_reconstruct_bad");
  const std::string scene = "'" + (phantom_dir() / "scene.json").string() + "'";
  EXPECT_EQ(run_tool("reconstruct '" + (out / "missing.json").string() + "' --out '" + (out / "a").string() + "'",
                     out / "log1"),
            2);
  EXPECT_EQ(run_tool("reconstruct " + scene + " --out '" + (out / "b").string() + "' --method XYZ", out / "log2"), 2);
  EXPECT_EQ(run_tool("reconstruct " + scene + " --out '" + (out / "c").string() + "' --spacing -1", out / "log3"), 2);
  std::ofstream(out / "broken.json") << "{ \"articulators\": [ ";
  EXPECT_EQ(run_tool("reconstruct '" + (out / "broken.json").string() + "' --out '" + (out / "d").string() + "'",
                     out / "log4"),
            2);
  EXPECT_FALSE(fs::exists(out / "d" / "report.json"));
}
