#pragma once
// Internal to biomech/: the CGAL corefinement booleans the phantom needs (kept in one translation unit).
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon::detail {

enum class BooleanOp { union_, difference, intersection };

// Exact-predicate corefinement of two closed, oriented, self-intersection-free meshes. Throws RunError naming
// `what` when CGAL refuses the input or cannot produce a closed result.
TriMesh mesh_boolean(const TriMesh& a, const TriMesh& b, BooleanOp op, const char* what);

}  // namespace vtrecon::detail
