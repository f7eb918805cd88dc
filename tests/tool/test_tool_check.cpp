// Runs the built vtrecon binary: exit codes, stderr messages, JSON reports and that bad input leaves no file.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <sstream>

#include "test_paths.hpp"
#include <vtrecon/mesh/io.hpp>

using nlohmann::json;
using vtrecon::test::scratch_dir;
using vtrecon::test::tool_path;
namespace fs = std::filesystem;

namespace {

struct ToolRun {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ToolRun run(const fs::path& dir, const std::string& args) {
  const std::string cmd = "cd '" + dir.string() + "' && '" + tool_path().string() + "' " + args +
                          " > tool.stdout 2> tool.stderr";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "tool.stdout");
  r.err = slurp(dir / "tool.stderr");
  fs::remove(dir / "tool.stdout");
  fs::remove(dir / "tool.stderr");
  return r;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n + (!s.empty() && s.back() != '\n');
}

vtrecon::TriMesh cube() {
  vtrecon::TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1), ((i >> 1) & 1), ((i >> 2) & 1);
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return m;
}

void write(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

const char* kScene = R"({
  "articulators": [
    {"name": "a", "role": "tongue", "file": "cube.obj"},
    {"name": "b", "role": "velum", "file": "open.obj"}
  ],
  "landmarks": {"glottis": [0, 0, 0], "lips": [0, 0, 10]}
})";

fs::path setup(const std::string& name) {
  const fs::path d = scratch_dir(name);
  vtrecon::save_mesh(cube(), d / "cube.obj");
  vtrecon::TriMesh open = cube();
  open.F = cube().F.bottomRows(10).eval();
  vtrecon::save_mesh(open, d / "open.obj");
  write(d / "scene.json", kScene);
  return d;
}

}  // namespace

TEST(ToolCheck, ClosedMeshJsonReport) {
  const fs::path d = setup("tool_json");
  const ToolRun r = run(d, "check cube.obj --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["meshes"].size(), 1u);
  EXPECT_EQ(j["meshes"][0]["check"]["vertices"], 8);
  EXPECT_EQ(j["meshes"][0]["check"]["certified"], true);
  EXPECT_NEAR(j["meshes"][0]["check"]["volume_mm3"].get<double>(), 1.0, 1e-12);
}

TEST(ToolCheck, TableAndOpenMeshes) {
  const fs::path d = setup("tool_table");
  ToolRun r = run(d, "check cube.obj open.obj");
  ASSERT_EQ(r.code, 0) << r.err;  // open meshes are reported, not failed
  EXPECT_NE(r.out.find("cube: certified"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("open: open (4 boundary edges in 1 loops)"), std::string::npos) << r.out;
  r = run(d, "check cube.obj open.obj --require-closed");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("1 of 2 meshes failed"), std::string::npos) << r.err;
  EXPECT_EQ(run(d, "check cube.obj --require-certified").code, 0);
}

TEST(ToolCheck, SceneReportsEveryArticulatorAndWritesReport) {
  const fs::path d = setup("tool_scene");
  const ToolRun r = run(d, "check scene.json --json -o report.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(slurp(d / "report.json"));
  ASSERT_EQ(j["meshes"].size(), 2u);
  EXPECT_EQ(j["meshes"][0]["role"], "tongue");
  EXPECT_EQ(j["meshes"][1]["name"], "b");
  EXPECT_EQ(j["meshes"][1]["check"]["closed"], false);
  EXPECT_FALSE(fs::exists(d / "report.json.tmp"));
}

TEST(ToolCheck, HelpAndVersion) {
  const fs::path d = scratch_dir("tool_help");
  ToolRun r = run(d, "check --help");
  EXPECT_EQ(r.code, 0);
  for (const char* opt : {"--json", "--require-closed", "--require-certified", "--weld-tolerance", "--units",
                          "--no-self-intersections", "--output"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  r = run(d, "--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("vtrecon ", 0), 0u) << r.out;
  EXPECT_EQ(run(d, "check").code, 2);              // missing FILE argument
  EXPECT_EQ(run(d, "check x.obj --units inch").code, 2);
}

// Every bad input: exit 2, one line on stderr naming the problem, and no report left behind.
TEST(ToolCheck, BadInputExit2OneLineNoOutput) {
  const fs::path d = setup("tool_bad");
  write(d / "empty.obj", "");
  write(d / "garbage.stl", "not a mesh\n");
  write(d / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  write(d / "inf.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n");
  auto scene = [&](const std::string& name, const std::string& text) { write(d / name, text); };
  scene("types.json", R"({"articulators": [{"name": "a", "role": "tongue", "file": 7}],
                           "landmarks": {"glottis": [0,0,0], "lips": [0,0,1]}})");
  scene("role.json", R"({"articulators": [{"name": "a", "role": "nose", "file": "cube.obj"}],
                          "landmarks": {"glottis": [0,0,0], "lips": [0,0,1]}})");
  scene("dup.json", R"({"articulators": [{"name": "a", "role": "tongue", "file": "cube.obj"},
                                         {"name": "a", "role": "velum", "file": "cube.obj"}],
                         "landmarks": {"glottis": [0,0,0], "lips": [0,0,1]}})");
  scene("meshgone.json", R"({"articulators": [{"name": "a", "role": "tongue", "file": "gone.obj"}],
                              "landmarks": {"glottis": [0,0,0], "lips": [0,0,1]}})");
  scene("syntax.json", "{\"articulators\": [");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"missing.obj", "missing.obj: no such file"},
      {"empty.obj", "empty.obj: empty file"},
      {"garbage.stl", "garbage.stl: cannot read mesh"},
      {"nan.obj", "nan.obj: vertex 1 has a NaN or infinite coordinate"},
      {"inf.obj", "inf.obj: vertex 1 has a NaN or infinite coordinate"},
      {"types.json", "types.json: /articulators/0/file: found number 7, expected a string"},
      {"role.json", "role.json: /articulators/0/role: found \"nose\", expected one of tongue"},
      {"dup.json", "dup.json: /articulators/1/name: found \"a\" (already used at /articulators/0/name)"},
      {"meshgone.json", "gone.obj: no such file"},
      {"syntax.json", "syntax.json: not valid JSON at line 1"},
      {"missing.node", "missing.node: no such file"},
  };
  for (const auto& [file, needle] : cases) {
    const ToolRun r = run(d, "check cube.obj " + file + " --json -o report.json");
    EXPECT_EQ(r.code, 2) << file << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << file << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << file << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << file << ": " << r.out;
    EXPECT_FALSE(fs::exists(d / "report.json")) << file;
    EXPECT_FALSE(fs::exists(d / "report.json.tmp")) << file;
  }
}

TEST(ToolCheck, BadinSceneReportsOpenPharynxAndMaxilla) {
  VTRECON_REQUIRE_SHARED();
  const fs::path d = scratch_dir("tool_badin");
  const fs::path scene = vtrecon::test::source_dir() / "meshes" / "artisynth_badin" / "scene.json";
  const ToolRun r = run(d, "check '" + scene.string() + "' --json --no-self-intersections");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["meshes"].size(), 8u);
  std::map<std::string, bool> closed;
  for (const auto& m : j["meshes"]) closed[m["name"]] = m["check"]["closed"];
  EXPECT_FALSE(closed.at("pharynx"));
  EXPECT_FALSE(closed.at("maxilla"));
  EXPECT_TRUE(closed.at("tongue"));
  EXPECT_TRUE(closed.at("velum"));
  EXPECT_TRUE(closed.at("mandible"));
}
