#pragma once
// The anatomical frame of a tract surface from its two openings, for pictures of meshes that carry no landmarks
// (a tetrahedral cavity's boundary, whatever axes the mesh was made in).
#include <vtrecon/mesh/trimesh.hpp>
#include <vtrecon/viewer_offscreen/camera.hpp>

namespace vtrecon {

// `surface` labelled as in labels.hpp, faces wound outward. Superior is against the glottis cap's (inlet) outward
// normal (the area-weighted sum of its faces' normals); anterior is along the lip cap's (outlet) outward normal made
// orthogonal to superior; left = superior x anterior. Falls back to the documented scene convention (a
// default-constructed AnatomicalFrame, from_landmarks = false) when the surface has no labels, either cap is
// missing or has zero area, or the two caps are so nearly parallel that less than a tenth of the lip normal is left
// after removing its superior part.
AnatomicalFrame tract_frame_from_openings(const TriMesh& surface);

}  // namespace vtrecon
