#include <vtrecon/mesh/write_tet_mesh_files.hpp>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/write_tet_mesh.hpp>

namespace vtrecon {

std::vector<std::string> write_tet_mesh_files(const TetMesh& mesh, const std::filesystem::path& dir,
                                              const std::string& stem, const std::vector<std::string>& formats) {
  for (const std::string& f : formats)
    if (f != "msh22" && f != "vtu" && f != "mesh" && f != "tetgen")
      throw InputError("tet mesh format \"" + f + "\"; expected msh22, vtu, mesh or tetgen");
  write_tet_mesh(mesh, dir / (stem + ".msh"));
  std::vector<std::string> written{stem + ".msh"};
  for (const std::string& f : formats) {
    const std::string ext = f == "msh22" ? "msh22.msh" : f == "tetgen" ? "node" : f;
    WriteTetMeshOptions wo;
    if (f == "msh22") wo.format = TetMeshFormat::msh22;
    write_tet_mesh(mesh, dir / (stem + "." + ext), wo);
    written.push_back(stem + "." + ext);
  }
  return written;
}

}  // namespace vtrecon
