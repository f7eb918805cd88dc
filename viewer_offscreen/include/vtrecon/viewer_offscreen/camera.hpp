#pragma once
// Cameras for the off-screen renderer: presets with anatomical meaning fitted to a scene's bounds, or explicit.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d(0, -500, 0);  // mm
  Eigen::Vector3d target = Eigen::Vector3d::Zero();   // mm
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();      // need not be orthogonal to the view direction
  double fov_deg = 30.0;         // vertical field of view (perspective)
  bool orthographic = false;
  double ortho_height = 0.0;     // mm visible from the bottom to the top of the image (orthographic only)
  double near_mm = 0.0, far_mm = 0.0;  // clip distances; 0 = chosen from the drawn geometry's bounds
};

// lateral: mid-sagittal view from the subject's left (anterior to the image's left, superior up);
// frontal: from in front of the face; superior: from above (anterior up); posterior: from behind;
// oblique: from anterior-left-above, for a 3D impression.
enum class ViewPreset { lateral, frontal, superior, posterior, oblique };

// Throws InputError listing the accepted names when `name` is not one of them.
ViewPreset parse_view(const std::string& name);
std::string view_name(ViewPreset v);

// The subject's anatomical axes in scene coordinates: unit, orthogonal, right-handed (anterior x left = superior).
struct AnatomicalFrame {
  Eigen::Vector3d anterior = -Eigen::Vector3d::UnitX();
  Eigen::Vector3d left = -Eigen::Vector3d::UnitY();
  Eigen::Vector3d superior = Eigen::Vector3d::UnitZ();
  bool from_landmarks = false;   // false: the documented scene convention (+x posterior, +y right, +z superior)
};

// The frame from the scene's landmarks where they say something: the midline polyline (>= 3 non-collinear points)
// gives the mid-sagittal plane, hence the lateral axis; lips - glottis, taken orthogonal to the vertical, gives
// the anterior direction. Missing or degenerate landmarks fall back to the documented convention.
AnatomicalFrame anatomical_frame(const Landmarks& landmarks);

// A preset camera looking at the centre of `bounds` that fits all 8 corners of the box in the image with a margin
// (fraction of the half-size kept free on each side). `aspect` = width / height.
Camera fit_camera(ViewPreset view, const Eigen::AlignedBox3d& bounds, const AnatomicalFrame& frame, double aspect,
                  bool orthographic = false, double margin = 0.05);

// Throws InputError (naming `what`) unless eye != target, up is not parallel to the view, and fov is in (0, 170).
void check_camera(const Camera& camera, const std::string& what);

}  // namespace vtrecon
