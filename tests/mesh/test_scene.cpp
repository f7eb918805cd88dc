#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "mesh_test_shapes.hpp"
#include "test_paths.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/scene_io.hpp>

using namespace vtrecon;
using nlohmann::json;
using vtrecon::test::cube;
using vtrecon::test::scratch_dir;
using vtrecon::test::write_text;
namespace fs = std::filesystem;

namespace {

json minimal_scene() {
  return json::parse(R"({
    "version": 1,
    "articulators": [
      {"name": "tongue", "role": "tongue", "file": "meshes/c.obj", "units": "cm",
       "transform": [[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, -2], [0, 0, 0, 1]]},
      {"name": "jaw", "role": "mandible", "file": "meshes/c.obj"}
    ],
    "landmarks": {"glottis": [0, 0, 0], "lips": [1, 2, 3], "midline": [[0, 0, 0], [1, 1, 1], [1, 2, 3]]},
    "reconstruction": {"method": "gc", "r_min_mm": 0.5}
  })");
}

fs::path setup(const std::string& name, const json& scene) {
  const fs::path d = scratch_dir(name);
  fs::create_directories(d / "meshes");
  save_mesh(cube(1.0), d / "meshes" / "c.obj");
  write_text(d / "scene.json", scene.dump(2));
  return d / "scene.json";
}

std::string load_error(const fs::path& scene) {
  try {
    load_scene(scene);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Scene, LoadsMeshesWithUnitsTransformsAndLandmarks) {
  const Scene s = load_scene(setup("scene_ok", minimal_scene()));
  ASSERT_EQ(s.articulators.size(), 2u);
  const Articulator& t = s.articulators[0];
  EXPECT_EQ(t.name, "tongue");
  EXPECT_EQ(t.role, Role::tongue);
  EXPECT_EQ(t.units, Units::cm);
  EXPECT_EQ(t.mesh.num_vertices(), 8);
  EXPECT_DOUBLE_EQ(t.mesh.V.col(0).maxCoeff(), 15.0);  // 1 cm -> 10 mm, then +5 mm
  EXPECT_DOUBLE_EQ(t.mesh.V.col(2).minCoeff(), -2.0);
  EXPECT_EQ(s.articulators[1].role, Role::mandible);
  EXPECT_DOUBLE_EQ(s.articulators[1].mesh.V.maxCoeff(), 1.0);
  EXPECT_EQ(s.landmarks.lips, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.landmarks.midline.size(), 3u);
  EXPECT_EQ(s.reconstruction["method"], "gc");
}

TEST(Scene, LandmarkUnitsConvertToMillimetres) {
  json j = minimal_scene();
  j["landmarks"]["units"] = "cm";
  const Scene s = read_scene_description(setup("scene_lm_units", j));
  EXPECT_EQ(s.landmarks.lips, Eigen::Vector3d(10, 20, 30));
  EXPECT_EQ(s.articulators[0].mesh.num_faces(), 0);  // description only: no mesh loaded
}

TEST(Scene, SaveWritesRelativePathsAndRoundTrips) {
  const fs::path in = setup("scene_save", minimal_scene());
  const Scene s = load_scene(in);
  const fs::path out_dir = in.parent_path() / "out";
  fs::create_directories(out_dir);
  save_scene(s, out_dir / "copy.json");
  const json j = json::parse(std::ifstream(out_dir / "copy.json"));
  EXPECT_EQ(j["articulators"][0]["file"], "../meshes/c.obj");
  EXPECT_EQ(j["articulators"][0]["units"], "cm");
  EXPECT_FALSE(j["articulators"][1].contains("transform"));
  const Scene r = load_scene(out_dir / "copy.json");
  ASSERT_EQ(r.articulators.size(), 2u);
  EXPECT_EQ(r.articulators[0].mesh.V, s.articulators[0].mesh.V);
  EXPECT_EQ(r.articulators[0].transform, s.articulators[0].transform);
  EXPECT_EQ(r.landmarks.midline.size(), 3u);
  EXPECT_EQ(r.reconstruction, s.reconstruction);
  EXPECT_FALSE(fs::exists(out_dir / "copy.json.tmp"));
}

TEST(SceneErrors, NameFilePathFoundAndExpected) {
  struct Case {
    std::string name;
    std::function<void(json&)> edit;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {"role_type", [](json& j) { j["articulators"][1]["role"] = 5; },
       "/articulators/1/role: found number 5, expected a string"},
      {"unknown_role", [](json& j) { j["articulators"][0]["role"] = "tounge"; },
       "/articulators/0/role: found \"tounge\", expected one of tongue, mandible"},
      {"duplicate", [](json& j) { j["articulators"][1]["name"] = "tongue"; },
       "/articulators/1/name: found \"tongue\" (already used at /articulators/0/name), expected a unique"},
      {"units", [](json& j) { j["articulators"][0]["units"] = "inch"; },
       "/articulators/0/units: found \"inch\", expected one of mm, cm, m"},
      {"transform_shape", [](json& j) { j["articulators"][0]["transform"] = json::array({1, 2, 3}); },
       "/articulators/0/transform: found array [1,2,3], expected a 4x4 array"},
      {"transform_scaled", [](json& j) { j["articulators"][0]["transform"][0][0] = 2; },
       "/articulators/0/transform: found a rotation part"},
      {"missing_file_key", [](json& j) { j["articulators"][0].erase("file"); }, "/articulators/0/file: found nothing"},
      {"mesh_missing", [](json& j) { j["articulators"][1]["file"] = "meshes/none.obj"; },
       "/articulators/1/file (articulator \"jaw\"): "},
      {"unknown_key", [](json& j) { j["articulators"][0]["colour"] = "red"; },
       "/articulators/0/colour: found unknown key \"colour\""},
      {"not_array", [](json& j) { j["articulators"] = json::object(); },
       "/articulators: found object {}, expected a non-empty array"},
      {"lips_type", [](json& j) { j["landmarks"]["lips"] = "mouth"; },
       "/landmarks/lips: found string \"mouth\", expected an array of 3 numbers"},
      {"glottis_missing", [](json& j) { j["landmarks"].erase("glottis"); }, "/landmarks/glottis: found nothing"},
      {"midline_point", [](json& j) { j["landmarks"]["midline"][1] = json::array({1, "x", 2}); },
       "/landmarks/midline/1/1: found string \"x\", expected a number"},
      {"version", [](json& j) { j["version"] = 2; }, "/version: found number 2, expected 1"},
      {"reconstruction", [](json& j) { j["reconstruction"] = 3; }, "/reconstruction: found number 3"},
  };
  for (const Case& c : cases) {
    json j = minimal_scene();
    c.edit(j);
    const fs::path p = setup("scene_err_" + c.name, j);
    const std::string e = load_error(p);
    EXPECT_NE(e.find(p.string() + ": "), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.needle), std::string::npos) << c.name << ": " << e;
  }
}

TEST(SceneErrors, MalformedJsonGivesLineAndColumn) {
  const fs::path d = scratch_dir("scene_bad_json");
  write_text(d / "s.json", "{\n  \"articulators\": [\n    {\"name\": \"a\",,}\n  ]\n}\n");
  try {
    load_scene(d / "s.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: not valid JSON at line 3, column"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_scene(d / "missing.json"), InputError);
}

TEST(Scene, BadinScene) {
  VTRECON_REQUIRE_SHARED();
  const Scene s = load_scene(vtrecon::test::source_dir() / "meshes" / "artisynth_badin" / "scene.json");
  // Expected counts from ../shared/meshes/artisynth-badin/inventory.json.
  struct Expect {
    int vertices, faces, boundary_edges, boundary_loops, components;
    bool closed;
    double volume;
  };
  const std::map<std::string, Expect> expected = {
      {"tongue", {370, 736, 0, 0, 1, true, 102290.4}},     {"mandible", {6155, 12306, 0, 0, 1, true, 57954.0}},
      {"maxilla", {7039, 13841, 235, 1, 1, false, -92634.6}}, {"velum", {3787, 7570, 0, 0, 1, true, 16843.8}},
      {"pharynx", {1370, 2630, 106, 2, 2, false, -93328.2}}, {"lips", {4852, 9720, 0, 0, 1, true, 677913.7}},
      {"larynx", {1850, 3704, 0, 0, 1, true, 24995.6}},      {"hyoid", {672, 1338, 6, 2, 1, false, 1113.5}},
  };
  ASSERT_EQ(s.articulators.size(), expected.size());
  CheckOptions fast;
  fast.self_intersections = false;
  for (const Articulator& a : s.articulators) {
    SCOPED_TRACE(a.name);
    ASSERT_TRUE(expected.count(a.name));
    const Expect& e = expected.at(a.name);
    const MeshCheck c = check_mesh(a.mesh, fast);
    EXPECT_EQ(c.vertices, e.vertices);
    EXPECT_EQ(c.faces, e.faces);
    EXPECT_EQ(c.boundary_edges, e.boundary_edges);
    EXPECT_EQ(c.boundary_loops, e.boundary_loops);
    EXPECT_EQ(c.components, e.components);
    EXPECT_EQ(c.closed, e.closed);
    if (c.closed && c.oriented) {  // the signed volume of an open mesh depends on the origin
      EXPECT_NEAR(c.volume, e.volume, 0.1);
    }
  }
  const auto& larynx = s.articulators[6];
  ASSERT_EQ(larynx.name, "larynx");
  const MeshCheck lc = check_mesh(larynx.mesh, fast);
  EXPECT_EQ(lc.non_manifold_edges, 2);
  EXPECT_EQ(lc.inconsistent_edges, 10);
  EXPECT_EQ(s.landmarks.glottis, Eigen::Vector3d(121, 0, 28.5));
}

TEST(Scene, BadinSelfIntersectionsMatchCgalPmp) {
  VTRECON_REQUIRE_SHARED();
  // Reference counts from CGAL::Polygon_mesh_processing::self_intersections on a Surface_mesh of each file.
  const fs::path d = vtrecon::test::shared_dir() / "meshes" / "artisynth-badin";
  EXPECT_EQ(check_mesh(load_mesh(d / "lips.obj")).self_intersections, 15);
  EXPECT_EQ(check_mesh(load_mesh(d / "velum.obj")).self_intersections, 0);
  EXPECT_EQ(check_mesh(load_mesh(d / "maxilla.obj")).self_intersections, 0);
}

TEST(Scene, FemModelEntersAsItsOuterSurface) {
  const fs::path d = scratch_dir("scene_fem");
  write_text(d / "t.node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n");
  write_text(d / "t.ele", "1 4 0\n0 0 1 2 3\n");
  write_text(d / "s.json", R"({"articulators": [{"name": "t", "role": "tongue", "file": "t.node", "units": "cm"}],
                               "landmarks": {"glottis": [0, 0, 0], "lips": [1, 0, 0]}})");
  const Scene s = load_scene(d / "s.json");
  ASSERT_EQ(s.articulators[0].mesh.num_faces(), 4);
  EXPECT_NEAR(check_mesh(s.articulators[0].mesh).volume, 1000.0 / 6.0, 1e-9);
}
