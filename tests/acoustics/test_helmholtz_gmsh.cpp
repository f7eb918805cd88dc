// Meshes made by Gmsh itself (MSH 2.2 and 4.1) whose groups are known only by name: inlet, outlet and "walls",
// with tag numbers chosen to collide with VTRecon's own label numbers (inlet tag 7, outlet 3, walls 1). The reader
// must map them by $PhysicalNames, and the solver must find the quarter-wave resonances of the duct.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <numbers>

#include "test_paths.hpp"
#include <vtrecon/acoustics/helmholtz_modes.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/read_tet_mesh.hpp>

namespace vtrecon::acoustics {
namespace {

constexpr const char* kGeo = R"(// cylinder a = 15 mm, L = 170 mm
lc = 5;
Point(1) = {0, 0, 0, lc}; Point(2) = {15, 0, 0, lc}; Point(3) = {0, 15, 0, lc};
Point(4) = {-15, 0, 0, lc}; Point(5) = {0, -15, 0, lc};
Circle(1) = {2, 1, 3}; Circle(2) = {3, 1, 4}; Circle(3) = {4, 1, 5}; Circle(4) = {5, 1, 2};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
out[] = Extrude {0, 0, 170} { Surface{1}; };
Physical Surface("inlet", 7) = {1};
Physical Surface("outlet", 3) = {out[0]};
Physical Surface("walls", 1) = {out[2], out[3], out[4], out[5]};
Physical Volume("air", 5) = {out[1]};
)";

class GmshCylinder : public ::testing::TestWithParam<const char*> {};

TEST_P(GmshCylinder, GroupsByNameAndQuarterWaveModes) {
  const auto dir = test::scratch_dir(std::string("gmsh_cylinder_") + GetParam());
  const auto geo = dir / "cylinder.geo", msh = dir / "cylinder.msh";
  std::ofstream(geo) << kGeo;
  const std::string cmd = "gmsh -3 -v 0 -format " + std::string(GetParam()) + " -o '" + msh.string() + "' '" +
                          geo.string() + "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const TetMesh tet = read_tet_mesh(msh);
  int inlet = 0, outlet = 0, unknown = 0;
  for (int f = 0; f < tet.num_boundary_faces(); ++f) {
    inlet += tet.boundary_labels[f] == surface_label::inlet;
    outlet += tet.boundary_labels[f] == surface_label::outlet;
    unknown += tet.boundary_labels[f] == surface_label::unknown;
  }
  EXPECT_GT(inlet, 10);
  EXPECT_GT(outlet, 10);
  EXPECT_GT(unknown, 100) << "'walls' (tag 1) must not pose as the inlet";
  for (int order : {1, 2}) {
    Helmholtz3dOptions o;
    o.outlet = OutletCondition::zero;
    o.wall = WallCondition::rigid;
    const HelmholtzSystem s = build_helmholtz_system(make_acoustic_mesh(tet, {order}), o);
    EXPECT_NEAR(s.matrices.inlet_area / (std::numbers::pi * 0.015 * 0.015), 1.0, 0.02);
    ModalOptions mo;
    mo.count = 3;
    const ModalResult r = compute_modes(s, mo);
    for (int n = 1; n <= 3; ++n)
      EXPECT_NEAR(r.frequency[static_cast<size_t>(n - 1)] / ((2 * n - 1) * o.air.c / (4 * 0.17)), 1.0, 0.003)
          << "order " << order << ", n = " << n;
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, GmshCylinder, ::testing::Values("msh22", "msh41"));

}  // namespace
}  // namespace vtrecon::acoustics
