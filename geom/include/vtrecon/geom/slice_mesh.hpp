#pragma once
// Cutting meshes by a plane: every triangle crossing the plane gives one segment, segments of one articulator are
// chained into polylines (closed where the mesh is closed, open where it has a border, e.g. an open pharynx sheet),
// in the plane's 2D frame, labelled with the articulator index. The result is the PlaneSlice of plane_slice.hpp,
// which the boundary-detection methods consume.
//
// Robust to vertices exactly on the plane: a vertex with signed distance 0 counts as being on the positive side
// (symbolic perturbation: the plane is cut at offset -epsilon), so every triangle gives 0 or exactly 1 segment,
// segment ends are identified by mesh edge (not by coordinates) and chains close exactly, whatever the coordinates.
// A triangle lying in the plane gives no segment; a vertex touching the plane from the positive side gives none.
//
// Orientation: for an outward-oriented closed mesh every closed chain runs counter-clockwise around the material
// in plane coordinates (material on the left, (u, v, normal) right-handed), holes of the material clockwise.
#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/geom/plane.hpp>
#include <vtrecon/geom/plane_slice.hpp>

namespace vtrecon {

struct SliceDiagnostics {
  int triangles_tested = 0;  // triangles whose crossing was evaluated (near the plane when slicing a scene)
  int segments = 0;          // triangles crossing the plane: one segment each (zero-length through a vertex)
  int closed_chains = 0, open_chains = 0;
  int branch_points = 0;     // mesh edges shared by more than two crossed triangles (non-manifold input)
  int joined_ends = 0;       // open-chain ends joined because they coincide (unwelded duplicate vertices)
  double seconds = 0.0;
};

struct SliceResult {
  PlaneSlice slice;
  SliceDiagnostics diagnostics;
};

struct SliceOptions {
  // Open-chain ends closer than this (mm) are joined: meshes that were not welded give coincident but distinct
  // vertices, hence chains broken where they should not be. 0 disables the joining.
  double join_tolerance = 1e-9;
  // Chains shorter than this many segments after removing zero-length ones are dropped (specks where the plane
  // grazes a vertex). 1 keeps everything.
  int min_segments = 1;
};

// Cuts one mesh (checks every triangle: O(triangles)). `articulator` labels the chains.
SliceResult slice_mesh(const MeshView& mesh, const Plane& plane, int articulator = 0, const SliceOptions& options = {});

// Cuts every geometry of the scene; only the triangles EmbreeScene::triangles_near_plane returns are looked at, so
// the cost grows with the triangles near the plane. Chains carry the geometry id (== articulator index).
SliceResult slice_scene(const EmbreeScene& scene, const Plane& plane, const SliceOptions& options = {});

}  // namespace vtrecon
