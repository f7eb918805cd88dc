// Budgets that stop runaway work (docs/robustness.md): each is tripped here and must end in an error that names
// the budget and where it stopped, while the same input within the budget goes through.
#include <gtest/gtest.h>

#include <string>

#include <vtrecon/cavity/detect_boundary_gc.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/mesh_volume.hpp>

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
  o.window.radius = 30;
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
  const std::string m = error_of<InputError>([&] { mesh_volume(cube(20.0), o); });
  EXPECT_NE(m.find("would need about"), std::string::npos) << m;
  EXPECT_NE(m.find("cell_size_mm = 0.01"), std::string::npos) << m;
}
