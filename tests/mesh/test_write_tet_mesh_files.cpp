// write_tet_mesh_files: the volume mesh of `vtrecon reconstruct --volume --formats` (issue 14), read back.
#include <gtest/gtest.h>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/read_tet_mesh.hpp>
#include <vtrecon/mesh/write_tet_mesh_files.hpp>

#include "test_paths.hpp"

using namespace vtrecon;

TEST(WriteTetMeshFiles, OneFilePerFormatReadBack) {
  TetMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.T.resize(1, 4);
  m.T << 0, 1, 2, 3;
  m.subdomains = Eigen::VectorXi::Ones(1);
  m.B.resize(4, 3);
  m.B << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  m.boundary_labels = Eigen::VectorXi::Constant(4, 1);
  const auto dir = test::scratch_dir("write_tet_mesh_files");
  const auto written = write_tet_mesh_files(m, dir, "cavity", {"msh22", "vtu", "mesh", "tetgen"});
  const std::vector<std::string> expected{"cavity.msh", "cavity.msh22.msh", "cavity.vtu", "cavity.mesh", "cavity.node"};
  EXPECT_EQ(written, expected);
  for (const std::string& f : written) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  EXPECT_TRUE(std::filesystem::exists(dir / "cavity.ele"));
  const TetMesh back = read_tet_mesh(dir / "cavity.msh");
  EXPECT_EQ(back.num_tets(), 1);
  EXPECT_EQ(back.num_boundary_faces(), 4);
  EXPECT_THROW(write_tet_mesh_files(m, dir, "x", {"xyz"}), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.msh"));  // refused before anything is written
}
