#pragma once
// Volumetric (FEM) models as people store them, and their outer surface as a closed, outward TriMesh.
//  * ArtiSynth/ANSYS: "<name>.node" (id x y z) + "<name>.elem" (8 node ids, 5 attributes, element id).
//    Hexahedra; wedges, pyramids and tetrahedra are encoded by repeated node ids.
//  * TetGen: "<name>.node" (header "n dim nattr nbm", then id x y z ...) + "<name>.ele" (header "n 4|10 nattr",
//    then id n1 n2 n3 n4 ...), 0- or 1-based as the first node id says; '#' starts a comment.
#include <array>
#include <filesystem>
#include <vector>

#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

// Cells in the ANSYS 8-node form (0-based node indices): bottom face 0-1-2-3, top face 4-5-6-7, 4 above 0.
// A tetrahedron a,b,c,d is stored as a,b,c,c,d,d,d,d; a wedge as a,b,c,c,d,e,f,f.
struct FemMesh {
  MatrixX3d nodes;                          // mm, transformed
  std::vector<std::array<int, 8>> cells;
  std::vector<long long> node_ids;          // the file's id of each node row
  std::vector<long long> cell_ids;          // the file's id of each cell (ANSYS: last column; TetGen: first)
  int hexahedra = 0, wedges = 0, pyramids = 0, tetrahedra = 0;
};

enum class FemFormat { ansys, tetgen };

// Reads node_file plus element_file (.elem -> ANSYS, .ele -> TetGen). Throws InputError naming the file and
// line for malformed rows, unknown node ids, non-finite coordinates or cells with fewer than 4 distinct nodes.
FemMesh read_fem(const std::filesystem::path& node_file, const std::filesystem::path& element_file,
                 const LoadOptions& options = {});

struct FemSurface {
  TriMesh surface;            // outer surface: faces used by exactly one cell, triangulated, outward
  int boundary_quads = 0;     // quadrilateral boundary faces (each split into two triangles)
  int boundary_triangles = 0; // triangular boundary faces
  int used_nodes = 0;         // nodes on the surface (the surface's vertices, in node order)
};

// Boundary faces of the cells (faces whose node set appears in exactly one cell), each oriented away from its
// own cell's centroid, so element node-ordering conventions do not matter; quads are split along the shorter
// diagonal. Throws RunError when the result encloses a negative volume (inverted input).
FemSurface extract_fem_surface(const FemMesh& fem);

// read_fem + extract_fem_surface; the element file is "<node_file stem>.elem" or ".ele", whichever exists.
TriMesh load_fem_surface(const std::filesystem::path& node_file, const LoadOptions& options = {});

}  // namespace vtrecon
