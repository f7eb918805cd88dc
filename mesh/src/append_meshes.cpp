#include <vtrecon/mesh/append_meshes.hpp>

namespace vtrecon {

TriMesh append_meshes(const std::vector<const TriMesh*>& meshes, const std::string& name) {
  Eigen::Index nv = 0, nf = 0;
  for (const TriMesh* m : meshes) nv += m->num_vertices(), nf += m->num_faces();
  TriMesh out;
  out.name = name;
  if (nf == 0) return out;
  out.V.resize(nv, 3);
  out.F.resize(nf, 3);
  out.labels.resize(nf);
  Eigen::Index v0 = 0, f0 = 0;
  for (const TriMesh* m : meshes) {
    const Eigen::Index mv = m->num_vertices(), mf = m->num_faces();
    out.V.middleRows(v0, mv) = m->V;
    for (Eigen::Index f = 0; f < mf; ++f) {
      out.F.row(f0 + f) = m->F.row(f).array() + static_cast<int>(v0);
      out.labels(f0 + f) = m->has_labels() ? m->labels(f) : 0;
    }
    v0 += mv;
    f0 += mf;
  }
  return out;
}

}  // namespace vtrecon
