#pragma once
// Reads a tetrahedral mesh back from Gmsh MSH 4.1 or 2.2 (ASCII), e.g. for `vtrecon quality`: nodes, 4-node
// tetrahedra (physical tag -> subdomain) and 3-node triangles (boundary labels). A triangle group named in
// $PhysicalNames takes the label of its name (surface_label_from_name: "inlet", "outlet", "wall", "wall_<k>", ...;
// other names -> unknown), so meshes gmsh or other tools wrote map by name whatever their tag numbers; an unnamed
// group keeps its tag as the label (kUnknownPhysicalTag -> unknown). Other element types are skipped.
#include <filesystem>

#include <vtrecon/mesh/tet_mesh.hpp>

namespace vtrecon {

// Throws InputError naming the file and the offending section/line when the file is missing, binary,
// of another version, truncated or inconsistent (a node tag an element uses is not defined).
TetMesh read_tet_mesh(const std::filesystem::path& file);

}  // namespace vtrecon
