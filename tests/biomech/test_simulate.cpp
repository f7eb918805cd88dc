// The simulate config (errors with file and line) and the per-frame outputs, read back by the scene reader.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include <vtrecon/biomech/simulate_sequence.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/scene_io.hpp>

#include "test_paths.hpp"
#include "tongue_files.hpp"

using namespace vtrecon;
namespace fs = std::filesystem;

namespace {

fs::path write_config(const std::string& name, const std::string& body) {
  const fs::path dir = vtrecon::test::scratch_dir("simcfg_" + name);
  const fs::path f = dir / (name + ".json");
  std::ofstream(f) << body;
  return f;
}

std::string header() {
  const fs::path shared = vtrecon::test::shared_dir();
  return "{\n  \"fem_dir\": \"" + (shared / "meshes/artisynth-fem").string() + "\",\n  \"scene\": \"" +
         (vtrecon::test::source_dir() / "meshes/artisynth_badin/scene.json").string() + "\",\n";
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(SimulationConfig, PresetsAndKeyframeInterpolation) {
  const fs::path f = write_config("ok", header() + "  \"keyframes\": [\n    {\"time_s\": 0, \"preset\": \"rest\"},\n"
                                                   "    {\"time_s\": 1, \"preset\": \"/i/\", \"muscles\": {\"SL\": 0.5}, \"jaw_deg\": 10}\n  ]\n}\n");
  const SimulationConfig c = read_simulation_config(f);
  ASSERT_EQ(c.keyframes.size(), 2u);
  EXPECT_DOUBLE_EQ(c.keyframes[1].muscles.at("GGP"), 1.0);
  EXPECT_DOUBLE_EQ(c.keyframes[1].muscles.at("SL"), 0.5);  // overrides the preset's 0.3
  EXPECT_DOUBLE_EQ(c.keyframes[1].jaw_deg, 10);
  const std::vector<TongueState> s{{{0.0, 0.0}, 0.0}, {{1.0, 0.4}, 10.0}};
  const TongueState mid = interpolate_keyframes({0, 1}, s, 0.25);
  EXPECT_DOUBLE_EQ(mid.activation[0], 0.25);
  EXPECT_DOUBLE_EQ(mid.activation[1], 0.1);
  EXPECT_DOUBLE_EQ(mid.jaw_deg, 2.5);
}

TEST(SimulationConfig, ActivationOutsideRangeNamesFileLineAndPath) {
  const fs::path f = write_config("range", header() + "  \"muscles\": {\n    \"GGP\": 1.5\n  }\n}\n");
  const std::string e = error_of([&] { read_simulation_config(f); });
  EXPECT_NE(e.find("range.json:5: /muscles/GGP: found 1.5, expected an activation in 0..1"), std::string::npos) << e;
}

TEST(SimulationConfig, UnknownMuscleNamesFileLineAndPath) {
  VTRECON_REQUIRE_SHARED();
  const fs::path f = write_config("name", header() + "  \"keyframes\": [{\"time_s\": 0},\n    {\"time_s\": 1,\n"
                                                     "     \"muscles\": {\"GGX\": 0.5}}]\n}\n");
  const SimulationConfig c = read_simulation_config(f);
  const TongueModel m = load_tongue_model(badin_tongue_files());
  const std::string e = error_of([&] { resolve_keyframe(c, c.keyframes[1], m); });
  EXPECT_NE(e.find("name.json:6: /keyframes/1/muscles/GGX: unknown muscle \"GGX\", expected one of"), std::string::npos) << e;
}

// Two frames of a small SL activation with the jaw opening 3 degrees (contact off: this tests the outputs): outputs exist, every frame's scene loads with the real scene reader, and the
// tongue keeps tongue.obj's connectivity.
// (Frame 0 is the rest state: it converges at once, its residual being rounding error; NewtonOptions::roundoff_factor.)
TEST(Simulate, WritesFramesSequenceAndSimulationJson) {
  VTRECON_REQUIRE_SHARED();
  const fs::path f = write_config("run", header() + "  \"muscles\": {\"SL\": 0.2}, \"jaw_deg\": 3,\n"
                                                    "  \"contact\": {\"enabled\": false}\n}\n");
  const fs::path out = f.parent_path() / "out";
  const SimulateSummary s = simulate_sequence(read_simulation_config(f), out);
  EXPECT_EQ(s.frames, 2);
  EXPECT_EQ(s.converged, 2);
  const Scene frame = load_scene(out / "frames/0001/scene.json");
  int tongue_faces = -1;
  for (const Articulator& a : frame.articulators)
    if (a.role == Role::tongue) tongue_faces = a.mesh.num_faces();
  EXPECT_EQ(tongue_faces, load_tongue_model(badin_tongue_files()).surface.num_faces());
  std::ifstream in(out / "simulation.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["frames"].size(), 2u);
  for (const auto& fr : j["frames"])
    std::printf("frame %d: converged %d, %d Newton iterations, %d continuation steps, residual %.3g N (tolerance "
                "%.3g N), volume %+.3f %%\n", fr["index"].get<int>(), fr["converged"].get<bool>(),
                fr["newton_iterations"].get<int>(), fr["continuation_steps"].get<int>(), fr["residual_N"].get<double>(),
                fr["tolerance_N"].get<double>(), fr["volume_change_percent"].get<double>());
  EXPECT_TRUE(j["frames"][0]["converged"].get<bool>());
  EXPECT_EQ(j["frames"][0]["newton_iterations"].get<int>(), 0);  // the rest state is its own solution
  EXPECT_TRUE(j["frames"][1]["converged"].get<bool>());
  EXPECT_GT(j["frames"][1]["muscle_forces_N"]["SL"].get<double>(), 0);
  EXPECT_NEAR(j["frames"][1]["volume_change_percent"].get<double>(), 0, 1);
  EXPECT_TRUE(fs::exists(out / "sequence.json"));
}
