#pragma once
// Mesh certification: topology, orientation, self-intersections and triangle quality of a TriMesh.
// One reusable function for the library (reconstructed surfaces are checked, not assumed) and `vtrecon check`.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct CheckOptions {
  bool self_intersections = true;   // the most expensive test (CGAL box intersection + exact predicates)
  // A triangle is degenerate when two corners coincide (same index or position) or its points are collinear
  // (exact predicate); additionally when twice its area <= degenerate_tolerance * (longest edge)^2.
  double degenerate_tolerance = 1e-12;
};

struct QualityStats {
  double min = 0, median = 0, max = 0;
};

struct MeshCheck {
  int vertices = 0, faces = 0;
  int unreferenced_vertices = 0;       // vertices no face uses
  int components = 0;                  // connected components (faces linked through shared vertices)
  int boundary_edges = 0;              // edges used by exactly one face
  int boundary_loops = 0;              // connected chains of boundary edges
  int non_manifold_edges = 0;          // edges used by more than two faces
  int non_manifold_vertices = 0;       // vertices whose faces form more than one fan (pinch points)
  int inconsistent_edges = 0;          // two-face edges traversed in the same direction by both faces
  bool closed = false;                 // faces > 0 and no boundary edges (see manifold for the rest)
  bool manifold = false;               // no non-manifold edges or vertices
  bool oriented = false;               // no inconsistent edges (orientation consistent across every edge)
  bool outward = false;                // closed, oriented and enclosing a positive volume
  int self_intersections = -1;         // intersecting face pairs (not merely sharing a vertex/edge); -1 = not run
  int degenerate_faces = 0;
  double volume = 0;                   // signed enclosed volume, mm^3 (meaningful when closed)
  double area = 0;                     // surface area, mm^2
  QualityStats min_angle_deg;          // per-triangle minimum angle over non-degenerate faces, degrees
  QualityStats aspect_ratio;           // longest edge * perimeter / (4 sqrt(3) area): 1 for equilateral
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero(), bbox_max = Eigen::Vector3d::Zero();

  // Closed, manifold, oriented, outward, checked free of self-intersections and degenerate faces.
  bool certified() const;
  // Names of the failed criteria of certified(), e.g. "open (12 boundary edges)"; empty when certified.
  std::vector<std::string> problems() const;
};

MeshCheck check_mesh(const TriMesh& mesh, const CheckOptions& options = {});

nlohmann::json to_json(const MeshCheck& check);

}  // namespace vtrecon
