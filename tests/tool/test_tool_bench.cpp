// `vtrecon bench`: the JSON report is consistent with what was run (ray floor = planes x rays per plane, medians
// of non-negative stages, a certified LoS + tube frame on the default phantom) and bad input exits 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_paths.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct ToolRun {
  int code = -1;
  std::string out;
};

ToolRun run(const std::string& args) {
  const fs::path dir = vtrecon::test::scratch_dir("tool_bench");
  const fs::path out = dir / "bench.stdout";
  // Built with += : GCC 12 gives a false -Wrestrict on a chain of operator+ starting with a literal.
  std::string cmd = "'";
  cmd += vtrecon::test::tool_path().string();
  cmd += "' ";
  cmd += args;
  cmd += " > '";
  cmd += out.string();
  cmd += "' 2> '";
  cmd += (dir / "bench.stderr").string();
  cmd += "'";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  r.out = s.str();
  return r;
}

fs::path default_phantom() { return vtrecon::test::source_dir() / "meshes" / "phantom_default" / "scene.json"; }

}  // namespace

TEST(ToolBench, LosTubeReportIsConsistent) {
  if (!fs::exists(default_phantom())) GTEST_SKIP() << default_phantom() << " not present";
  const ToolRun r = run("bench '" + default_phantom().string() + "' --runs 2 --method LoS --loft tube --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const json j = json::parse(r.out);
  EXPECT_EQ(j.at("method"), "LoS");
  EXPECT_EQ(j.at("loft"), "tube");
  EXPECT_EQ(j.at("runs"), 2);
  EXPECT_EQ(j.at("articulators"), 7);
  EXPECT_TRUE(j.at("certified").get<bool>());
  EXPECT_GT(j.at("surface_faces").get<int>(), 1000);
  const int planes = j.at("planes").get<int>();
  EXPECT_GT(planes, 50);
  const json& rays = j.at("ray_floor");
  EXPECT_EQ(rays.at("rays_per_plane").get<int>(), 1024);
  EXPECT_EQ(rays.at("rays").get<long>(), static_cast<long>(planes) * 1024);
  // In-plane rays from seeds inside a closed tract nearly all hit a wall (the ends and seams let a few escape).
  EXPECT_LE(rays.at("hits").get<long>(), rays.at("rays").get<long>());
  EXPECT_GT(rays.at("hits").get<double>(), 0.95 * rays.at("rays").get<double>());
  EXPECT_TRUE(rays.at("rays_per_s").is_number());  // the throughput is reported (its value is a timing: not tested)
  const json& t = j.at("median_stage_times_s");
  for (const char* k : {"bvh", "grid", "slicing", "boundary", "refine", "loft", "certify", "total", "total_after_bvh"})
    EXPECT_GE(t.at(k).get<double>(), 0.0) << k;
  EXPECT_GT(t.at("bvh").get<double>(), 0.0);
  EXPECT_GE(t.at("total").get<double>(), t.at("total_after_bvh").get<double>());
  EXPECT_NEAR(j.at("stage_over_load_floor").at("bvh").get<double>(),
              t.at("bvh").get<double>() / j.at("load_floor_s").get<double>(), 1e-9);
  // The loaded meshes and the BVH alone take more than a few MiB.
  EXPECT_GT(j.at("peak_rss_mib").get<double>(), 10.0);
}

TEST(ToolBench, BadInputExits2) {
  EXPECT_EQ(run("bench /nonexistent/scene.json --runs 1").code, 2);
  if (!fs::exists(default_phantom())) return;
  EXPECT_EQ(run("bench '" + default_phantom().string() + "' --runs 0").code, 2);
  EXPECT_EQ(run("bench '" + default_phantom().string() + "' --method XY").code, 2);
}
