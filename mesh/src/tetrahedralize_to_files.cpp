#include <vtrecon/mesh/tetrahedralize_to_files.hpp>

#include <chrono>
#include <vtrecon/mesh/tet_quality.hpp>
#include <vtrecon/mesh/write_tet_mesh_files.hpp>

namespace vtrecon {

VolumeMeshFiles tetrahedralize_to_files(const TriMesh& surface, const VolumeMeshOptions& options,
                                        const std::filesystem::path& dir, const std::string& stem,
                                        const std::vector<std::string>& formats,
                                        const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const VolumeMeshResult vm = tetrahedralize(surface, options, progress);
  VolumeMeshFiles files;
  files.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  files.tetrahedra = static_cast<long>(vm.mesh.T.rows());
  const nlohmann::json written = write_tet_mesh_files(vm.mesh, dir, stem, formats);
  const TetQuality q = tet_quality(vm.mesh);
  files.report = {{"files", written},
                  {"quality", to_json(q)},
                  {"options", to_json(options)},
                  {"diagnostics", to_json(vm.diagnostics)},
                  {"seconds", files.seconds}};
  return files;
}

}  // namespace vtrecon
