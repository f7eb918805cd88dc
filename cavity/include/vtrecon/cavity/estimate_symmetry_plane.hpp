#pragma once
// The mid-sagittal plane of a head from its articulators: heads are bilaterally symmetric, and the plane through the
// glottis and lip landmarks about which the articulators are most nearly mirror images of themselves is the one the
// tract's midline lies in. Used by the automatic midline (estimate_midline.hpp).
#include <Eigen/Core>

#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

struct SymmetryPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();  // unit; the plane passes through landmarks.glottis
  double mean_error = 0.0;   // mm: mean distance from mirrored sample vertices to the scene's surfaces
  double median_error = 0.0; // mm
  int samples = 0;
};
// The plane through the glottis and lips whose mirror image of the articulators' vertices (up to `samples` of them)
// lies closest to the articulators: a search over the rotation about the glottis-lips axis, 2 degrees then 0.1.
SymmetryPlane estimate_symmetry_plane(const EmbreeScene& scene, const Landmarks& landmarks, int samples = 1000);

}  // namespace vtrecon
