#pragma once
// A tetrahedral mesh in several formats beside each other: <stem>.msh (Gmsh 4.1) and any of the named extras.
#include <filesystem>
#include <string>
#include <vector>

#include <vtrecon/mesh/tet_mesh.hpp>

namespace vtrecon {

// Writes dir/<stem>.msh, then one file per entry of `formats`: "msh22" -> <stem>.msh22.msh (Gmsh 2.2), "vtu" ->
// <stem>.vtu, "mesh" -> <stem>.mesh (MEDIT), "tetgen" -> <stem>.node/.ele/.face (write_tet_mesh.hpp). Returns the
// names written (the TetGen set by its .node), in that order. InputError for an unknown format name.
std::vector<std::string> write_tet_mesh_files(const TetMesh& mesh, const std::filesystem::path& dir,
                                              const std::string& stem, const std::vector<std::string>& formats);

}  // namespace vtrecon
