#pragma once
// A closed labelled surface meshed with tetrahedra (tetrahedralize.hpp) and written in the formats solvers read
// (write_tet_mesh_files.hpp), with the record of what was done: what `vtrecon reconstruct --volume` writes.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <vtrecon/mesh/tetrahedralize.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct VolumeMeshFiles {
  long tetrahedra = 0;
  double seconds = 0;  // wall-clock time of the meshing (not of the writing)
  // {"files": the names written, "quality": tet_quality, "options", "diagnostics", "seconds"}
  nlohmann::json report;
};

// Meshes `surface` with `options` and writes dir/<stem>.msh plus one file per entry of `formats` (msh22, vtu,
// mesh, tetgen). RunError when meshing fails, InputError for an unknown format.
VolumeMeshFiles tetrahedralize_to_files(const TriMesh& surface, const VolumeMeshOptions& options,
                                        const std::filesystem::path& dir, const std::string& stem,
                                        const std::vector<std::string>& formats,
                                        const std::function<void(double)>& progress = {});

}  // namespace vtrecon
