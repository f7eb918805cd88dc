// Sequence files: round trip, validation messages, base scene + per-frame meshes/transforms, and the JSON Schema
// (docs/sequence.schema.json) accepting what save_sequence writes (checked by python3-jsonschema when present).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "test_paths.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/scene_io.hpp>
#include <vtrecon/mesh/sequence_io.hpp>

namespace vtrecon {
namespace {

namespace fs = std::filesystem;

TriMesh tetrahedron(double shift) {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << shift, 0, 0, 1 + shift, 0, 0, shift, 1, 0, shift, 0, 1;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

fs::path make_base(const fs::path& dir) {
  save_mesh(tetrahedron(0), dir / "a.ply");
  save_mesh(tetrahedron(5), dir / "b.ply");
  save_mesh(tetrahedron(10), dir / "b2.ply");
  write_text(dir / "base.json", R"({"articulators": [
      {"name": "tongue", "role": "tongue", "file": "a.ply"},
      {"name": "palate", "role": "hard_palate", "file": "b.ply"}],
    "landmarks": {"glottis": [0, 0, 0], "lips": [0, 50, 0]}, "reconstruction": {"spacing": 2.0}})");
  return dir / "base.json";
}

TEST(SequenceIo, BaseSceneWithMeshesAndTransforms) {
  const fs::path dir = test::scratch_dir("seq_io_base");
  make_base(dir);
  write_text(dir / "seq.json", R"({"base_scene": "base.json", "reconstruction": {"loft": "tube", "planes": 40},
    "frames": [{"time_s": 0.0},
               {"time_s": 0.01, "meshes": {"palate": "b2.ply"},
                "transforms": {"tongue": [[1,0,0,3],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}}]})");
  const SequenceDescription s = read_sequence(dir / "seq.json");
  ASSERT_EQ(s.frames.size(), 2u);
  const Scene f0 = load_sequence_frame(s, 0), f1 = load_sequence_frame(s, 1);
  EXPECT_DOUBLE_EQ(f0.articulators[1].mesh.V(0, 0), 5.0);
  EXPECT_DOUBLE_EQ(f1.articulators[1].mesh.V(0, 0), 10.0);  // replaced mesh
  EXPECT_DOUBLE_EQ(f1.articulators[0].mesh.V(0, 0), 3.0);   // transformed
  EXPECT_EQ(f1.reconstruction["planes"], 40);               // merged
  EXPECT_EQ(f1.reconstruction["spacing"], 2.0);             // kept from the scene
  EXPECT_THROW(load_sequence_frame(s, 2), InputError);
}

TEST(SequenceIo, RoundTripAndSchema) {
  const fs::path dir = test::scratch_dir("seq_io_round");
  const fs::path base = make_base(dir);
  SequenceDescription s;
  s.name = "test";
  s.reconstruction = {{"loft", "tube"}};
  s.frames.push_back({0.0, base, {}, {}});
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(1, 3) = 2.5;
  s.base_scene = base;
  s.frames.push_back({0.02, {}, {{"palate", dir / "b2.ply"}}, {{"tongue", T}}});
  save_sequence(s, dir / "out.json");
  const SequenceDescription r = read_sequence(dir / "out.json");
  ASSERT_EQ(r.frames.size(), 2u);
  EXPECT_EQ(fs::weakly_canonical(r.frames[0].scene), fs::weakly_canonical(base));
  EXPECT_DOUBLE_EQ(r.frames[1].time_s, 0.02);
  EXPECT_EQ(r.frames[1].transforms.at("tongue"), T);
  EXPECT_EQ(r.reconstruction, s.reconstruction);
  if (std::system("python3 -c 'import jsonschema' 2>/dev/null") != 0) GTEST_SKIP() << "python3-jsonschema absent";
  const std::string cmd = "python3 -c \"import json,jsonschema,sys; jsonschema.validate(json.load(open(sys.argv[1])), "
                          "json.load(open(sys.argv[2])))\" " + (dir / "out.json").string() + " " +
                          (test::source_dir() / "docs/sequence.schema.json").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  write_text(dir / "bad.json", R"({"frames": [{"time_s": 0, "scene": "base.json", "meshes": {}}]})");
  const std::string bad = "python3 -c \"import json,jsonschema,sys; jsonschema.validate(json.load(open(sys.argv[1])), "
                          "json.load(open(sys.argv[2])))\" " + (dir / "bad.json").string() + " " +
                          (test::source_dir() / "docs/sequence.schema.json").string() + " 2>/dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);  // the schema also rejects scene + meshes
}

std::string error_of(const fs::path& file) {
  try {
    read_sequence(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SequenceIo, ValidationNamesThePath) {
  const fs::path dir = test::scratch_dir("seq_io_bad");
  write_text(dir / "a.json", R"({"frames": [{"time_s": 0, "scene": "x.json"}, {"time_s": 0, "scene": "x.json"}]})");
  EXPECT_NE(error_of(dir / "a.json").find("/frames/1/time_s"), std::string::npos);
  write_text(dir / "b.json", R"({"frames": [{"time_s": 0}]})");
  EXPECT_NE(error_of(dir / "b.json").find("base_scene"), std::string::npos);
  write_text(dir / "c.json", R"({"frame": []})");
  EXPECT_NE(error_of(dir / "c.json").find("/frame"), std::string::npos);
  write_text(dir / "d.json", R"({"base_scene": "base.json", "frames": [{"time_s": 0, "transforms": {"t": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}}]})");
  EXPECT_NE(error_of(dir / "d.json").find("/frames/0/transforms/t"), std::string::npos);
  EXPECT_NE(error_of(dir / "missing.json").find("no such file"), std::string::npos);
  make_base(dir);
  write_text(dir / "e.json", R"({"base_scene": "base.json", "frames": [{"time_s": 0, "meshes": {"velum": "a.ply"}}]})");
  const SequenceDescription e = read_sequence(dir / "e.json");
  try {
    load_sequence_frame(e, 0);
    FAIL() << "expected an InputError";
  } catch (const InputError& ex) {
    EXPECT_NE(std::string(ex.what()).find("velum"), std::string::npos) << ex.what();
  }
}

}  // namespace
}  // namespace vtrecon
