#pragma once
// The pressure magnitude on the cavity's own boundary (glottis, walls and the lip opening; a radiation domain's
// baffle and hemisphere left out) as a labelled triangle surface in mm with one |p| per vertex, for pictures of
// the field at a formant (viewer_offscreen/render_surface_field.hpp). Quadratic faces are drawn by their corners.
#include <Eigen/Core>
#include <vector>

#include <vtrecon/acoustics/acoustic_mesh.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon::acoustics {

struct WallPressure {
  TriMesh surface;            // mm; labels = the input mesh's surface labels (labels.hpp)
  std::vector<double> abs_p;  // |p| per surface vertex, Pa per m^3/s of glottal volume velocity
};

// RunError when p does not have one value per mesh node.
WallPressure wall_pressure(const AcousticMesh& mesh, const Eigen::VectorXcd& p);

}  // namespace vtrecon::acoustics
