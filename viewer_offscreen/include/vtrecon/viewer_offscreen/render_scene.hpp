#pragma once
// Turns a scene (articulators by role), an optional cavity surface, slicing planes and sections into what the
// renderer draws, with the documented palette; plus the standard views fitted to the scene.
#include <span>
#include <vector>

#include <vtrecon/cavity/section.hpp>
#include <vtrecon/mesh/scene.hpp>
#include <vtrecon/viewer_offscreen/camera.hpp>
#include <vtrecon/viewer_offscreen/render_meshes.hpp>

namespace vtrecon {

struct SceneStyle {
  bool articulators = true;           // false: the cavity alone
  double articulator_opacity = 1.0;   // < 1 to see the cavity through the tissue
  bool cavity_labels = true;          // colour cavity faces by label: bridge, inlet, outlet in their palette colours
  double cavity_opacity = 1.0;
  double plane_opacity = 0.2;
  double section_line_px = 2.0;
};

// Articulator meshes (role colours), then the cavity, then planes (rectangles sized to the section they carry, or to
// the scene when a plane has no section) and the outlines of each section's polygons in 3D.
// The scene, cavity, planes and sections are referenced, not copied: they must outlive the returned input.
RenderInput scene_render_input(const Scene& scene, const TriMesh* cavity, std::span<const Plane> planes,
                               std::span<const Section> sections, const SceneStyle& style = {});

// Bounding box of everything a scene_render_input would draw (articulators and cavity). Empty box when nothing.
Eigen::AlignedBox3d scene_bounds(const Scene& scene, const TriMesh* cavity);

}  // namespace vtrecon
