#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>

#include "mesh_test_shapes.hpp"
#include "test_paths.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/weld.hpp>

using namespace vtrecon;
using vtrecon::test::cube;
using vtrecon::test::scratch_dir;
using vtrecon::test::write_text;
namespace fs = std::filesystem;

namespace {

// A triangle soup: every face has its own three vertices (what STL is).
TriMesh soup(const TriMesh& m) {
  TriMesh s;
  s.V.resize(m.F.rows() * 3, 3);
  s.F.resize(m.F.rows(), 3);
  for (int f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      s.V.row(3 * f + k) = m.V.row(m.F(f, k));
      s.F(f, k) = 3 * f + k;
    }
  return s;
}

bool no_tmp_left(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".tmp") return false;
  return true;
}

}  // namespace

TEST(MeshIO, ObjRoundTripIsExact) {
  const fs::path d = scratch_dir("io_obj");
  TriMesh m = cube(2.0);
  m.V(3, 0) = 1.0 / 3.0;  // not representable in short decimal: tests the lossless writer
  save_mesh(m, d / "c.obj");
  TriMesh r = load_mesh(d / "c.obj");
  ASSERT_EQ(r.num_vertices(), 8);
  ASSERT_EQ(r.num_faces(), 12);
  EXPECT_EQ(r.V, m.V);
  EXPECT_EQ(r.F, m.F);
  EXPECT_EQ(r.name, "c");
  EXPECT_TRUE(no_tmp_left(d));
}

TEST(MeshIO, StlSoupWeldsCubeTo8Vertices) {
  const fs::path d = scratch_dir("io_stl");
  save_mesh(cube(2.0), d / "c.stl");
  EXPECT_EQ(fs::file_size(d / "c.stl"), 84u + 12u * 50u);  // binary STL: header, count, 50 bytes per face
  TriMesh r = load_mesh(d / "c.stl");
  EXPECT_EQ(r.num_vertices(), 8);
  EXPECT_EQ(r.num_faces(), 12);
  EXPECT_DOUBLE_EQ(r.V.maxCoeff(), 2.0);
  // Winding survives: each face's normal still points away from the cube centre.
  for (int f = 0; f < r.num_faces(); ++f) {
    const Eigen::Vector3d a = r.V.row(r.F(f, 0)), b = r.V.row(r.F(f, 1)), c = r.V.row(r.F(f, 2));
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3 - Eigen::Vector3d(1, 1, 1)), 0) << "face " << f;
  }
}

TEST(MeshIO, PlyRoundTripKeepsLabels) {
  const fs::path d = scratch_dir("io_ply");
  TriMesh m = cube(3.0);
  m.labels.resize(12);
  for (int f = 0; f < 12; ++f) m.labels(f) = f < 2 ? 1 : f < 4 ? 2 : 100 + f;
  save_mesh(m, d / "c.ply");
  TriMesh r = load_mesh(d / "c.ply");
  ASSERT_TRUE(r.has_labels());
  EXPECT_EQ(r.labels, m.labels);
  EXPECT_EQ(r.V, m.V);
  EXPECT_EQ(r.F, m.F);
}

TEST(MeshIO, AsciiPlyQuadsAreFannedAndKeepTheirLabel) {
  const fs::path d = scratch_dir("io_ply_ascii");
  write_text(d / "q.ply",
             "ply\nformat ascii 1.0\ncomment a unit square and a triangle\nelement vertex 5\nproperty float x\n"
             "property float y\nproperty float z\nproperty uchar red\nelement face 2\n"
             "property list uchar int vertex_indices\nproperty int label\nend_header\n"
             "0 0 0 255\n1 0 0 255\n1 1 0 255\n0 1 0 255\n0 0 1 0\n4 0 1 2 3 7\n3 0 4 1 9\n");
  TriMesh r = load_mesh(d / "q.ply");
  EXPECT_EQ(r.num_vertices(), 5);
  ASSERT_EQ(r.num_faces(), 3);
  ASSERT_TRUE(r.has_labels());
  EXPECT_EQ(r.labels(0), 7);
  EXPECT_EQ(r.labels(1), 7);
  EXPECT_EQ(r.labels(2), 9);
}

TEST(MeshIO, OffThroughAssimp) {
  const fs::path d = scratch_dir("io_off");
  write_text(d / "t.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  TriMesh r = load_mesh(d / "t.off");
  EXPECT_EQ(r.num_vertices(), 4);
  EXPECT_EQ(r.num_faces(), 4);
}

TEST(MeshIO, UnitsScaleToMillimetres) {
  const fs::path d = scratch_dir("io_units");
  save_mesh(cube(1.0), d / "c.obj");
  LoadOptions o;
  o.units = Units::cm;
  EXPECT_DOUBLE_EQ(load_mesh(d / "c.obj", o).V.maxCoeff(), 10.0);
  o.units = Units::m;
  EXPECT_DOUBLE_EQ(load_mesh(d / "c.obj", o).V.maxCoeff(), 1000.0);
}

TEST(MeshIO, TransformAppliedAfterUnits) {
  const fs::path d = scratch_dir("io_transform");
  save_mesh(cube(1.0), d / "c.obj");
  LoadOptions o;
  o.units = Units::cm;
  Eigen::Affine3d T = Eigen::Translation3d(5, 0, -1) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  o.transform = T.matrix();
  TriMesh r = load_mesh(d / "c.obj", o);
  // Vertex 1 = (1,0,0) cm = (10,0,0) mm -> rotated (0,10,0) -> translated (5,10,-1).
  EXPECT_NEAR(r.V(1, 0), 5.0, 1e-12);
  EXPECT_NEAR(r.V(1, 1), 10.0, 1e-12);
  EXPECT_NEAR(r.V(1, 2), -1.0, 1e-12);
}

TEST(MeshWeld, ExactAndToleranceWelding) {
  TriMesh s = soup(cube(2.0));
  ASSERT_EQ(s.num_vertices(), 36);
  WeldResult exact = weld_vertices(s);
  EXPECT_EQ(exact.mesh.num_vertices(), 8);
  EXPECT_EQ(exact.merged_vertices, 28);
  EXPECT_EQ(exact.mesh.num_faces(), 12);
  // Jitter every corner copy by up to 1e-6: exact welding keeps them apart, a 1e-4 tolerance does not.
  for (int i = 0; i < s.num_vertices(); ++i) s.V(i, 0) += 1e-6 * ((i * 7) % 5) / 5.0;
  EXPECT_GT(weld_vertices(s).mesh.num_vertices(), 8);
  WeldOptions o;
  o.tolerance_mm = 1e-4;
  EXPECT_EQ(weld_vertices(s, o).mesh.num_vertices(), 8);
}

TEST(MeshWeld, ToleranceCollapsesSliverFacesAndKeepsLabels) {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1e-9, 0, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 3, 2;  // second face has a corner within 1e-9 of vertex 0
  m.labels.resize(2);
  m.labels << 5, 6;
  WeldOptions o;
  o.tolerance_mm = 1e-6;
  WeldResult r = weld_vertices(m, o);
  EXPECT_EQ(r.collapsed_faces, 1);
  EXPECT_EQ(r.mesh.num_faces(), 1);
  EXPECT_EQ(r.mesh.num_vertices(), 3);
  ASSERT_EQ(r.mesh.labels.size(), 1);
  EXPECT_EQ(r.mesh.labels(0), 5);
}

TEST(MeshIOErrors, MissingFile) {
  try {
    load_mesh("/nonexistent/dir/mesh.obj");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/mesh.obj: no such file"), std::string::npos) << e.what();
  }
}

TEST(MeshIOErrors, EmptyAndGarbageFiles) {
  const fs::path d = scratch_dir("io_bad");
  write_text(d / "empty.obj", "");
  write_text(d / "garbage.stl", "this is not a mesh at all\n");
  write_text(d / "nofaces.obj", "v 0 0 0\nv 1 0 0\n");
  write_text(d / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n");
  for (const char* f : {"empty.obj", "garbage.stl", "nofaces.obj", "bad.ply"}) {
    try {
      load_mesh(d / f);
      ADD_FAILURE() << f << ": expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  }
}

TEST(MeshIOErrors, NonFiniteCoordinates) {
  const fs::path d = scratch_dir("io_nan");
  write_text(d / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  write_text(d / "inf.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                            "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n");
  {  // binary STL with one NaN coordinate
    std::ofstream o(d / "nan.stl", std::ios::binary);
    char header[80] = "binary";
    o.write(header, 80);
    const std::uint32_t n = 1;
    o.write(reinterpret_cast<const char*>(&n), 4);
    const float v[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0};
    o.write(reinterpret_cast<const char*>(v), sizeof v);
    const std::uint16_t attr = 0;
    o.write(reinterpret_cast<const char*>(&attr), 2);
  }
  for (const char* f : {"nan.obj", "inf.ply", "nan.stl"}) {
    try {
      load_mesh(d / f);
      ADD_FAILURE() << f << ": expected InputError";
    } catch (const InputError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find(f), std::string::npos) << w;
      EXPECT_NE(w.find("NaN or infinite"), std::string::npos) << w;
    }
  }
}

TEST(MeshIOErrors, SaveFailuresLeaveNoFile) {
  const fs::path d = scratch_dir("io_save_bad");
  EXPECT_THROW(save_mesh(cube(), d / "c.xyz"), InputError);
  TriMesh broken = cube();
  broken.F(0, 0) = 99;
  EXPECT_THROW(save_mesh(broken, d / "c.obj"), InputError);
  EXPECT_THROW(save_mesh(cube(), d / "missing_dir" / "c.obj"), RunError);
  EXPECT_TRUE(fs::is_empty(d));
}

namespace {
std::string slurp_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
TriMesh labelled_cube() {
  TriMesh m = cube(1.0 / 3.0);  // coordinates like 1/3 need all 17 digits
  m.labels.resize(12);
  for (int f = 0; f < 12; ++f) m.labels(f) = f % 3 == 0 ? 101 : f % 3 == 1 ? 1 : 2;
  return m;
}
}  // namespace

TEST(MeshIO, LabelledPlyIsAsciiWithTheLabelAfterTheListAndLossless) {
  const fs::path d = scratch_dir("io_ply_labelled_ascii");
  const TriMesh m = labelled_cube();
  save_mesh(m, d / "c.ply");
  const std::string text = slurp_file(d / "c.ply");
  EXPECT_NE(text.find("format ascii 1.0\n"), std::string::npos);
  EXPECT_NE(text.find("property list uchar int vertex_indices\nproperty int label\nend_header\n"), std::string::npos);
  const TriMesh r = load_mesh(d / "c.ply");
  EXPECT_EQ(r.V, m.V);  // exact: shortest round-trip decimal form
  EXPECT_EQ(r.F, m.F);
  EXPECT_EQ(r.labels, m.labels);
  TriMesh plain = cube(1.0);
  save_mesh(plain, d / "plain.ply");
  EXPECT_NE(slurp_file(d / "plain.ply").find("format binary_little_endian 1.0\n"), std::string::npos);
}

TEST(MeshIO, ObjHasOneGroupPerLabelInLabelOrder) {
  const fs::path d = scratch_dir("io_obj_groups");
  save_mesh(labelled_cube(), d / "c.obj");
  const std::string text = slurp_file(d / "c.obj");
  const size_t inlet = text.find("\ng inlet\n"), outlet = text.find("\ng outlet\n"), wall = text.find("\ng wall_1\n");
  ASSERT_NE(inlet, std::string::npos);
  ASSERT_NE(outlet, std::string::npos);
  ASSERT_NE(wall, std::string::npos);
  EXPECT_LT(inlet, outlet);
  EXPECT_LT(outlet, wall);
  EXPECT_EQ(text.find("\ng inlet\n", inlet + 1), std::string::npos);  // each label once
  const TriMesh r = load_mesh(d / "c.obj");  // our reader ignores the groups: same vertices, 12 faces
  EXPECT_EQ(r.num_faces(), 12);
  EXPECT_EQ(r.V, labelled_cube().V);
}

TEST(MeshIO, VtpHasLabelCellDataAndLabelNames) {
  const fs::path d = scratch_dir("io_vtp");
  save_mesh(labelled_cube(), d / "c.vtp");
  const std::string text = slurp_file(d / "c.vtp");
  EXPECT_NE(text.find("NumberOfPoints=\"8\" NumberOfPolys=\"12\""), std::string::npos);
  EXPECT_NE(text.find("<DataArray type=\"Int32\" Name=\"label\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"label_name\" NumberOfTuples=\"3\""), std::string::npos);
  EXPECT_NE(text.find("105 110 108 101 116 0\n"), std::string::npos);  // "inlet" as VTK's ASCII string
  EXPECT_FALSE(fs::exists(d / "c.vtp.tmp"));
  EXPECT_THROW(save_mesh(labelled_cube(), d / "c.xyz"), InputError);
}
