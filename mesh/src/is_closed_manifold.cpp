#include <vtrecon/mesh/is_closed_manifold.hpp>

#include <vtrecon/mesh/check.hpp>

namespace vtrecon {

bool is_closed_manifold(const TriMesh& mesh) {
  CheckOptions options;
  options.self_intersections = false;
  const MeshCheck c = check_mesh(mesh, options);
  return c.closed && c.non_manifold_edges == 0;
}

}  // namespace vtrecon
