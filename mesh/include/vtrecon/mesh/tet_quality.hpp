#pragma once
// Quality measures of a tetrahedral mesh, the numbers a solver user looks at before trusting a mesh:
// radius-edge ratio, dihedral angles, aspect ratio, slivers, inverted elements, volume, boundary faces per label.
#include <map>
#include <nlohmann/json.hpp>

#include <vtrecon/mesh/tet_mesh.hpp>

namespace vtrecon {

struct TetQualityOptions {
  double sliver_angle_deg = 10.0;  // a tetrahedron whose smallest dihedral angle is below this is a sliver
};

struct TetQuality {
  int nodes = 0, tets = 0, boundary_faces = 0;
  double volume_mm3 = 0;              // sum of signed tetrahedron volumes
  // Circumradius / shortest edge: sqrt(6)/4 ~ 0.612 for the regular tetrahedron, unbounded for slivers.
  double radius_edge_median = 0, radius_edge_p99 = 0, radius_edge_max = 0;
  // Smallest dihedral angle of each tetrahedron, summarised over the mesh (regular: 70.53 degrees).
  double min_dihedral_min_deg = 0, min_dihedral_p1_deg = 0, min_dihedral_median_deg = 0;
  // Largest dihedral angle of each tetrahedron, summarised over the mesh.
  double max_dihedral_median_deg = 0, max_dihedral_p99_deg = 0, max_dihedral_max_deg = 0;
  // Longest edge / (2 sqrt(6) inradius): 1 for the regular tetrahedron.
  double aspect_ratio_median = 0, aspect_ratio_p99 = 0, aspect_ratio_max = 0;
  int slivers = 0;                    // smallest dihedral below TetQualityOptions::sliver_angle_deg
  int inverted = 0;                   // signed volume <= 0 (includes degenerate elements)
  double sliver_angle_deg = 10.0;
  std::map<int, int> boundary_faces_per_label;   // label (labels.hpp) -> boundary triangles
  std::map<int, double> boundary_area_per_label; // label -> mm^2
  std::map<int, int> tets_per_subdomain;
};

// Throws InputError when an index is out of range or a coordinate is not finite.
TetQuality tet_quality(const TetMesh& mesh, const TetQualityOptions& options = {});

// Labels are written by name (surface_label_name) with their numeric value.
nlohmann::json to_json(const TetQuality& quality);

}  // namespace vtrecon
