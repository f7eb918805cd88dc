#pragma once
// The labelled cross-section of a scene by one plane: what slicing produces and what the 2D boundary-detection
// methods (GB, CF, GC) consume. Shared contract between geom/slice_mesh.hpp and cavity/detect_boundary_*.hpp.
#include <Eigen/Core>
#include <vector>

#include <vtrecon/geom/plane.hpp>

namespace vtrecon {

// One chain of cut segments of a single articulator, in plane coordinates (mm). A closed chain repeats no point:
// the last point connects to the first. Open chains come from open input meshes (e.g. a pharynx sheet) or from a
// mesh that is cut where it has holes.
struct SlicePolyline {
  std::vector<Eigen::Vector2d> points;
  bool closed = false;
  int articulator = -1;  // articulator index in scene order (== EmbreeScene geometry id)
};

struct PlaneSlice {
  Plane plane;
  std::vector<SlicePolyline> chains;
};

}  // namespace vtrecon
