#pragma once
// A scalar field on a triangle surface as a picture: each face coloured by the mean of its vertices' values through
// a perceptually uniform colour map (viridis: dark blue = low, yellow = high; readable in greyscale and under the
// common colour-vision deficiencies), rendered off-screen (render_meshes.hpp), with a vertical colour bar (ticks,
// unit label) on the right and a title. Used for |p| on the cavity wall at each formant (`vtrecon acoustics3d`).
#include <limits>
#include <string>
#include <vector>

#include <vtrecon/mesh/trimesh.hpp>
#include <vtrecon/viewer_offscreen/camera.hpp>
#include <vtrecon/viewer_offscreen/image.hpp>

namespace vtrecon {

// The viridis colour map (matplotlib's, sampled at 9 anchors and interpolated linearly), t clamped to [0, 1].
Rgb viridis(double t);

struct SurfaceFieldOptions {
  ViewPreset view = ViewPreset::lateral;  // the anatomical lateral view: a vocal tract's length is in the image
  AnatomicalFrame frame;                  // the documented scene convention unless the caller has landmarks
  int width = 1400, height = 1000;        // output pixels, colour bar included
  std::string title;                      // stamped top-left ("" = none)
  std::string unit;                       // the colour bar's label, e.g. "|p| (Pa per m^3/s)"
  // Colour range; NaN = the field's minimum / maximum.
  double value_min = std::numeric_limits<double>::quiet_NaN();
  double value_max = std::numeric_limits<double>::quiet_NaN();
};

struct SurfaceFieldImage {
  Image image;
  double value_min = 0, value_max = 0;  // the range the colours span
};

// InputError when the values are not one per vertex, a value is not finite, or the surface has no faces.
SurfaceFieldImage render_surface_field(const TriMesh& surface, const std::vector<double>& vertex_values,
                                       const SurfaceFieldOptions& options = {});

}  // namespace vtrecon
