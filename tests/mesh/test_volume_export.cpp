// Exports read back by the real readers (gmsh, meshio) and by our MSH reader; `vtrecon quality` on the result.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <numeric>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "test_paths.hpp"
#include "volume_test_shapes.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/read_tet_mesh.hpp>
#include <vtrecon/mesh/tet_quality.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>
#include <vtrecon/mesh/write_tet_mesh.hpp>

namespace vtrecon {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs a shell command, returns its exit status; stdout+stderr go to log.
int run(const std::string& command, const fs::path& log) {
  const std::string c = command + " > '" + log.string() + "' 2>&1";
  return std::system(c.c_str());
}

class VolumeExport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    VolumeMeshOptions o;
    o.facet_size_mm = o.cell_size_mm = 2.0;
    mesh_ = new TetMesh(tetrahedralize(test::labelled_cylinder(5, 20, 64, 10), o).mesh);
    dir_ = new fs::path(test::scratch_dir("volume_export"));
  }
  static void TearDownTestSuite() {
    delete mesh_;
    delete dir_;
  }
  static fs::path write(const std::string& name, std::optional<TetMeshFormat> format = {}) {
    const fs::path p = *dir_ / name;
    WriteTetMeshOptions w;
    w.format = format;
    write_tet_mesh(*mesh_, p, w);
    EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
    return p;
  }
  // gmsh -check: node and element counts as gmsh reports them.
  static void gmsh_counts(const fs::path& file, long& nodes, long& elements) {
    const fs::path log = file.string() + ".gmsh.log";
    ASSERT_EQ(run("gmsh - '" + file.string() + "' -check", log), 0) << slurp(log);
    const std::string text = slurp(log);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m, std::regex(R"((\d+) nodes)"))) << text;
    nodes = std::stol(m[1]);
    ASSERT_TRUE(std::regex_search(text, m, std::regex(R"(Checking mesh coherence \((\d+) elements\))"))) << text;
    elements = std::stol(m[1]);
    EXPECT_EQ(text.find("Error"), std::string::npos) << text;
  }
  // meshio: points, cells per type, cell sets and cell data names.
  static nlohmann::json meshio_read(const fs::path& file) {
    const fs::path script = *dir_ / "read.py", out = file.string() + ".meshio.json", log = file.string() + ".log";
    std::ofstream(script) << "import json, sys, meshio\n"
                             "m = meshio.read(sys.argv[1])\n"
                             "cells = {}\n"
                             "for c in m.cells: cells[c.type] = cells.get(c.type, 0) + len(c.data)\n"
                             "json.dump({'points': len(m.points), 'cells': cells,\n"
                             "           'sets': sorted(m.cell_sets.keys()), 'field': sorted(m.field_data.keys()),\n"
                             "           'data': sorted(m.cell_data.keys())}, open(sys.argv[2], 'w'))\n";
    EXPECT_EQ(run("/usr/bin/python3 '" + script.string() + "' '" + file.string() + "' '" + out.string() + "'", log),
              0)
        << slurp(log);
    return nlohmann::json::parse(slurp(out));
  }
  static TetMesh* mesh_;
  static fs::path* dir_;
};
TetMesh* VolumeExport::mesh_ = nullptr;
fs::path* VolumeExport::dir_ = nullptr;

TEST_F(VolumeExport, Msh41ReadByGmshMeshioAndOurReader) {
  const fs::path p = write("cyl.msh");
  EXPECT_NE(slurp(p).find("$MeshFormat\n4.1 0 8"), std::string::npos);
  long nodes = 0, elements = 0;
  gmsh_counts(p, nodes, elements);
  EXPECT_EQ(nodes, mesh_->num_nodes());
  EXPECT_EQ(elements, mesh_->num_tets() + mesh_->num_boundary_faces());
  // gmsh re-saves the physical groups it read.
  const fs::path resaved = *dir_ / "gmsh_resaved.msh";
  ASSERT_EQ(run("gmsh - '" + p.string() + "' -save -format msh22 -o '" + resaved.string() + "'", *dir_ / "s.log"), 0);
  const std::string r = slurp(resaved);
  for (const char* g : {"2 1 \"inlet\"", "2 2 \"outlet\"", "2 100 \"wall_0\"", "3 1 \"cavity\""})
    EXPECT_NE(r.find(g), std::string::npos) << g;
  const nlohmann::json j = meshio_read(p);
  EXPECT_EQ(j["points"], mesh_->num_nodes());
  EXPECT_EQ(j["cells"]["tetra"], mesh_->num_tets());
  EXPECT_EQ(j["cells"]["triangle"], mesh_->num_boundary_faces());
  for (const char* g : {"inlet", "outlet", "wall_0", "cavity"})
    EXPECT_TRUE(std::find(j["field"].begin(), j["field"].end(), g) != j["field"].end()) << g << " " << j.dump();
  const TetMesh back = read_tet_mesh(p);
  EXPECT_EQ(back.T, mesh_->T);
  // MSH 4.1 groups elements by entity (one per label, ascending), keeping their order within a label.
  std::vector<int> order(mesh_->num_boundary_faces());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return mesh_->boundary_labels[a] < mesh_->boundary_labels[b]; });
  ASSERT_EQ(back.num_boundary_faces(), mesh_->num_boundary_faces());
  for (int f = 0; f < back.num_boundary_faces(); ++f) {
    ASSERT_EQ(back.B.row(f), mesh_->B.row(order[f])) << "boundary triangle " << f;
    ASSERT_EQ(back.boundary_labels[f], mesh_->boundary_labels[order[f]]) << "boundary triangle " << f;
  }
  EXPECT_EQ(back.subdomains, mesh_->subdomains);
  EXPECT_LT((back.V - mesh_->V).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(VolumeExport, Msh22ReadByGmshMeshioAndOurReader) {
  const fs::path p = write("cyl22.msh", TetMeshFormat::msh22);
  EXPECT_NE(slurp(p).find("$MeshFormat\n2.2 0 8"), std::string::npos);
  long nodes = 0, elements = 0;
  gmsh_counts(p, nodes, elements);
  EXPECT_EQ(nodes, mesh_->num_nodes());
  EXPECT_EQ(elements, mesh_->num_tets() + mesh_->num_boundary_faces());
  const nlohmann::json j = meshio_read(p);
  EXPECT_EQ(j["points"], mesh_->num_nodes());
  EXPECT_EQ(j["cells"]["tetra"], mesh_->num_tets());
  EXPECT_EQ(j["cells"]["triangle"], mesh_->num_boundary_faces());
  for (const char* g : {"inlet", "outlet", "wall_0", "cavity"})
    EXPECT_TRUE(std::find(j["field"].begin(), j["field"].end(), g) != j["field"].end()) << g << " " << j.dump();
  const TetMesh back = read_tet_mesh(p);
  EXPECT_EQ(back.T, mesh_->T);
  EXPECT_EQ(back.boundary_labels, mesh_->boundary_labels);
}

TEST_F(VolumeExport, VtuBase64AndAsciiReadByMeshio) {
  for (auto [name, format] : {std::pair{"cyl.vtu", TetMeshFormat::vtu_base64},
                              std::pair{"cyl_ascii.vtu", TetMeshFormat::vtu_ascii}}) {
    const fs::path p = write(name, format);
    const std::string text = slurp(p);
    EXPECT_EQ(text.find("format=\"appended\"") != std::string::npos, format == TetMeshFormat::vtu_base64);
    const nlohmann::json j = meshio_read(p);
    EXPECT_EQ(j["points"], mesh_->num_nodes()) << name;
    EXPECT_EQ(j["cells"]["tetra"], mesh_->num_tets()) << name;
    EXPECT_EQ(j["cells"]["triangle"], mesh_->num_boundary_faces()) << name;
    EXPECT_EQ(j["data"], nlohmann::json::array({"label", "subdomain"})) << name;
  }
  // The boundary labels come back per triangle: check the values through meshio for the base64 file.
  const fs::path script = *dir_ / "labels.py", out = *dir_ / "labels.txt";
  std::ofstream(script) << "import sys, meshio, collections\n"
                           "m = meshio.read(sys.argv[1])\n"
                           "c = collections.Counter()\n"
                           "for block, data in zip(m.cells, m.cell_data['label']):\n"
                           "    if block.type == 'triangle': c.update(int(v) for v in data)\n"
                           "open(sys.argv[2], 'w').write(' '.join(f'{k}:{c[k]}' for k in sorted(c)))\n";
  ASSERT_EQ(run("/usr/bin/python3 '" + script.string() + "' '" + (*dir_ / "cyl.vtu").string() + "' '" +
                    out.string() + "'",
                *dir_ / "labels.log"),
            0);
  std::map<int, int> expected;
  for (int f = 0; f < mesh_->num_boundary_faces(); ++f) ++expected[mesh_->boundary_labels[f]];
  std::string e;
  for (auto [k, n] : expected) e += (e.empty() ? "" : " ") + std::to_string(k) + ":" + std::to_string(n);
  EXPECT_EQ(slurp(out), e);
}

TEST_F(VolumeExport, MeditReadByGmshAndMeshioWithoutDuplicatedFacets) {
  const fs::path p = write("cyl.mesh");
  long nodes = 0, elements = 0;
  gmsh_counts(p, nodes, elements);
  EXPECT_EQ(nodes, mesh_->num_nodes());
  EXPECT_EQ(elements, mesh_->num_tets() + mesh_->num_boundary_faces());
  const nlohmann::json j = meshio_read(p);
  EXPECT_EQ(j["points"], mesh_->num_nodes());
  EXPECT_EQ(j["cells"]["tetra"], mesh_->num_tets());
  EXPECT_EQ(j["cells"]["triangle"], mesh_->num_boundary_faces());
  EXPECT_EQ(j["data"], nlohmann::json::array({"medit:ref"}));
  // Each boundary facet once: as many distinct vertex triples as triangles.
  std::set<std::array<int, 3>> distinct;
  for (int f = 0; f < mesh_->num_boundary_faces(); ++f) {
    std::array<int, 3> t{mesh_->B(f, 0), mesh_->B(f, 1), mesh_->B(f, 2)};
    std::sort(t.begin(), t.end());
    distinct.insert(t);
  }
  EXPECT_EQ(static_cast<int>(distinct.size()), mesh_->num_boundary_faces());
  EXPECT_NE(slurp(p).find("Triangles\n" + std::to_string(mesh_->num_boundary_faces()) + "\n"), std::string::npos);
}

TEST_F(VolumeExport, TetgenReadByMeshioWithBoundaryMarkers) {
  const fs::path p = write("cyl.node");
  ASSERT_TRUE(fs::exists(*dir_ / "cyl.ele"));
  ASSERT_TRUE(fs::exists(*dir_ / "cyl.face"));
  const nlohmann::json j = meshio_read(p);
  EXPECT_EQ(j["points"], mesh_->num_nodes());
  EXPECT_EQ(j["cells"]["tetra"], mesh_->num_tets());
  // meshio reads .node/.ele only; the .face markers are checked here.
  std::ifstream face(*dir_ / "cyl.face");
  int count = 0, markers = 0;
  face >> count >> markers;
  EXPECT_EQ(count, mesh_->num_boundary_faces());
  EXPECT_EQ(markers, 1);
  std::map<int, int> got, expected;
  for (int f = 0; f < count; ++f) {
    int id, a, b, c, marker;
    face >> id >> a >> b >> c >> marker;
    ASSERT_TRUE(face) << "face " << f;
    ++got[marker];
  }
  for (int f = 0; f < mesh_->num_boundary_faces(); ++f) ++expected[mesh_->boundary_labels[f]];
  EXPECT_EQ(got, expected);
}

TEST_F(VolumeExport, SurfaceFormatsWriteTheLabelledBoundary) {
  const fs::path p = write("boundary.stl");
  EXPECT_GT(fs::file_size(p), 84u + 50u * static_cast<unsigned>(mesh_->num_boundary_faces()) - 1);
}

TEST_F(VolumeExport, BadOutputsAreRefused) {
  EXPECT_THROW(write("cyl.xyz"), InputError);
  EXPECT_THROW(write("cyl.vtu", TetMeshFormat::msh41), InputError);
  EXPECT_THROW(write_tet_mesh(*mesh_, *dir_ / "no_such_dir" / "cyl.msh"), RunError);
  EXPECT_FALSE(fs::exists(*dir_ / "no_such_dir"));
  TetMesh broken = *mesh_;
  broken.T(0, 0) = broken.num_nodes();
  EXPECT_THROW(write_tet_mesh(broken, *dir_ / "broken.msh"), InputError);
  EXPECT_FALSE(fs::exists(*dir_ / "broken.msh"));
  EXPECT_EQ(tet_mesh_format_from_name("msh22"), TetMeshFormat::msh22);
  EXPECT_THROW(tet_mesh_format_from_name("abaqus"), InputError);
}

TEST_F(VolumeExport, ReaderRefusesBadFiles) {
  EXPECT_THROW(read_tet_mesh(*dir_ / "missing.msh"), InputError);
  std::ofstream(*dir_ / "binary.msh") << "$MeshFormat\n4.1 1 8\n$EndMeshFormat\n";
  EXPECT_THROW(read_tet_mesh(*dir_ / "binary.msh"), InputError);
  const std::string full = slurp(write("full.msh"));
  std::ofstream(*dir_ / "truncated.msh") << full.substr(0, full.size() / 2);
  try {
    read_tet_mesh(*dir_ / "truncated.msh");
    FAIL() << "a truncated file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated.msh"), std::string::npos) << e.what();
  }
}

TEST_F(VolumeExport, QualityCommandReportsTheMesh) {
  const fs::path p = write("q.msh");
  const fs::path out = *dir_ / "quality.json";
  ASSERT_EQ(run("'" + test::tool_path().string() + "' quality '" + p.string() + "' --json", out), 0) << slurp(out);
  const nlohmann::json j = nlohmann::json::parse(slurp(out));
  const TetQuality q = tet_quality(*mesh_);
  EXPECT_EQ(j["tets"], mesh_->num_tets());
  EXPECT_EQ(j["inverted"], 0);
  EXPECT_NEAR(j["volume_mm3"].get<double>(), q.volume_mm3, 1e-6 * q.volume_mm3);
  EXPECT_NEAR(j["min_dihedral_deg"]["min"].get<double>(), q.min_dihedral_min_deg, 1e-9);
  std::set<std::string> names;
  for (const auto& b : j["boundary"]) names.insert(b["name"].get<std::string>());
  EXPECT_EQ(names, (std::set<std::string>{"inlet", "outlet", "wall_0"}));
  // A bound the mesh cannot meet gives exit status 1; a missing file exit status 2.
  EXPECT_EQ(WEXITSTATUS(run("'" + test::tool_path().string() + "' quality '" + p.string() +
                                "' --require-min-dihedral 60",
                            *dir_ / "strict.log")),
            1);
  EXPECT_EQ(WEXITSTATUS(run("'" + test::tool_path().string() + "' quality '" + (*dir_ / "none.msh").string() + "'",
                            *dir_ / "missing.log")),
            2);
}

}  // namespace
}  // namespace vtrecon
