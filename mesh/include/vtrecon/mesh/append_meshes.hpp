#pragma once
// Several meshes as one multi-component mesh (e.g. every certified stretch of a reconstruction in one file).
#include <string>
#include <vector>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

// The vertices of `meshes` one after the other and their faces with indices shifted accordingly; face labels
// kept (0 for the faces of an unlabelled mesh). Nothing is welded: shared positions stay separate vertices. The
// result is empty when the meshes have no faces between them (then it has no labels either); it is named `name`.
TriMesh append_meshes(const std::vector<const TriMesh*>& meshes, const std::string& name);

}  // namespace vtrecon
