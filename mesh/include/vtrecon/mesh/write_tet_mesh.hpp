#pragma once
// Tetrahedral-mesh exports that other solvers read, with the boundary labels as each format names them:
//   .msh        Gmsh MSH 4.1 (default) or 2.2: physical groups named by surface_label_name ("inlet", "wall_0")
//   .vtu        VTK XML unstructured grid, ASCII or appended base64: cell data "subdomain" and "label"
//   .mesh       MEDIT: references on triangles and tetrahedra, every boundary facet written once
//   .node       TetGen .node/.ele/.face beside each other: region attribute per tetrahedron, boundary markers
//   .stl .obj .ply  the labelled boundary surface only (through save_mesh)
// Every file is written to "<file>.tmp" and renamed, so a failed export leaves no half-written file.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <vtrecon/mesh/tet_mesh.hpp>

namespace vtrecon {

enum class TetMeshFormat { msh41, msh22, vtu_ascii, vtu_base64, medit, tetgen, surface };

// Gmsh physical tags: a boundary group's tag is its label (labels.hpp) when > 0; the unknown label (0) becomes
// this tag, because Gmsh requires positive tags. Volume groups are tagged by subdomain id.
inline constexpr int kUnknownPhysicalTag = 999;

// A per-node vector field (e.g. the displacement of a deforming mesh, mm), one row per node.
struct NodeVectorField {
  std::string name;  // e.g. "displacement_mm"
  MatrixX3d values;
};

struct WriteTetMeshOptions {
  std::optional<TetMeshFormat> format;  // empty: by extension (.msh -> MSH 4.1, .vtu -> appended base64)
  // Written as VTU PointData (Float64, 3 components); other formats ignore them. Each needs one row per node
  // (InputError otherwise).
  std::vector<NodeVectorField> point_vectors;
};

// Throws InputError for an unknown extension, a format that does not match the extension, or an invalid mesh
// (index out of range, non-finite node, label count mismatch); RunError when a file cannot be written.
void write_tet_mesh(const TetMesh& mesh, const std::filesystem::path& file, const WriteTetMeshOptions& options = {});

// Format chosen for a path by its extension; throws InputError naming the path for an unknown extension.
TetMeshFormat tet_mesh_format_for(const std::filesystem::path& file);

// "msh41", "msh22", "vtu", "vtu-ascii", "medit", "tetgen", "surface"; and back (throws InputError).
std::string tet_mesh_format_name(TetMeshFormat format);
TetMeshFormat tet_mesh_format_from_name(const std::string& name);

// Physical group name of a subdomain: "cavity" for 1, "subdomain_<id>" otherwise.
std::string subdomain_name(int subdomain);

}  // namespace vtrecon
