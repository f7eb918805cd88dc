// load_plane_draws (issue 14: `vtrecon render --planes FILE`, out of the tool): the three file layouts, sizes and
// frames, and InputErrors that name the file and the field.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vtrecon/error.hpp>
#include <vtrecon/viewer_offscreen/load_plane_draws.hpp>

#include "test_paths.hpp"

using namespace vtrecon;

namespace {

std::filesystem::path write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
  return file;
}

// The InputError message load_plane_draws throws on `text` (empty when it does not throw).
std::string error_of(const std::filesystem::path& file, const std::string& text, const PlaneFileOptions& o = {}) {
  write_text(file, text);
  try {
    load_plane_draws(file, o, "--planes");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LoadPlaneDraws, ThreeLayoutsSizesAndFrames) {
  const auto dir = test::scratch_dir("load_plane_draws");
  const auto planes = write_text(dir / "planes.json", R"({"planes": [
      {"origin": [1, 2, 3], "normal": [0, 0, 2], "half_u_mm": 7, "half_v_mm": 3},
      {"origin": [0, 0, 0], "normal": [1, 0, 0]},
      {"origin_mm": [0, 0, 5], "normal": [0, 0, 1], "u": [0, 1, 0], "semi_u_mm": 4, "semi_v_mm": 2}]})");
  PlaneFileOptions o;
  o.default_half_mm = 11;
  const auto d = load_plane_draws(planes, o);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].plane.origin, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(d[0].plane.normal, Eigen::Vector3d::UnitZ());  // normalised
  EXPECT_EQ(d[0].plane.u, Eigen::Vector3d::UnitX());       // default: the axis least aligned with the normal
  EXPECT_EQ(d[0].half_u, 7.0);
  EXPECT_EQ(d[0].half_v, 3.0);
  EXPECT_EQ(d[1].plane.u, Eigen::Vector3d::UnitY());  // normal along x: u from y
  EXPECT_EQ(d[1].half_u, 11.0);                       // no size given: the default
  EXPECT_EQ(d[1].half_v, 11.0);
  EXPECT_EQ(d[2].plane.origin, Eigen::Vector3d(0, 0, 5));
  EXPECT_EQ(d[2].plane.u, Eigen::Vector3d::UnitY());  // the file's hint
  EXPECT_EQ(d[2].half_u, 5.0);                        // semi-axes drawn 1.25 times as large
  EXPECT_EQ(d[2].half_v, 2.5);

  // A bare array, every second plane.
  o.step = 2;
  const auto bare = write_text(dir / "bare.json", R"([{"origin": [0,0,0], "normal": [0,0,1]},
      {"origin": [0,0,1], "normal": [0,0,1]}, {"origin": [0,0,2], "normal": [0,0,1]}])");
  const auto every_second = load_plane_draws(bare, o);
  ASSERT_EQ(every_second.size(), 2u);
  EXPECT_EQ(every_second[1].plane.origin.z(), 2.0);
}

TEST(LoadPlaneDraws, PhantomGroundTruthStations) {
  const auto gt = test::source_dir() / "meshes" / "phantom_default" / "ground_truth.json";
  ASSERT_TRUE(std::filesystem::exists(gt)) << gt;
  PlaneFileOptions o;
  o.step = 10;
  const auto d = load_plane_draws(gt, o);
  ASSERT_GT(d.size(), 5u);
  // The first station: origin (0, 0, 0.5) mm, normal +z, semi-axes 4.146 x 3.455 mm (ground_truth.json).
  EXPECT_EQ(d[0].plane.origin, Eigen::Vector3d(0, 0, 0.5));
  EXPECT_EQ(d[0].plane.normal, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(d[0].half_u, 1.25 * 4.145929793656026, 1e-12);
  EXPECT_NEAR(d[0].half_v, 1.25 * 3.454941494713355, 1e-12);
}

TEST(LoadPlaneDraws, ErrorsNameTheFileAndTheField) {
  const auto dir = test::scratch_dir("load_plane_draws_errors");
  const auto f = dir / "p.json";
  const std::string file = f.string();
  auto expect_error = [&](const std::string& text, const std::string& expected, const PlaneFileOptions& o = {}) {
    const std::string e = error_of(f, text, o);
    EXPECT_NE(e.find("--planes " + file), std::string::npos) << e;
    EXPECT_NE(e.find(expected), std::string::npos) << e;
  };
  expect_error("{not json", "not valid JSON");
  expect_error(R"({"other": 1})", "expected an array of planes");
  expect_error(R"({"planes": [3]})", "/planes/0: expected an object");
  expect_error(R"({"planes": [{"normal": [0,0,1]}]})", "/planes/0: expected fields \"origin\"");
  expect_error(R"({"planes": [{"origin": [0,0], "normal": [0,0,1]}]})", "/planes/0/origin: expected an array of 3");
  expect_error(R"([{"origin": [0,0,0], "normal": [0,0,1]}, {"origin": [0,0,0], "normal": [0,0,0]}])",
               "/1/normal: zero vector");
  expect_error(R"({"planes": [{"origin": [0,0,0], "normal": [0,0,1], "u": "x"}]})", "/planes/0/u: expected an array");
  expect_error(R"({"planes": [{"origin": [0,0,0], "normal": [0,0,1], "half_u_mm": -1}]})",
               "/planes/0/half_u_mm: expected a number > 0");
  PlaneFileOptions bad_step;
  bad_step.step = 0;
  expect_error(R"([])", "plane step 0; expected >= 1", bad_step);
  EXPECT_THROW(load_plane_draws(dir / "missing.json"), InputError);
}
