#include <gtest/gtest.h>

#include "mesh_test_shapes.hpp"
#include "test_paths.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/fem_io.hpp>
#include <vtrecon/mesh/io.hpp>

using namespace vtrecon;
using vtrecon::test::scratch_dir;
using vtrecon::test::shared_dir;
using vtrecon::test::write_text;
namespace fs = std::filesystem;

namespace {

fs::path fem(const std::string& name) { return shared_dir() / "meshes" / "artisynth-fem" / name; }

void expect_certified_genus0(const TriMesh& s) {
  const MeshCheck c = check_mesh(s);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.manifold) << c.non_manifold_edges << " nm edges, " << c.non_manifold_vertices << " nm vertices";
  EXPECT_TRUE(c.oriented);
  EXPECT_TRUE(c.outward);
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.self_intersections, 0);
  EXPECT_EQ(c.degenerate_faces, 0);
  EXPECT_EQ(c.unreferenced_vertices, 0);
  EXPECT_EQ(s.num_faces(), 2 * s.num_vertices() - 4);  // Euler: closed genus-0 triangle mesh
}

}  // namespace

TEST(FemSurface, TwoHexahedraInDifferentNodeOrders) {
  const fs::path d = scratch_dir("fem_hex");
  write_text(d / "m.node",
             "1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 0 0 1\n6 1 0 1\n7 1 1 1\n8 0 1 1\n"
             "9 2 0 0\n10 2 1 0\n11 2 0 1\n12 2 1 1\n");
  // The second cube lists its top face first (inverted by the ANSYS convention): orientation must not care.
  write_text(d / "m.elem", "1 2 3 4 5 6 7 8 1 1 1 1 0 1\n6 11 12 7 2 9 10 3 1 1 1 1 0 2\n");
  const FemMesh m = read_fem(d / "m.node", d / "m.elem");
  EXPECT_EQ(m.hexahedra, 2);
  const FemSurface s = extract_fem_surface(m);
  EXPECT_EQ(s.boundary_quads, 10);
  EXPECT_EQ(s.boundary_triangles, 0);
  EXPECT_EQ(s.used_nodes, 12);
  const MeshCheck c = check_mesh(s.surface);
  EXPECT_TRUE(c.certified());
  EXPECT_NEAR(c.volume, 2.0, 1e-12);
}

TEST(FemSurface, OneBasedTetgenTetrahedron) {
  const fs::path d = scratch_dir("fem_tet");
  write_text(d / "t.node", "# a comment\n4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1 # apex\n");
  write_text(d / "t.ele", "1 4 0\n1 1 2 4 3\n");  // negatively oriented on purpose
  const TriMesh s = load_fem_surface(d / "t.node");
  EXPECT_EQ(s.num_vertices(), 4);
  EXPECT_EQ(s.num_faces(), 4);
  const MeshCheck c = check_mesh(s);
  EXPECT_TRUE(c.certified());
  EXPECT_NEAR(c.volume, 1.0 / 6.0, 1e-12);
}

TEST(FemSurface, ConformingHexAndWedgeGiveAClosedSurface) {
  // A unit cube and a wedge (prism) sharing the cube's side quad 2-3-7-6.
  const fs::path d = scratch_dir("fem_wedge");
  write_text(d / "w.node",
             "1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 0 0 1\n6 1 0 1\n7 1 1 1\n8 0 1 1\n"
             "9 2 0 0\n10 2 0 1\n");
  // Wedge: triangle 2-9-3 at the bottom, 6-10-7 on top, encoded as 2 9 3 3 6 10 7 7; shares quad 2-3-7-6.
  write_text(d / "w.elem", "1 2 3 4 5 6 7 8 1 1 1 1 0 1\n2 9 3 3 6 10 7 7 1 1 1 1 0 2\n");
  FemMesh m = read_fem(d / "w.node", d / "w.elem", LoadOptions{Units::cm});
  EXPECT_EQ(m.hexahedra, 1);
  EXPECT_EQ(m.wedges, 1);
  const FemSurface s = extract_fem_surface(m);
  EXPECT_EQ(s.boundary_quads, 5 + 2);
  EXPECT_EQ(s.boundary_triangles, 2);
  const MeshCheck c = check_mesh(s.surface);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.manifold);
  EXPECT_TRUE(c.outward);
  EXPECT_NEAR(c.volume, 1000.0 + 500.0, 1e-9);  // cm -> mm: 1 cm^3 cube + half of one
}

TEST(FemSurface, AnsysTongueMatchesTheShippedSurface) {
  VTRECON_REQUIRE_SHARED();
  const FemMesh m = read_fem(fem("tongue.node"), fem("tongue.elem"), LoadOptions{Units::m});
  EXPECT_EQ(m.nodes.rows(), 946);
  EXPECT_EQ(m.cells.size(), 740u);
  EXPECT_EQ(m.hexahedra + m.wedges + m.pyramids + m.tetrahedra, 740);
  const FemSurface s = extract_fem_surface(m);
  // artisynth-badin/tongue.obj is this surface at the rest posture: 370 vertices, 736 triangles.
  EXPECT_EQ(s.surface.num_vertices(), 370);
  EXPECT_EQ(s.surface.num_faces(), 736);
  expect_certified_genus0(s.surface);
  const TriMesh obj = load_mesh(shared_dir() / "meshes" / "artisynth-badin" / "tongue.obj");
  EXPECT_EQ(obj.num_faces(), s.surface.num_faces());
}

TEST(FemSurface, TetgenTongue) {
  VTRECON_REQUIRE_SHARED();
  const FemMesh m = read_fem(fem("tongue.1.node"), fem("tongue.1.ele"), LoadOptions{Units::m});
  EXPECT_EQ(m.nodes.rows(), 2228);
  EXPECT_EQ(m.tetrahedra, 11098);
  const FemSurface s = extract_fem_surface(m);
  EXPECT_EQ(s.boundary_quads, 0);
  expect_certified_genus0(s.surface);
  // Same organ as the hex tongue (y and z swapped): a similar volume, in mm^3.
  const double v = check_mesh(s.surface).volume;
  EXPECT_GT(v, 50000.0);
  EXPECT_LT(v, 200000.0);
}

TEST(FemSurface, TetgenSoftPalateMatchesVelumCounts) {
  VTRECON_REQUIRE_SHARED();
  const TriMesh s = load_fem_surface(fem("softPalate_v9.3q_tetgen.node"));
  // Its outer surface is artisynth-badin/velum.obj (same connectivity, other node positions).
  EXPECT_EQ(s.num_vertices(), 3787);
  EXPECT_EQ(s.num_faces(), 7570);
  expect_certified_genus0(s);
}

TEST(FemErrors, BadFilesNameFileAndLine) {
  const fs::path d = scratch_dir("fem_bad");
  write_text(d / "a.node", "1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  write_text(d / "a.elem", "1 2 3 3 4 4 4 99 1 1 1 1 0 1\n");
  write_text(d / "b.node", "1 0 0 0\n2 1 0 x\n");
  write_text(d / "b.elem", "1 2 3 4 5 6 7 8\n");
  write_text(d / "c.node", "3 3 0 0\n0 0 0 0\n1 nan 0 0\n2 0 1 0\n");
  write_text(d / "c.ele", "1 4 0\n0 0 1 2 2\n");
  write_text(d / "e.node", "1 0 0 0\n");
  auto expect_error = [](auto f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "expected InputError containing " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error([&] { read_fem(d / "a.node", d / "a.elem"); }, "a.elem:1: unknown node id 99");
  expect_error([&] { read_fem(d / "b.node", d / "b.elem"); }, "b.node:2: expected numbers");
  expect_error([&] { read_fem(d / "c.node", d / "c.ele"); }, "c.node:3: NaN or infinite");
  expect_error([&] { load_fem_surface(d / "e.node"); }, "no element file beside it");
  expect_error([&] { read_fem(d / "missing.node", d / "a.elem"); }, "missing.node: no such file");
}
