// TetDeformer: the deforming tet mesh follows a surface of fixed connectivity. An affine motion must be reproduced
// exactly inside (P1 harmonic extension reproduces linear fields), boundary nodes lie on the new surface, volume
// follows the surface's, connectivity never changes, and a crushing motion is flagged for remeshing.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>

#include "volume_test_shapes.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/deform_tet_mesh.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>

namespace vtrecon {
namespace {

double enclosed_volume(const MatrixX3d& V, const MatrixX3i& F) {
  double v = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    v += Eigen::Vector3d(V.row(F(f, 0))).dot(Eigen::Vector3d(V.row(F(f, 1))).cross(Eigen::Vector3d(V.row(F(f, 2))))) / 6;
  return v;
}
double enclosed_volume(const TriMesh& m) { return enclosed_volume(m.V, m.F); }
// The volume inside a tet mesh's own boundary triangles (B: counter-clockwise seen from outside).
double boundary_volume(const TetMesh& m) { return enclosed_volume(m.V, m.B); }

struct Fixture {
  TriMesh surface = test::labelled_cylinder(5.0, 20.0, 48, 16);
  TetMesh mesh;
  Fixture() {
    VolumeMeshOptions o;
    o.cell_size_mm = 2.0;
    o.facet_size_mm = 2.0;
    o.facet_distance_mm = 0.05;
    mesh = tetrahedralize(surface, o).mesh;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// For stiffening 0 (plain P1 Laplacian) and 1 (element weights that differ between elements, which alone would bend an
// affine field: the deformer extends only the non-affine rest of the boundary motion, see deform_tet_mesh.hpp).
TEST(DeformTetMesh, AffineMotionIsReproducedInside) {
  const Fixture& f = fixture();
  Eigen::Matrix3d A;
  A << 1.1, 0.05, 0.0, -0.03, 0.95, 0.1, 0.02, 0.0, 1.2;
  const Eigen::Vector3d b(1.0, -2.0, 0.5);
  TriMesh moved = f.surface;
  for (int i = 0; i < moved.num_vertices(); ++i) moved.V.row(i) = (A * Eigen::Vector3d(f.surface.V.row(i)) + b).transpose();
  for (double chi : {0.0, 1.0}) {
    TetDeformOptions o;
    o.stiffening = chi;
    const TetDeformer d(f.mesh, f.surface, o);
    // Mesh_3 puts boundary nodes on the surface up to its bisection tolerance; the map snaps them onto it.
    const double snap = d.boundary_map().max_distance_mm;
    EXPECT_LT(snap, 1e-3);
    const TetDeformResult r = d.deform(moved);
    ASSERT_EQ(r.mesh.num_nodes(), f.mesh.num_nodes());
    EXPECT_EQ(r.mesh.T, f.mesh.T);
    EXPECT_EQ(r.mesh.B, f.mesh.B);
    EXPECT_EQ(r.mesh.boundary_labels, f.mesh.boundary_labels);
    double err = 0;
    for (int v = 0; v < f.mesh.num_nodes(); ++v)
      err = std::max(err, (Eigen::Vector3d(r.mesh.V.row(v)) - (A * Eigen::Vector3d(f.mesh.V.row(v)) + b)).norm());
    EXPECT_LT(err, 2 * snap + 1e-9) << "chi " << chi;  // an affine field is harmonic: reproduced exactly
    EXPECT_EQ(r.quality.inverted, 0);
    EXPECT_FALSE(r.below_bound) << r.bound_reason;
  }
}

TEST(DeformTetMesh, BulgeKeepsNodesOnTheSurfaceAndTheVolume) {
  const Fixture& f = fixture();
  const TetDeformer d(f.mesh, f.surface);
  TriMesh moved = f.surface;
  for (int i = 0; i < moved.num_vertices(); ++i) {
    const double z = moved.V(i, 2), g = 1.0 - 0.35 * std::sin(M_PI * z / 20.0);  // a 35 % constriction
    moved.V(i, 0) *= g;
    moved.V(i, 1) *= g;
  }
  const TetDeformResult r = d.deform(moved);
  EXPECT_EQ(r.quality.inverted, 0);
  EXPECT_GT(r.quality.min_dihedral_min_deg, 5.0);
  const BoundaryNodeMap on = map_boundary_nodes(r.mesh, moved);
  EXPECT_LT(on.max_distance_mm, 1e-9);
  // The tet volume is the volume inside the mesh's boundary triangles (no element folded over another), and those lie
  // on the moved surface, so it follows the surface's volume up to the chord error the reference mesh already had.
  EXPECT_LT(std::abs(r.quality.volume_mm3 - boundary_volume(r.mesh)) / r.quality.volume_mm3, 1e-9);
  const double sv0 = enclosed_volume(f.surface), sv = enclosed_volume(moved);
  ASSERT_LT(std::abs(tet_quality(f.mesh).volume_mm3 - sv0) / sv0, 0.01)
      << "the reference mesh does not resolve the surface: the fixture is too coarse for this test";
  EXPECT_LT(std::abs(r.quality.volume_mm3 - sv) / sv, 0.01) << r.quality.volume_mm3 << " vs " << sv;
  // The displacement is what moved the nodes.
  EXPECT_LT((r.mesh.V - f.mesh.V - r.displacement).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DeformTetMesh, CrushingMotionAsksForARemesh) {
  const Fixture& f = fixture();
  const TetDeformer d(f.mesh, f.surface);
  TriMesh moved = f.surface;
  for (int i = 0; i < moved.num_vertices(); ++i) {
    const double z = moved.V(i, 2), g = 1.0 - 0.97 * std::exp(-std::pow((z - 10.0) / 1.5, 2));
    moved.V(i, 0) *= g;
    moved.V(i, 1) *= g;
  }
  const TetDeformResult r = d.deform(moved);
  EXPECT_TRUE(r.below_bound);
  EXPECT_FALSE(r.bound_reason.empty());
}

// The walls shear past each other (a twist concentrated around the middle: every surface vertex moves along the
// cylinder, so the domain is unchanged). Elements with all four nodes on the wall cannot be helped by the interior
// extension and invert; the local repair slides their nodes along the wall, keeps the openings' rims and planes, and
// the mesh stays above the remesh bound.
TEST(DeformTetMesh, WallShearIsRepairedBySlidingAlongTheWall) {
  const Fixture& f = fixture();
  TriMesh moved = f.surface;
  for (int i = 0; i < moved.num_vertices(); ++i) {
    const double z = moved.V(i, 2), a = 0.6 * (1.0 + std::tanh((z - 10.0) / 1.0));  // 69 degrees over ~4 mm
    const double x = moved.V(i, 0), y = moved.V(i, 1);
    moved.V(i, 0) = std::cos(a) * x - std::sin(a) * y;
    moved.V(i, 1) = std::sin(a) * x + std::cos(a) * y;
  }
  // This coarse fixture's twisted quads lose 1.3 % of the volume to their chords (the reference mesh 0.8 %), which the
  // volume part of the bound flags, rightly: it is switched off here to see the repair alone, and checked below.
  TetDeformOptions on;
  on.remesh_max_volume_error = 0;
  TetDeformOptions off = on;
  off.untangle_sweeps = 0;
  const TetDeformResult r0 = TetDeformer(f.mesh, f.surface, off).deform(moved);
  ASSERT_TRUE(r0.below_bound) << "the shear must break the extension alone, or the test shows nothing";
  EXPECT_FALSE(r0.untangled);
  const TetDeformResult with_volume_bound = TetDeformer(f.mesh, f.surface).deform(moved);
  EXPECT_TRUE(with_volume_bound.below_bound);
  EXPECT_NE(with_volume_bound.bound_reason.find("volume -1.2"), std::string::npos) << with_volume_bound.bound_reason;
  const TetDeformResult r = TetDeformer(f.mesh, f.surface, on).deform(moved);
  std::cout << "[untangle] extension alone: " << r0.bound_reason << "; repaired: " << r.untangle.moved_nodes
            << " nodes moved (" << r.untangle.slid_boundary_nodes << " on the wall) in " << r.untangle.sweeps
            << " sweeps, min dihedral " << r.quality.min_dihedral_min_deg << "\n";
  EXPECT_TRUE(r.untangled);
  EXPECT_FALSE(r.below_bound) << r.bound_reason;
  EXPECT_EQ(r.quality.inverted, 0);
  EXPECT_GE(r.quality.min_dihedral_min_deg, 5.0);
  EXPECT_GT(r.untangle.slid_boundary_nodes, 0);
  EXPECT_EQ(r.mesh.T, f.mesh.T);
  EXPECT_EQ(r.mesh.B, f.mesh.B);
  EXPECT_LT(map_boundary_nodes(r.mesh, moved).max_distance_mm, 1e-9);  // slid nodes are still on the surface
  // Openings keep their planes and rims: every node of an inlet or outlet triangle is where the extension put it.
  for (int b = 0; b < r.mesh.num_boundary_faces(); ++b) {
    const int l = r.mesh.boundary_labels[b];
    if (l != surface_label::inlet && l != surface_label::outlet) continue;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.mesh.V.row(r.mesh.B(b, k)), r0.mesh.V.row(r.mesh.B(b, k)));
  }
  // Sliding along the wall keeps the domain: no element folds over another (the tet volume is the volume inside the
  // boundary triangles) and the volume is the extension's (measured: 1535.8 against 1535.0 mm^3; both sit 1.3 %
  // under the twisted surface's 1555.3, the chord error of this coarse fixture's twisted quads).
  EXPECT_LT(std::abs(r.quality.volume_mm3 - boundary_volume(r.mesh)) / r.quality.volume_mm3, 1e-9);
  EXPECT_LT(std::abs(r.quality.volume_mm3 - r0.quality.volume_mm3) / r0.quality.volume_mm3, 0.002);
  EXPECT_LT((r.mesh.V - f.mesh.V - r.displacement).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DeformTetMesh, OtherConnectivityIsAnInputError) {
  const Fixture& f = fixture();
  const TetDeformer d(f.mesh, f.surface);
  EXPECT_THROW(d.deform(test::labelled_cylinder(5.0, 20.0, 40, 16)), InputError);
  TetDeformOptions bad;
  bad.stiffening = -1;
  EXPECT_THROW(TetDeformer(f.mesh, f.surface, bad), InputError);
  bad = {};
  bad.untangle_sweeps = -1;
  EXPECT_THROW(TetDeformer(f.mesh, f.surface, bad), InputError);
}

}  // namespace
}  // namespace vtrecon
