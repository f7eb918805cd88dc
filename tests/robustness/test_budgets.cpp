// Budgets that stop runaway work (docs/robustness.md): each is tripped here and must end in an error that names
// the budget and where it stopped, while the same input within the budget goes through.
#include <gtest/gtest.h>

#include <string>

#include <vtrecon/acoustics/analyse_cavity_3d.hpp>
#include <vtrecon/biomech/quasi_static_solver.hpp>
#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/tetrahedralize.hpp>

#include "box_mesh.hpp"
#include "test_boundary_shapes.hpp"

using namespace vtrecon;

namespace {

template <class E, class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

// A closed cube of side a (mm), 12 outward triangles.
TriMesh cube(double a) {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << a * (i & 1), a * ((i >> 1) & 1), a * ((i >> 2) & 1);
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  m.name = "cube";
  return m;
}

}  // namespace

TEST(Budgets, GcDisksPerPlane) {
  const test::Situation s = test::aligned();
  GcOptions o;
  o.window.center = {10, 10};
  o.window.radius_mm = 30;
  const Section ok = detect_boundary_gc(s.slice(), s.seed, o);
  EXPECT_NEAR(ok.area, s.expected_area, 0.01 * s.expected_area);
  ASSERT_GT(ok.diagnostics.disks, 3);
  o.max_disks = 3;
  const std::string m = error_of<RunError>([&] { detect_boundary_gc(s.slice(), s.seed, o); });
  EXPECT_NE(m.find("GC: more than max_disks = 3 disks in one plane"), std::string::npos) << m;
}

TEST(Budgets, Mesh3ElementCountIsCheckedBeforeMeshing) {
  // 20 mm cube at 0.01 mm cells: ~8e10 tetrahedra asked for; refused at once, naming the sizes.
  VolumeMeshOptions o;
  o.cell_size_mm = o.facet_size_mm = o.edge_size_mm = 0.01;
  const std::string m = error_of<InputError>([&] { tetrahedralize(cube(20.0), o); });
  EXPECT_NE(m.find("would need about"), std::string::npos) << m;
  EXPECT_NE(m.find("cell_size_mm = 0.01"), std::string::npos) << m;
}

TEST(Budgets, GcContourGridCells) {
  const test::Situation s = test::aligned();
  GcOptions o;
  o.window.center = {10, 10};
  o.window.radius_mm = 30;
  o.grid_step_mm = 0.125;  // the 20 x 20 mm region: ~161 x 161 cells
  const Section ok = detect_boundary_gc(s.slice(), s.seed, o);
  EXPECT_NEAR(ok.area, s.expected_area, 0.01 * s.expected_area);
  o.max_grid_cells = 10000;
  const std::string m = error_of<RunError>([&] { detect_boundary_gc(s.slice(), s.seed, o); });
  EXPECT_NE(m.find("more than max_grid_cells = 10000"), std::string::npos) << m;
  EXPECT_NE(m.find("at grid_step 0.125"), std::string::npos) << m;
  // An explicit grid step far below r_min_mm / 4 trips the default budget (4M cells) before the grid is allocated.
  o.max_grid_cells = GcOptions{}.max_grid_cells;
  o.grid_step_mm = 0.001;
  const std::string d = error_of<RunError>([&] { detect_boundary_gc(s.slice(), s.seed, o); });
  EXPECT_NE(d.find("more than max_grid_cells = 4000000"), std::string::npos) << d;
  o.max_grid_cells = 0;
  EXPECT_THROW(detect_boundary_gc(s.slice(), s.seed, o), InputError);
}

TEST(Budgets, Mesh3RefinementVertices) {
  VolumeMeshOptions o;
  o.cell_size_mm = o.facet_size_mm = 2.0;
  o.perturb = o.exude = false;
  o.check_input = false;
  const VolumeMeshResult ok = tetrahedralize(cube(20.0), o);
  ASSERT_GT(ok.mesh.num_nodes(), 60);
  o.max_vertices = 60;
  const std::string m = error_of<RunError>([&] { tetrahedralize(cube(20.0), o); });
  EXPECT_NE(m.find("did not converge: it reached 60 vertices"), std::string::npos) << m;
  // An explicit vertex budget does not switch the element-count check off.
  o.cell_size_mm = o.facet_size_mm = o.edge_size_mm = 0.01;
  o.max_vertices = 1'000'000'000;
  EXPECT_NE(error_of<InputError>([&] { tetrahedralize(cube(20.0), o); }).find("would need about"), std::string::npos);
}

TEST(Budgets, Mesh3Protection) {
  VolumeMeshOptions o;
  o.feature_angle_deg = 30;  // protect the cube's 12 sharp edges (the 6 face diagonals are flat)
  o.check_input = false;
  o.max_feature_edges = 11;
  const std::string m = error_of<RunError>([&] { tetrahedralize(cube(20.0), o); });
  EXPECT_NE(m.find("protection stopped before it began: 12 input edges on feature curves, more than "
                   "max_feature_edges = 11"), std::string::npos) << m;
  o.max_feature_edges = -1;
  EXPECT_THROW(tetrahedralize(cube(20.0), o), InputError);
}

TEST(Budgets, AcousticFrequencies) {
  acoustics::Analysis3dOptions o;
  o.df = 0.5;  // 19961 frequencies to 10 kHz: refused before anything is assembled
  const std::string m = error_of<InputError>([&] { acoustics::analyse_cavity_3d(TetMesh{}, o); });
  EXPECT_NE(m.find("has 19961 frequencies, more than the budget max_frequencies = 5000"), std::string::npos) << m;
  EXPECT_NE(m.find("stopped before the first solve"), std::string::npos) << m;
  o.df = 20;
  o.max_frequencies = 499;  // the default grid has 500
  EXPECT_NE(error_of<InputError>([&] { acoustics::analyse_cavity_3d(TetMesh{}, o); }).find("has 500 frequencies"),
            std::string::npos);
}

// Newton's budget is NewtonOptions::max_iterations: a solve that runs out is returned not converged, with its
// iterations and residual (the caller reports it; the tongue simulation then tries continuation steps, at most
// TongueSimulationOptions::max_continuation_steps).
TEST(Budgets, NewtonIterations) {
  BoxMesh b = make_box_mesh({10, 10, 10}, {2, 2, 2});
  QuasiStaticProblem p;
  p.rest = b.nodes;
  p.hexes = b.hexes;
  p.material = {1.037e-3, 0.486e-3, 1.037e-1};
  for (int i = 0; i < b.nodes.rows(); ++i)
    if (b.on_boundary[static_cast<size_t>(i)]) p.fixed_nodes.push_back(i);
  p.fixed_positions.resize(static_cast<Eigen::Index>(p.fixed_nodes.size()), 3);
  for (size_t k = 0; k < p.fixed_nodes.size(); ++k) {
    const Eigen::RowVector3d x = b.nodes.row(p.fixed_nodes[k]);
    p.fixed_positions.row(static_cast<Eigen::Index>(k)) = Eigen::RowVector3d(1.3 * x.x(), 0.9 * x.y(), x.z() + 0.1 * x.x());
  }
  NewtonOptions o;
  o.predict_prescribed = false;  // the free node starts where it was: Newton has the whole way to go
  QuasiStaticSolver solver(p.rest, p.hexes);
  const NewtonResult ok = solver.solve(p, b.nodes, o);
  ASSERT_TRUE(ok.converged);
  ASSERT_GT(ok.iterations, 1);
  o.max_iterations = 1;
  const NewtonResult r = solver.solve(p, b.nodes, o);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_GT(r.residual, r.tolerance);
}
