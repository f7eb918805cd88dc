#pragma once
// Reads a tetrahedral mesh back from Gmsh MSH 4.1 or 2.2 (ASCII), e.g. for `vtrecon quality`: nodes, 4-node
// tetrahedra (physical tag -> subdomain) and 3-node triangles (physical tag -> boundary label; the tag
// kUnknownPhysicalTag maps back to the unknown label). Other element types are skipped.
// With a $PhysicalNames section (MSH 2.2 and 4.1) triangle groups are recognised by name: "inlet", "outlet",
// "bridge", "cap", "wall_<k>" map to those labels whatever their tag numbers; any other named group -> unknown.
#include <filesystem>

#include <vtrecon/mesh/tet_mesh.hpp>

namespace vtrecon {

// Throws InputError naming the file and the offending section/line when the file is missing, binary,
// of another version, truncated or inconsistent (a node tag an element uses is not defined).
TetMesh read_tet_mesh(const std::filesystem::path& file);

}  // namespace vtrecon
