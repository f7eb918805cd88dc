#pragma once
// Off-screen rendering of triangle meshes, planes and 3D polylines to an RGB image with OSMesa (Mesa's software
// OpenGL: no display, no GPU). Fixed-function lighting (see palette.hpp, namespace lighting), supersampling
// antialiasing (render at k times the size, box-filter down in integer arithmetic), transparency by back-to-front
// sorted triangles. Deterministic: the same input gives the same pixels on the same machine.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include <vtrecon/geom/plane.hpp>
#include <vtrecon/mesh/trimesh.hpp>
#include <vtrecon/viewer_offscreen/camera.hpp>
#include <vtrecon/viewer_offscreen/image.hpp>
#include <vtrecon/viewer_offscreen/palette.hpp>

namespace vtrecon {

struct MeshDraw {
  const TriMesh* mesh = nullptr;   // not owned; must outlive the render call
  Rgb color = palette::cavity;
  double opacity = 1.0;            // 1 = opaque; (0, 1) = blended, drawn after all opaque geometry
  std::vector<Rgb> face_colors;    // empty, or one colour per face (overrides `color`)
  double crease_deg = 50.0;        // normals are smoothed across edges whose dihedral angle is below this
};

// A rectangle of a plane, centred at plane.origin, spanning +-half_u along plane.u and +-half_v along plane.v.
struct PlaneDraw {
  Plane plane;
  double half_u = 20.0, half_v = 20.0;  // mm
  Rgb color = palette::plane;
  double opacity = 0.25;
  bool outline = true;                  // also draw the rectangle's border (opaque, 1 px at output scale)
};

struct LineDraw {
  std::vector<Eigen::Vector3d> points;  // mm
  bool closed = false;
  Rgb color = palette::outline;
  double width_px = 2.0;                // at output resolution
};

struct RenderInput {
  std::vector<MeshDraw> meshes;
  std::vector<PlaneDraw> planes;
  std::vector<LineDraw> lines;
  // The box the clip distances are chosen from when the camera leaves them at 0 (empty: the box of all geometry).
  Eigen::AlignedBox3d bounds() const;
};

struct RenderOptions {
  int width = 1600, height = 1200;  // output pixels, 1..kMaxImageSide
  int supersample = 3;              // k: rendered at k*width x k*height; reduced (never below 1) to stay within
                                    // OSMesa's 16384 px limit and ~256 MB of frame buffer
  Rgb background = palette::background;
};

struct RenderResult {
  Image image;
  int supersample_used = 1;
  long triangles = 0;                 // triangles drawn (meshes and plane quads)
  std::string renderer;               // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  double seconds = 0.0;
};

// Owns one OSMesa context; reuse one renderer for the frames of a sequence. Not thread-safe: one renderer per thread.
class OffscreenRenderer {
 public:
  OffscreenRenderer();  // RunError when OSMesa cannot create a context
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // InputError for a bad size, a bad camera, a null mesh, an index out of range or a non-finite vertex.
  RenderResult render(const RenderInput& input, const Camera& camera, const RenderOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot convenience: a fresh context per call.
RenderResult render_meshes(const RenderInput& input, const Camera& camera, const RenderOptions& options);

}  // namespace vtrecon
