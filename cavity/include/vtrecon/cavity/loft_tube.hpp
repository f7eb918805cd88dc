#pragma once
// Tube lofting (thesis 8.2, first method): one contour per plane, every contour resampled to the same N
// vertices, strips between consecutive contours, flat caps at the glottis (inlet) and the lips (outlet).
// The face list depends only on (number of sections, N) -- unless a cap has to fall back to a Delaunay
// triangulation, which the diagnostics say -- so every frame of a sequence yields the same connectivity with
// moved vertices, and solvers can move a mesh instead of remeshing.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <vtrecon/cavity/section.hpp>
#include <vtrecon/mesh/check.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct TubeLoftOptions {
  int samples = 96;  // N: vertices per contour (>= 8)
  // Vertex 0 of every contour where the contour crosses this plane (e.g. the mid-sagittal plane y = 0: origin
  // (0,0,0), normal (0,1,0)); of the crossings, the one nearest to vertex 0 of the previous section, and on the
  // first section the one farthest along `start_side`. Unset: start points minimise the twist between sections.
  std::optional<Plane> start_plane;
  Eigen::Vector3d start_side = Eigen::Vector3d::UnitZ();
  // Vertex 0 of every contour nearest to where this line (point, direction) crosses the section plane.
  // Takes precedence over start_plane when both are set.
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> start_line;
  bool certify = true;  // run certify_surface on the result (throws RunError when it fails)
};

struct TubeLoftDiagnostics {
  int sections = 0, samples = 0;
  int dropped_polygons = 0;       // sections with several polygons keep the largest (the main tract)
  int dropped_holes = 0;          // holes cannot be represented by a tube
  bool fixed_caps = true;         // both caps used the fixed strip pattern (connectivity depends on (sections, N))
  double max_twist_deg = 0.0;     // largest rotation of vertex 0 about the section centroid between sections
  std::vector<std::string> warnings;
  double seconds = 0.0;
};

struct TubeLoftResult {
  TriMesh mesh;               // labelled: inlet, outlet, wall_k / bridge from the contour edge labels
  MeshCheck check;            // filled when options.certify
  TubeLoftDiagnostics diagnostics;
};

// Sections in order from the glottis to the lips, planes roughly parallel and not crossing inside the cavity.
// Throws InputError for fewer than two sections, empty sections, contours with fewer than 3 distinct vertices,
// non-finite coordinates, edge-label arrays of the wrong length, or sections not ordered along their normals;
// RunError when certification fails.
TubeLoftResult loft_tube(std::span<const Section> sections, const TubeLoftOptions& options = {});

nlohmann::json to_json(const TubeLoftDiagnostics& diagnostics);

}  // namespace vtrecon
