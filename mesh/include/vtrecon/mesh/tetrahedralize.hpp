#pragma once
// Tetrahedral meshing of a certified, labelled, closed cavity surface (CGAL Mesh_3, polyhedral domain with
// features). The curves where two surface labels meet (the glottis and lip cap rims, wall/bridge borders) are
// protected as features, so they stay sharp, and every boundary triangle of the result keeps the label of the
// surface patch it lies on.
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include <vtrecon/mesh/tet_mesh.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

// How Mesh_3 sees the surface.
//  * implicit (default): the inside of the surface, asked point by point; the boundary is found by bisection. Robust
//    to what lofted surfaces have — slivers, near-duplicate vertices, knife-edge folds, bridge strips narrower than
//    any element — and boundary triangles take the label of the nearest input face.
//  * polyhedral: the input triangles themselves (AABB intersections), one surface patch per label. Slightly truer to
//    a clean surface's label borders, but Mesh_3 can stall or fail ("already inserted") on degenerate input.
enum class VolumeDomain { implicit, polyhedral };

// Defaults target acoustics up to 10 kHz with linear elements: the wavelength at 10 kHz in warm air is ~35 mm,
// so 2.5 mm elements give ~14 elements per wavelength; facet_distance refines curved (narrow) parts further.
struct VolumeMeshOptions {
  double facet_angle_deg = 25.0;        // lower bound on boundary-facet angles (Mesh_3 guarantees termination <= 30)
  double facet_size_mm = 2.5;           // upper bound on boundary-facet Delaunay-ball radius
  double facet_distance_mm = 0.05;      // upper bound on facet-to-surface distance (approximation accuracy)
  double edge_size_mm = 2.0;            // upper bound on segment length along protected feature curves
  double cell_radius_edge_ratio = 2.0;  // upper bound on circumradius / shortest edge of a tetrahedron
  double cell_size_mm = 2.5;            // upper bound on tetrahedron circumradius
  // Borders between different labels are protected as feature curves where the surface bends there by more than
  // this (degrees): the cap rims (~90 degrees) stay sharp. Smooth borders (wall_0 | wall_1 along a seam) are not
  // protected — protecting a zigzag border of input edges forces tiny elements — yet their faces keep their labels.
  // 0 protects every label border.
  double label_border_angle_deg = 20.0;
  // Which label borders may be protected: false (default) only the rims of the inlet and outlet caps; true every
  // border between two labels. Wall/bridge borders of a reconstructed surface are not geometric features: a bridge
  // strip across a 0.5 mm gap has two borders closer together than any protecting ball may be, and protecting them
  // stalls Mesh_3 (minutes, then the vertex budget). Unprotected, their facets still take the label of the surface
  // patch they lie on.
  bool protect_all_label_borders = false;
  VolumeDomain domain = VolumeDomain::implicit;
  // Also protect edges (whatever their labels) bending by more than this (degrees); 0: none.
  double feature_angle_deg = 0.0;
  // Optimisers run with iteration limits only, never time limits, so results do not depend on the machine.
  bool odt = false;
  int odt_max_iterations = 20;
  bool lloyd = false;
  int lloyd_max_iterations = 20;
  bool perturb = true;                  // sliver perturbation (stops when no sliver can be improved)
  bool exude = true;                    // sliver exudation (stops when no sliver can be improved)
  // Targets for the smallest dihedral angle: exudation (cheap: weights only) to sliver_bound_deg, perturbation
  // (vertex moves, each re-projected onto the surface) to perturb_bound_deg. Perturbation chasing the last degree
  // costs most of the meshing time: on the default phantom 11 degrees took 18 s, 10.2 degrees 6 s, for the same
  // elements — and 10 degrees is what acoustic FEM asks. Pushing either higher trades slivers for radius-edge
  // ratios above 3 (the polyhedral domain at 12 degrees: 3.10; 11: 2.73).
  double sliver_bound_deg = 11.0;
  double perturb_bound_deg = 10.2;
  // Perturbation also counts elements whose radius-edge ratio exceeds this as bad (and never makes new ones);
  // 0 turns the guard off (CGAL's plain dihedral-angle criterion).
  double perturb_max_radius_edge = 3.0;
  // Exudation (cheap: weights only) also runs before perturbation, so that perturbation (vertex moves, each
  // surface vertex re-projected by bisection) only sees the slivers exudation could not remove; exudation runs
  // again afterwards. Off by default: the side-by-side figures are in docs/volume.md ("Meshing time").
  bool exude_before_perturb = false;
  // Bisection accuracy of the implicit domain's boundary, relative to the domain's bounding-sphere diameter: 1e-7 of
  // ~200 mm is 0.02 um. Each halving is one point-in-surface query; 1e-6 (0.2 um, still far below facet_distance_mm)
  // saves ~3 of ~23 queries per boundary point.
  double boundary_relative_error = 1e-7;
  unsigned seed = 0;                    // fixed seed of every random choice: same input, same mesh
  // Budgets that stop runaway work with a RunError naming where it stopped (docs/robustness.md):
  //  * max_vertices: refinement vertices; 0 = automatic, 10x the count the sizes ask for and at least 200000,
  //    which only a refinement that cannot terminate reaches (acute unprotected creases, nearly touching sheets);
  //  * max_feature_edges: input edges on protected feature curves. Protection places balls along every one of them
  //    and is the phase that stalls on dense label borders; the default phantom protects ~1000 edges and the
  //    Badin scene a few thousand, so 200000 leaves a factor 50 and still stops before minutes of protection.
  std::size_t max_vertices = 0;
  int max_feature_edges = 200000;
  bool check_input = true;              // refuse surfaces that check_mesh does not certify
};

struct VolumeMeshDiagnostics {
  nlohmann::json input_check;           // check_mesh report of the input surface (empty when not checked)
  std::vector<int> labels;              // distinct input surface labels (one Mesh_3 surface patch each)
  int feature_curves = 0;               // protected polylines (closed rims count once)
  int feature_edges = 0;                // input edges on protected polylines
  int refine_vertices = 0;              // triangulation vertices after refinement
  std::string odt_result, lloyd_result, perturb_result, exude_result;  // CGAL optimiser exit codes
  double seconds_refine = 0, seconds_optimise = 0;
};

struct VolumeMeshResult {
  TetMesh mesh;
  VolumeMeshDiagnostics diagnostics;
};

// Throws InputError when an option is out of range, the surface is empty, or (check_input) the surface is not
// certified — the message carries the check report; throws RunError when Mesh_3 fails (a CGAL assertion) or
// produces no tetrahedra.
// progress (optional) receives fractions in [0, 1].
VolumeMeshResult tetrahedralize(const TriMesh& surface, const VolumeMeshOptions& options = {},
                                const std::function<void(double)>& progress = {});

nlohmann::json to_json(const VolumeMeshOptions& options);
nlohmann::json to_json(const VolumeMeshDiagnostics& diagnostics);

}  // namespace vtrecon
