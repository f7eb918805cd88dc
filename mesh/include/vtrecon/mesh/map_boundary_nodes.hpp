#pragma once
// Where each boundary node of a tetrahedral mesh sits on a triangle surface: the nearest surface triangle and the
// barycentric coordinates of the nearest point on it. With the map, the nodes follow any surface of the same
// connectivity (a moving tract lofted with a fixed plane count): node = sum_i b_i V'(face_i), exactly on the new
// surface's triangle.
#include <vector>

#include <vtrecon/mesh/tet_mesh.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct BoundaryNodeMap {
  std::vector<int> nodes;         // tet nodes used by boundary triangles (ascending)
  std::vector<int> faces;         // per node: the nearest surface triangle
  MatrixX3d barycentric;          // per node: coordinates of the nearest point on that triangle (>= 0, sum 1)
  double max_distance_mm = 0;     // largest node-to-surface distance when mapped
  double mean_distance_mm = 0;
};

// InputError when the mesh has no boundary triangles or the surface no faces.
BoundaryNodeMap map_boundary_nodes(const TetMesh& mesh, const TriMesh& surface);

// The mapped points on `surface` (which must have the faces of the surface the map was made on): one row per
// map node. InputError when the surface has fewer faces than a mapped face index.
MatrixX3d mapped_positions(const BoundaryNodeMap& map, const TriMesh& surface);

}  // namespace vtrecon
