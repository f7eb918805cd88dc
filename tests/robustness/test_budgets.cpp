// Budgets that stop runaway work (docs/robustness.md): each is tripped here and must end in a RunError that names
// the budget and where it stopped, while the same input with the default budget goes through.
#include <gtest/gtest.h>

#include <string>

#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/mesh_volume.hpp>

#include "test_boundary_shapes.hpp"

using namespace vtrecon;

namespace {

GcOptions gc(double r_min = 0.5) {
  GcOptions o;
  o.window.center = {10, 10};
  o.window.radius = 30;
  o.r_min = r_min;
  return o;
}

template <class F>
std::string run_error_of(F&& f) {
  try {
    f();
  } catch (const RunError& e) {
    return e.what();
  }
  return "";
}

// A closed cube of side a (mm), 12 outward triangles, 18 edges: the 12 cube edges bend by 90 degrees, the 6
// face diagonals are flat.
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
  EXPECT_NO_THROW(detect_boundary_gc(s.slice(), s.seed, gc()));
  GcOptions o = gc();
  o.max_disks = 3;
  const std::string m = run_error_of([&] { detect_boundary_gc(s.slice(), s.seed, o); });
  EXPECT_NE(m.find("more than max_disks = 3"), std::string::npos) << m;
}

TEST(Budgets, GcContourGridCells) {
  const test::Situation s = test::aligned();
  GcOptions o = gc();
  o.grid_step = 0.125;  // 20 x 20 mm region: ~161 x 161 cells
  const Section ok = detect_boundary_gc(s.slice(), s.seed, o);
  EXPECT_NEAR(ok.area, s.expected_area, 0.01 * s.expected_area);
  o.max_grid_cells = 10000;
  const std::string m = run_error_of([&] { detect_boundary_gc(s.slice(), s.seed, o); });
  EXPECT_NE(m.find("more than max_grid_cells = 10000"), std::string::npos) << m;
  EXPECT_NE(m.find("grid_step 0.125"), std::string::npos) << m;
  // An explicit grid step far below r_min / 4 trips the default budget (4M cells) before allocating the grid.
  o = gc();
  o.grid_step = 0.001;
  const std::string d = run_error_of([&] { detect_boundary_gc(s.slice(), s.seed, o); });
  EXPECT_NE(d.find("more than max_grid_cells = 4000000"), std::string::npos) << d;
}

TEST(Budgets, Mesh3RefinementVertices) {
  VolumeMeshOptions o;
  o.cell_size_mm = o.facet_size_mm = 2.0;
  o.perturb = o.exude = false;
  o.max_vertices = 60;
  const std::string m = run_error_of([&] { mesh_volume(cube(20.0), o); });
  EXPECT_NE(m.find("did not converge: it reached 60 vertices"), std::string::npos) << m;
}

TEST(Budgets, Mesh3Protection) {
  VolumeMeshOptions o;
  o.feature_angle_deg = 30;  // protect the cube's sharp edges
  o.max_feature_edges = 11;
  const std::string m = run_error_of([&] { mesh_volume(cube(20.0), o); });
  EXPECT_NE(m.find("input edges on feature curves, more than max_feature_edges = 11"), std::string::npos) << m;
  EXPECT_NE(m.find("12 input edges"), std::string::npos) << m;
}
