#pragma once
// Whether a mesh bounds a volume edge-wise: the test a reference must pass before volumes are measured with it.
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

// True when the mesh has faces and every edge is shared by exactly two faces (check_mesh: closed and no
// non-manifold edges; self-intersections are not tested). An open reference tube fails: it has no area in its
// planes, so volumes by sections cannot be compared with it.
bool is_closed_manifold(const TriMesh& mesh);

}  // namespace vtrecon
