#include <gtest/gtest.h>

#include <cmath>

#include "mesh_test_shapes.hpp"
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/self_intersections.hpp>

using namespace vtrecon;
using vtrecon::test::cube;

namespace {

TriMesh with_faces(TriMesh m, int drop_first, std::initializer_list<std::array<int, 3>> extra = {}) {
  TriMesh r = m;
  r.F.resize(m.F.rows() - drop_first + static_cast<int>(extra.size()), 3);
  r.F.topRows(m.F.rows() - drop_first) = m.F.bottomRows(m.F.rows() - drop_first);
  int row = static_cast<int>(m.F.rows()) - drop_first;
  for (const auto& f : extra) r.F.row(row++) << f[0], f[1], f[2];
  return r;
}

int add_vertex(TriMesh& m, double x, double y, double z) {
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.row(m.V.rows() - 1) << x, y, z;
  return static_cast<int>(m.V.rows() - 1);
}

TriMesh triangles(std::initializer_list<std::array<double, 9>> tris) {
  TriMesh m;
  m.V.resize(static_cast<int>(tris.size()) * 3, 3);
  m.F.resize(static_cast<int>(tris.size()), 3);
  int f = 0;
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) {
      m.V.row(3 * f + k) << t[3 * k], t[3 * k + 1], t[3 * k + 2];
      m.F(f, k) = 3 * f + k;
    }
    ++f;
  }
  return m;
}

}  // namespace

TEST(CheckMesh, ClosedCubeIsCertified) {
  const MeshCheck c = check_mesh(cube(2.0));
  EXPECT_EQ(c.vertices, 8);
  EXPECT_EQ(c.faces, 12);
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.boundary_edges, 0);
  EXPECT_EQ(c.boundary_loops, 0);
  EXPECT_EQ(c.non_manifold_edges, 0);
  EXPECT_EQ(c.non_manifold_vertices, 0);
  EXPECT_EQ(c.inconsistent_edges, 0);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.manifold);
  EXPECT_TRUE(c.oriented);
  EXPECT_TRUE(c.outward);
  EXPECT_EQ(c.self_intersections, 0);
  EXPECT_EQ(c.degenerate_faces, 0);
  EXPECT_NEAR(c.volume, 8.0, 1e-12);
  EXPECT_NEAR(c.area, 24.0, 1e-12);
  EXPECT_NEAR(c.min_angle_deg.min, 45.0, 1e-9);
  EXPECT_NEAR(c.min_angle_deg.max, 45.0, 1e-9);
  // Right isosceles triangle: longest edge * perimeter / (4 sqrt3 area) = (1 + sqrt2) / sqrt3.
  EXPECT_NEAR(c.aspect_ratio.median, (1 + std::sqrt(2.0)) / std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(c.certified());
  EXPECT_TRUE(c.problems().empty());
}

TEST(CheckMesh, EquilateralAspectRatioIsOne) {
  const MeshCheck c = check_mesh(triangles({{0, 0, 0, 1, 0, 0, 0.5, std::sqrt(3.0) / 2, 0}}));
  EXPECT_NEAR(c.aspect_ratio.min, 1.0, 1e-12);
  EXPECT_NEAR(c.min_angle_deg.min, 60.0, 1e-9);
  EXPECT_EQ(c.boundary_edges, 3);
  EXPECT_EQ(c.boundary_loops, 1);
}

TEST(CheckMesh, OpenBoxHasOneBoundaryLoop) {
  const MeshCheck c = check_mesh(with_faces(cube(), 2));  // drop the two z = 0 faces
  EXPECT_EQ(c.faces, 10);
  EXPECT_EQ(c.boundary_edges, 4);
  EXPECT_EQ(c.boundary_loops, 1);
  EXPECT_FALSE(c.closed);
  EXPECT_TRUE(c.manifold);
  EXPECT_TRUE(c.oriented);
  EXPECT_FALSE(c.outward);
  EXPECT_FALSE(c.certified());
}

TEST(CheckMesh, FlippedFaceBreaksOrientation) {
  TriMesh m = cube();
  std::swap(m.F(5, 1), m.F(5, 2));
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.inconsistent_edges, 3);
  EXPECT_FALSE(c.oriented);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.manifold);
  EXPECT_FALSE(c.outward);
  EXPECT_EQ(c.self_intersections, 0);
}

TEST(CheckMesh, InwardCubeIsOrientedButNotOutward) {
  TriMesh m = cube();
  m.F.col(1).swap(m.F.col(2));
  const MeshCheck c = check_mesh(m);
  EXPECT_TRUE(c.oriented);
  EXPECT_TRUE(c.closed);
  EXPECT_FALSE(c.outward);
  EXPECT_NEAR(c.volume, -8.0, 1e-12);
  ASSERT_EQ(c.problems().size(), 1u);
  EXPECT_EQ(c.problems()[0], "inward orientation (negative volume)");
}

TEST(CheckMesh, FinOnACubeEdgeIsNonManifold) {
  TriMesh m = cube();
  const int v = add_vertex(m, 1.0, -1.0, -1.0);
  m = with_faces(m, 0, {{0, 1, v}});  // third face on the cube edge 0-1
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.non_manifold_edges, 1);
  EXPECT_EQ(c.non_manifold_vertices, 0);
  EXPECT_EQ(c.boundary_edges, 2);
  EXPECT_EQ(c.boundary_loops, 1);
  EXPECT_FALSE(c.manifold);
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.components, 1);
}

TEST(CheckMesh, TwoTetrahedraPinchedAtAVertex) {
  TriMesh m;
  m.V.resize(7, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1;
  m.F.resize(8, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3,   // tetrahedron at +, outward
      0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5;      // point-mirrored at -, outward
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.non_manifold_vertices, 1);
  EXPECT_EQ(c.non_manifold_edges, 0);
  EXPECT_TRUE(c.closed);
  EXPECT_FALSE(c.manifold);
  EXPECT_TRUE(c.oriented);
  EXPECT_NEAR(c.volume, 2.0 / 6.0, 1e-12);
  EXPECT_EQ(c.self_intersections, 0);
}

TEST(CheckMesh, TwoDisjointCubes) {
  TriMesh a = cube(1.0), b = cube(1.0);
  b.V.col(0).array() += 5.0;
  TriMesh m;
  m.V.resize(16, 3);
  m.V << a.V, b.V;
  m.F.resize(24, 3);
  m.F << a.F, (b.F.array() + 8).matrix();
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.components, 2);
  EXPECT_NEAR(c.volume, 2.0, 1e-12);
  EXPECT_TRUE(c.certified());
}

TEST(CheckMesh, CrossingTrianglesSelfIntersect) {
  // A horizontal triangle pierced by a vertical one: one intersecting pair.
  const TriMesh m = triangles({{0, 0, 0, 4, 0, 0, 0, 4, 0}, {1, 1, -1, 1, 1, 1, 1.5, 0.2, 0}});
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.self_intersections, 1);
  EXPECT_EQ(find_self_intersections(m), (std::vector<std::pair<int, int>>{{0, 1}}));
}

TEST(CheckMesh, OverlappingCubesSelfIntersect) {
  TriMesh a = cube(2.0), b = cube(2.0);
  b.V.array() += 1.0;
  TriMesh m;
  m.V.resize(16, 3);
  m.V << a.V, b.V;
  m.F.resize(24, 3);
  m.F << a.F, (b.F.array() + 8).matrix();
  const MeshCheck c = check_mesh(m);
  EXPECT_GT(c.self_intersections, 0);
  EXPECT_FALSE(c.certified());
  // Moved apart they do not intersect.
  m.V.bottomRows(8).array() += 10.0;
  EXPECT_EQ(check_mesh(m).self_intersections, 0);
}

TEST(CheckMesh, SharedVertexAndEdgeCases) {
  TriMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.5, 0.2, 0, 0, 0, 1;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 1, 4;  // share edge 0-1, at a right angle: no intersection
  EXPECT_EQ(check_mesh(m).self_intersections, 0);
  m.F << 0, 1, 2, 0, 1, 3;  // share edge 0-1, folded onto each other in the same plane
  EXPECT_EQ(check_mesh(m).self_intersections, 1);
  m.F << 0, 1, 2, 0, 3, 4;  // share vertex 0; the second lies across the first
  EXPECT_EQ(check_mesh(m).self_intersections, 1);
  m.F << 0, 1, 2, 0, 4, 2;  // share edge 0-2 at a right angle
  EXPECT_EQ(check_mesh(m).self_intersections, 0);
}

TEST(CheckMesh, DegenerateFaces) {
  TriMesh m = cube();
  const int a = add_vertex(m, 0.5, 0.0, 0.0);  // on the cube edge 0-1: face 0-a-1 is collinear
  m = with_faces(m, 0, {{0, a, 1}, {2, 2, 3}});
  const MeshCheck c = check_mesh(m);
  EXPECT_EQ(c.degenerate_faces, 2);
  EXPECT_EQ(c.self_intersections, 0);  // degenerate faces are left out of the intersection test
  EXPECT_NEAR(c.min_angle_deg.min, 45.0, 1e-9);  // and out of the quality statistics
  EXPECT_FALSE(c.certified());
}

TEST(CheckMesh, JsonHasUnitsAndVerdict) {
  const nlohmann::json j = to_json(check_mesh(cube(2.0)));
  EXPECT_EQ(j["vertices"], 8);
  EXPECT_EQ(j["closed"], true);
  EXPECT_EQ(j["certified"], true);
  EXPECT_NEAR(j["volume_mm3"].get<double>(), 8.0, 1e-12);
  EXPECT_NEAR(j["min_angle_deg"]["median"].get<double>(), 45.0, 1e-9);
  EXPECT_TRUE(j["problems"].empty());
}

TEST(CheckMesh, SkippingSelfIntersectionsPreventsCertification) {
  CheckOptions o;
  o.self_intersections = false;
  const MeshCheck c = check_mesh(cube(), o);
  EXPECT_EQ(c.self_intersections, -1);
  EXPECT_FALSE(c.certified());
}
