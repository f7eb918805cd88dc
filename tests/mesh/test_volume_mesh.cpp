// Volume meshing of labelled closed surfaces: accuracy, element quality, boundary labels, determinism, refusals.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <set>

#include "volume_test_shapes.hpp"
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/tet_quality.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>

namespace vtrecon {
namespace {

using test::labelled_cylinder;

// The acoustics sanity case: a 10 mm radius, 100 mm tube with default (acoustic) criteria. Meshed once.
class CylinderVolume : public ::testing::Test {
 protected:
  static constexpr double r = 10.0, L = 100.0;
  static void SetUpTestSuite() {
    result_ = new VolumeMeshResult(tetrahedralize(labelled_cylinder(r, L)));
    quality_ = new TetQuality(tet_quality(result_->mesh));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete quality_;
  }
  static VolumeMeshResult* result_;
  static TetQuality* quality_;
};
VolumeMeshResult* CylinderVolume::result_ = nullptr;
TetQuality* CylinderVolume::quality_ = nullptr;

TEST_F(CylinderVolume, VolumeWithinHalfPercentOfPiR2L) {
  const double exact = M_PI * r * r * L;
  EXPECT_NEAR(quality_->volume_mm3, exact, 0.005 * exact);
  EXPECT_GT(quality_->tets, 5000);  // 2.5 mm elements in a 31 cm^3 tube: ~1e4 tetrahedra
  EXPECT_LT(quality_->tets, 60000);
}

TEST_F(CylinderVolume, QualityBounds) {
  EXPECT_EQ(quality_->inverted, 0);
  EXPECT_GE(quality_->min_dihedral_min_deg, 10.0);
  EXPECT_EQ(quality_->slivers, 0);
  EXPECT_LE(quality_->radius_edge_max, 3.0);
  EXPECT_LT(quality_->max_dihedral_max_deg, 170.0);
}

TEST_F(CylinderVolume, BoundaryLabelsCarriedWithAreas) {
  const auto& faces = quality_->boundary_faces_per_label;
  ASSERT_EQ(faces.size(), 3u);
  ASSERT_TRUE(faces.count(surface_label::inlet));
  ASSERT_TRUE(faces.count(surface_label::outlet));
  ASSERT_TRUE(faces.count(surface_label::wall(0)));
  const auto& area = quality_->boundary_area_per_label;
  EXPECT_NEAR(area.at(surface_label::inlet), M_PI * r * r, 0.01 * M_PI * r * r);
  EXPECT_NEAR(area.at(surface_label::outlet), M_PI * r * r, 0.01 * M_PI * r * r);
  EXPECT_NEAR(area.at(surface_label::wall(0)), 2 * M_PI * r * L, 0.01 * 2 * M_PI * r * L);
  // Protected rims: every cap triangle lies in its cap plane (no triangle straddles the sharp rim), to within the
  // implicit domain's bisection bound (1e-7 of the bounding sphere's diameter: ~3e-6 mm here).
  const TetMesh& m = result_->mesh;
  for (int f = 0; f < m.num_boundary_faces(); ++f) {
    const int label = m.boundary_labels[f];
    if (label == surface_label::wall(0)) continue;
    const double z = label == surface_label::inlet ? 0.0 : L;
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(m.V(m.B(f, k), 2), z, 1e-5) << "boundary triangle " << f;
  }
  EXPECT_EQ(result_->diagnostics.feature_curves, 2);  // the two cap rims, each a closed polyline
}

TEST_F(CylinderVolume, BoundaryIsClosedOutwardAndEnclosesTheTets) {
  const TetMesh& m = result_->mesh;
  TriMesh b = boundary_surface(m);
  CheckOptions co;
  co.self_intersections = false;  // a Mesh_3 boundary is a restricted Delaunay surface; orientation is the point
  const MeshCheck c = check_mesh(b, co);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.oriented);
  EXPECT_TRUE(c.outward);
  EXPECT_NEAR(c.volume, quality_->volume_mm3, 1e-6 * quality_->volume_mm3);
  // Every node is used by a tetrahedron (no stray triangulation vertices are exported).
  std::vector<char> used(m.num_nodes(), 0);
  for (int t = 0; t < m.num_tets(); ++t)
    for (int k = 0; k < 4; ++k) used[m.T(t, k)] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
  for (int t = 0; t < m.num_tets(); ++t) ASSERT_EQ(m.subdomains[t], 1);
}

TEST(Tetrahedralize, DeterministicForTheSameInputAndSeed) {
  const TriMesh s = labelled_cylinder(5, 20, 64, 10);
  VolumeMeshOptions o;
  o.facet_size_mm = o.cell_size_mm = 2.0;
  const TetMesh a = tetrahedralize(s, o).mesh, b = tetrahedralize(s, o).mesh;
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  ASSERT_EQ(a.num_tets(), b.num_tets());
  ASSERT_EQ(a.num_boundary_faces(), b.num_boundary_faces());
  EXPECT_EQ(a.V, b.V);
  EXPECT_EQ(a.T, b.T);
  EXPECT_EQ(a.B, b.B);
  EXPECT_EQ(a.boundary_labels, b.boundary_labels);
}

TEST(Tetrahedralize, UnlabelledSurfaceGivesUnknownBoundary) {
  TriMesh s = labelled_cylinder(5, 20, 64, 10);
  s.labels.resize(0);
  VolumeMeshOptions o;
  o.facet_size_mm = o.cell_size_mm = 2.0;
  const VolumeMeshResult r = tetrahedralize(s, o);
  ASSERT_GT(r.mesh.num_boundary_faces(), 0);
  EXPECT_EQ(r.mesh.boundary_labels.minCoeff(), surface_label::unknown);
  EXPECT_EQ(r.mesh.boundary_labels.maxCoeff(), surface_label::unknown);
  EXPECT_EQ(r.diagnostics.feature_curves, 0);
}

TEST(Tetrahedralize, SmoothLabelBorderCarriedButNotProtected) {
  // Wall split in two articulators at mid-length: a smooth border (no bend), unlike the 90-degree cap rims.
  TriMesh s = labelled_cylinder(5, 20, 64, 10);
  for (int f = 0; f < s.num_faces(); ++f) {
    if (s.labels[f] != surface_label::wall(0)) continue;
    const double z = (s.V(s.F(f, 0), 2) + s.V(s.F(f, 1), 2) + s.V(s.F(f, 2), 2)) / 3;
    if (z > 10.0) s.labels[f] = surface_label::wall(1);
  }
  VolumeMeshOptions o;
  o.facet_size_mm = o.cell_size_mm = 2.0;
  const VolumeMeshResult r = tetrahedralize(s, o);
  EXPECT_EQ(r.diagnostics.feature_curves, 2);  // the rims only
  const TetQuality q = tet_quality(r.mesh);
  ASSERT_EQ(q.boundary_faces_per_label.size(), 4u);
  const double half_wall = M_PI * 5 * 20;
  EXPECT_NEAR(q.boundary_area_per_label.at(surface_label::wall(0)), half_wall, 0.05 * half_wall);
  EXPECT_NEAR(q.boundary_area_per_label.at(surface_label::wall(1)), half_wall, 0.05 * half_wall);
  // Asking for every label border protects the seam too: a third, closed curve.
  o.label_border_angle_deg = 0;
  o.protect_all_label_borders = true;
  EXPECT_EQ(tetrahedralize(s, o).diagnostics.feature_curves, 3);
}

// The polyhedral domain (the input triangles themselves, one patch per label) stays available and agrees.
TEST(Tetrahedralize, PolyhedralDomainMeshesTheSameCylinder) {
  VolumeMeshOptions o;
  o.facet_size_mm = o.cell_size_mm = 2.0;
  o.domain = VolumeDomain::polyhedral;
  const TetQuality q = tet_quality(tetrahedralize(labelled_cylinder(5, 20, 64, 10), o).mesh);
  o.domain = VolumeDomain::implicit;
  const TetQuality qi = tet_quality(tetrahedralize(labelled_cylinder(5, 20, 64, 10), o).mesh);
  const double exact = M_PI * 25 * 20;
  EXPECT_NEAR(q.volume_mm3, exact, 0.01 * exact);
  EXPECT_NEAR(q.volume_mm3, qi.volume_mm3, 0.003 * exact);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_EQ(q.boundary_faces_per_label.size(), 3u);
  EXPECT_EQ(qi.boundary_faces_per_label.size(), 3u);
}

TEST(Tetrahedralize, OpenSurfaceIsRefusedWithTheCheckReport) {
  TriMesh s = labelled_cylinder(5, 20, 32, 4);
  // Drop the outlet cap: the tube is open at one end.
  std::vector<int> keep;
  for (int f = 0; f < s.num_faces(); ++f)
    if (s.labels[f] != surface_label::outlet) keep.push_back(f);
  TriMesh open;
  open.V = s.V;
  open.F.resize(static_cast<int>(keep.size()), 3);
  open.labels.resize(static_cast<int>(keep.size()));
  for (size_t i = 0; i < keep.size(); ++i) {
    open.F.row(static_cast<int>(i)) = s.F.row(keep[i]);
    open.labels[static_cast<int>(i)] = s.labels[keep[i]];
  }
  open.name = "open_tube";
  try {
    tetrahedralize(open);
    FAIL() << "an open surface was meshed";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("open_tube"), std::string::npos) << m;
    EXPECT_NE(m.find("not certified"), std::string::npos) << m;
    EXPECT_NE(m.find("\"boundary_edges\":32"), std::string::npos) << m;  // the check report, verbatim
  }
}

TEST(Tetrahedralize, SelfIntersectingSurfaceIsRefused) {
  // Two closed tubes that cross each other, as one mesh: every edge is manifold, but faces intersect.
  const TriMesh a = labelled_cylinder(5, 20, 32, 4);
  TriMesh b = labelled_cylinder(5, 20, 32, 4);
  for (int v = 0; v < b.num_vertices(); ++v) b.V(v, 0) += 4.0;
  TriMesh both;
  both.V.resize(a.num_vertices() + b.num_vertices(), 3);
  both.V << a.V, b.V;
  both.F.resize(a.num_faces() + b.num_faces(), 3);
  both.F << a.F, (b.F.array() + a.num_vertices()).matrix();
  both.labels.resize(a.num_faces() + b.num_faces());
  both.labels << a.labels, b.labels;
  both.name = "crossing_tubes";
  try {
    tetrahedralize(both);
    FAIL() << "a self-intersecting surface was meshed";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("crossing_tubes"), std::string::npos) << m;
    EXPECT_NE(m.find("self_intersections"), std::string::npos) << m;
  }
}

TEST(Tetrahedralize, OptionsOutOfRangeAreRefused) {
  const TriMesh s = labelled_cylinder(5, 20, 32, 4);
  auto refused = [&](auto tweak, const std::string& field) {
    VolumeMeshOptions o;
    tweak(o);
    try {
      tetrahedralize(s, o);
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused([](VolumeMeshOptions& o) { o.facet_angle_deg = 40; }, "facet_angle_deg");
  refused([](VolumeMeshOptions& o) { o.cell_radius_edge_ratio = 1.0; }, "cell_radius_edge_ratio");
  refused([](VolumeMeshOptions& o) { o.facet_size_mm = -1; }, "facet_size_mm");
  refused([](VolumeMeshOptions& o) { o.facet_distance_mm = NAN; }, "facet_distance_mm");
  refused([](VolumeMeshOptions& o) { o.odt_max_iterations = 0; }, "odt_max_iterations");
  // A size a thousand times too small for the surface (metres mistaken for mm) is refused, not attempted.
  refused([](VolumeMeshOptions& o) { o.cell_size_mm = o.facet_size_mm = 0.002; }, "cell_size_mm");
}

TEST(Tetrahedralize, OptimisersRunWithIterationLimits) {
  const TriMesh s = labelled_cylinder(5, 20, 64, 10);
  VolumeMeshOptions o;
  o.facet_size_mm = o.cell_size_mm = 2.0;
  o.odt = true;
  o.odt_max_iterations = 3;
  o.lloyd = true;
  o.lloyd_max_iterations = 3;
  const VolumeMeshResult r = tetrahedralize(s, o);
  EXPECT_FALSE(r.diagnostics.odt_result.empty());
  EXPECT_NE(r.diagnostics.odt_result, "time_limit_reached");
  EXPECT_NE(r.diagnostics.lloyd_result, "time_limit_reached");
  const TetQuality q = tet_quality(r.mesh);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_GE(q.min_dihedral_min_deg, 10.0);
  EXPECT_NEAR(q.volume_mm3, test::labelled_cylinder_volume(5, 20, 64), 0.01 * q.volume_mm3);
}

}  // namespace
}  // namespace vtrecon
