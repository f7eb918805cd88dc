#pragma once
// Vertex welding: merges vertices at the same position (or within a tolerance) and re-indexes the faces.
// Triangle soups (STL) need it before any topology is meaningful: a cube must come back with 8 vertices.
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct WeldOptions {
  double tolerance_mm = 0.0;           // 0: merge bit-identical positions only (-0 and +0 count as equal)
  bool remove_collapsed_faces = true;  // drop faces whose corners were merged into fewer than 3 vertices
  bool remove_unreferenced = true;     // drop vertices no face uses
};

struct WeldResult {
  TriMesh mesh;
  int merged_vertices = 0;     // input vertices that were merged into another one
  int collapsed_faces = 0;     // faces removed because two of their corners became one vertex
  int unreferenced_vertices = 0;  // vertices removed because no face used them
};

// Labels and name are carried over (labels of removed faces dropped). With a tolerance, vertices are merged
// greedily onto the first vertex (in input order) within the tolerance, so chains longer than the tolerance
// do not collapse into one point.
WeldResult weld_vertices(const TriMesh& mesh, const WeldOptions& options = {});

}  // namespace vtrecon
