#pragma once
// Self-intersection test of a triangle mesh: pairs of faces that intersect other than by sharing a vertex or an
// edge (a shared edge counts when the two faces fold onto each other). The predicates of CGAL
// Polygon_mesh_processing::self_intersections, applied to the triangle soup, so that open, non-manifold and
// badly oriented meshes can be tested too (a CGAL halfedge structure cannot hold them).
#include <utility>
#include <vector>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

// Face pairs (i < j), sorted. Faces marked in skip (size F.rows(), nonzero = skip) and faces whose corners are
// exactly collinear are left out (they are reported as degenerate by check_mesh instead).
std::vector<std::pair<int, int>> find_self_intersections(const TriMesh& mesh,
                                                         const std::vector<char>* skip = nullptr);

}  // namespace vtrecon
