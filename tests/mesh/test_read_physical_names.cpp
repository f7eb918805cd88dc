// $PhysicalNames: meshes gmsh itself writes (MSH 4.1 and 2.2) map their triangle groups to our labels by name,
// whatever their tag numbers; `vtrecon quality` reports them by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "test_paths.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/read_tet_mesh.hpp>

namespace vtrecon {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

int run(const std::string& command, const fs::path& log) {
  return std::system((command + " > '" + log.string() + "' 2>&1").c_str());
}

// A cylinder r = 2 mm, z in [0, 10] mm meshed by gmsh. Its physical tags (wall 1, outlet 2, inlet 3) collide with
// our label numbers (inlet 1, outlet 2, bridge 3): only the names give the right labels. `name_of_bottom` names the
// z = 0 disk.
fs::path gmsh_cylinder(const fs::path& dir, const std::string& format, const std::string& name_of_bottom = "inlet") {
  const fs::path geo = dir / "cylinder.geo", msh = dir / ("cylinder_" + format + ".msh");
  std::ofstream(geo) << "SetFactory(\"OpenCASCADE\");\nCylinder(1) = {0, 0, 0, 0, 0, 10, 2};\n"
                        "Physical Surface(\"wall\", 1) = {1};\nPhysical Surface(\"outlet\", 2) = {2};\n"
                        "Physical Surface(\"" << name_of_bottom << "\", 3) = {3};\n"
                        "Physical Volume(\"air\", 4) = {1};\nMesh.MeshSizeMax = 1.5;\n";
  const fs::path log = dir / ("gmsh_" + format + ".log");
  EXPECT_EQ(run("gmsh -3 '" + geo.string() + "' -format " + format + " -o '" + msh.string() + "'", log), 0)
      << slurp(log);
  return msh;
}

void expect_labels_by_position(const TetMesh& m) {
  std::map<int, int> count;
  for (int f = 0; f < m.num_boundary_faces(); ++f) {
    const int label = m.boundary_labels[f];
    ++count[label];
    for (int k = 0; k < 3; ++k) {
      const Eigen::RowVector3d p = m.V.row(m.B(f, k));
      if (label == surface_label::inlet) EXPECT_NEAR(p.z(), 0.0, 1e-9) << "face " << f;
      else if (label == surface_label::outlet) EXPECT_NEAR(p.z(), 10.0, 1e-9) << "face " << f;
      else if (label == surface_label::wall(0)) EXPECT_NEAR(std::hypot(p.x(), p.y()), 2.0, 1e-6) << "face " << f;
      else ADD_FAILURE() << "face " << f << " has label " << label;
    }
  }
  EXPECT_GT(count[surface_label::inlet], 5);
  EXPECT_GT(count[surface_label::outlet], 5);
  EXPECT_GT(count[surface_label::wall(0)], count[surface_label::inlet]);
  EXPECT_EQ(count.size(), 3u);
}

TEST(ReadPhysicalNames, GmshMsh41MapsGroupsByName) {
  const fs::path d = test::scratch_dir("physical_names41");
  const TetMesh m = read_tet_mesh(gmsh_cylinder(d, "msh41"));
  EXPECT_GT(m.num_tets(), 50);
  expect_labels_by_position(m);
}

TEST(ReadPhysicalNames, GmshMsh22MapsGroupsByName) {
  const fs::path d = test::scratch_dir("physical_names22");
  const TetMesh m = read_tet_mesh(gmsh_cylinder(d, "msh22"));
  EXPECT_GT(m.num_tets(), 50);
  expect_labels_by_position(m);
}

TEST(ReadPhysicalNames, AnUnknownNameIsUnknownNotItsTagNumber) {
  const fs::path d = test::scratch_dir("physical_names_unknown");
  const TetMesh m = read_tet_mesh(gmsh_cylinder(d, "msh41", "glottis"));
  int unknown = 0, bridge = 0;
  for (int f = 0; f < m.num_boundary_faces(); ++f) {
    unknown += m.boundary_labels[f] == surface_label::unknown;
    bridge += m.boundary_labels[f] == surface_label::bridge;  // tag 3 would have read as bridge
  }
  EXPECT_GT(unknown, 5);
  EXPECT_EQ(bridge, 0);
}

TEST(ReadPhysicalNames, LabelNamesRoundTrip) {
  for (int l : {surface_label::inlet, surface_label::outlet, surface_label::bridge, surface_label::cap,
                surface_label::wall(0), surface_label::wall(7)})
    EXPECT_EQ(surface_label_from_name(surface_label_name(l)), l);
  EXPECT_EQ(surface_label_from_name("wall"), surface_label::wall(0));
  EXPECT_EQ(surface_label_from_name("wall_x"), -1);
  EXPECT_EQ(surface_label_from_name("Inlet"), -1);
}

// stdout (the JSON) and stderr go to separate files: run() would send both to its log (a second "> log" after
// "> quality.json" takes stdout away from quality.json, which then stays empty).
TEST(ReadPhysicalNames, QualityReportsTheGmshWallByName) {
  const fs::path d = test::scratch_dir("physical_names_quality");
  const fs::path msh = gmsh_cylinder(d, "msh41"), out = d / "quality.json", log = d / "quality.log";
  ASSERT_EQ(std::system(("'" + test::tool_path().string() + "' quality --json '" + msh.string() + "' > '" +
                         out.string() + "' 2> '" + log.string() + "'")
                            .c_str()),
            0)
      << slurp(log);
  const nlohmann::json q = nlohmann::json::parse(slurp(out));
  const std::string text = q.dump();
  EXPECT_NE(text.find("wall_0"), std::string::npos) << text;
  EXPECT_NE(text.find("inlet"), std::string::npos) << text;
  EXPECT_EQ(text.find("bridge"), std::string::npos) << text;
}

TEST(ReadPhysicalNames, UnquotedNameIsAnInputError) {
  const fs::path d = test::scratch_dir("physical_names_bad");
  std::ofstream(d / "bad.msh") << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 1 wall\n$EndPhysicalNames\n";
  try {
    read_tet_mesh(d / "bad.msh");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not quoted"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vtrecon
