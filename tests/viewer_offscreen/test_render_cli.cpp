// `vtrecon render` end to end: a PNG of the requested size, and clear errors with exit code 2 for bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sys/wait.h>

#include <vtrecon/mesh/io.hpp>
#include <vtrecon/viewer_offscreen/image.hpp>

#include "render_test_shapes.hpp"
#include "test_paths.hpp"

using namespace vtrecon;

namespace {

struct ToolRun {
  int code;
  std::string err;
};

ToolRun run_tool(const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path err = dir / "stderr.txt";
  const std::string cmd = "\"" + test::tool_path().string() + "\" " + args + " > /dev/null 2> \"" + err.string() + "\"";
  const int status = std::system(cmd.c_str());
  std::ifstream f(err);
  std::string text((std::istreambuf_iterator<char>(f)), {});
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

}  // namespace

TEST(RenderCli, WritesPngAndRejectsBadInput) {
  const auto dir = test::scratch_dir("render_cli");
  save_mesh(test::make_box({0, 0, 0}, {10, 10, 10}), dir / "tongue.ply");
  save_mesh(test::make_icosphere({30, 0, 5}, 5, 2), dir / "velum.ply");
  const std::string meshes = "\"" + (dir / "tongue.ply").string() + "\" \"" + (dir / "velum.ply").string() + "\" ";
  const std::string out = (dir / "out.png").string();

  ToolRun r = run_tool("render " + meshes + "--view frontal --size 120x90 --out \"" + out + "\"", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Image img = read_png(out);
  EXPECT_EQ(img.width, 120);
  EXPECT_EQ(img.height, 90);
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));

  r = run_tool("render " + meshes + "--view sideways --out \"" + out + "\"", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown view 'sideways'"), std::string::npos) << r.err;
  r = run_tool("render " + meshes + "--size 0x0 --out \"" + out + "\"", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("out of range"), std::string::npos) << r.err;
  r = run_tool("render " + meshes + "--size 100000x100000 --out \"" + out + "\"", dir);
  EXPECT_EQ(r.code, 2);
  r = run_tool("render " + meshes + "--out /nonexistent_vtrecon_dir/x.png", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  r = run_tool("render " + meshes + "--role velum=wing --out \"" + out + "\"", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--role"), std::string::npos) << r.err;
}
