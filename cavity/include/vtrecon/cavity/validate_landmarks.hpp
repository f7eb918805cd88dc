#pragma once
// The glottis and lip landmarks before any slicing: a landmark inside an articulator, or landmarks farther apart
// than the scene is large (metres declared as millimetres, a typo in a coordinate), would give a run that fails far
// from its cause. Throws InputError with one line naming the scene file, the landmark and what was found.
#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

// A point is inside articulator k when at least `inside_rays` of 14 rays (the 6 axis and 8 diagonal directions)
// hit, each first hitting the back face of articulator k (outward meshes: the ray leaves the tissue). An open sheet
// behind the point lets some rays escape, so it never counts as containing it.
void validate_landmarks(const Scene& scene, const EmbreeScene& bvh, int inside_rays = 13);

}  // namespace vtrecon
