// Uses VTRecon::mesh (check_mesh on a tetrahedron, exact volume 1/6 mm^3) and VTRecon::cavity (a name lookup).
#include <cstdio>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/mesh/check.hpp>

int main() {
  vtrecon::TriMesh t;
  t.V.resize(4, 3);
  t.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  t.F.resize(4, 3);
  t.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  const vtrecon::MeshCheck c = vtrecon::check_mesh(t);
  std::printf("certified=%d volume=%.6f method=%s\n", c.certified() ? 1 : 0, c.volume,
              vtrecon::boundary_method_name(vtrecon::BoundaryMethod::gc).c_str());
  return c.certified() ? 0 : 1;
}
