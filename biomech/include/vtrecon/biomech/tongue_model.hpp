#pragma once
// The muscle-driven hex FEM tongue of the ArtiSynth BadinJawHyoidTongue model, loaded into the Badin scene frame:
// hex mesh (tongue.node/.elem, via read_fem), rest posture (tongue_rest_il01.txt, mm), muscle element sets
// (CreateMuscles.mac), fibres (Fibers.mac), maximum forces (MuscleMaxForce.txt), jaw and hyoid attachment nodes,
// and the surface of the scene's tongue.obj (its triangles over the FEM nodes).
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

// Where the model's files are. Relative names are taken inside `directory`.
struct TongueModelFiles {
  std::filesystem::path directory;                  // e.g. ../shared/meshes/artisynth-fem
  std::string nodes = "tongue.node", elements = "tongue.elem";
  std::string rest = "tongue_rest_il01.txt";        // rest posture in the scene frame, mm; extra rows = fixed points
  std::string element_sets = "CreateMuscles.mac", fibres = "Fibers.mac", max_forces = "MuscleMaxForce.txt";
  std::string jaw_attachments = "jawAttachmentsStephanie.txt", hyoid_attachments = "hyoidAttachmentsPartial.txt";
  std::filesystem::path surface;                    // the scene's tongue mesh (e.g. artisynth-badin/tongue.obj)
};

struct TongueModelOptions {
  // Largest distance (mm) between a surface vertex and its FEM node: the surface must be made of the nodes.
  // 1e-5 mm: the files agree to 1e-6 mm (README); larger means a different posture.
  double surface_match_tolerance_mm = 1e-5;
};

// One muscle (one side of a paired muscle, or an unpaired one).
struct TongueMuscle {
  std::string name;                      // as in CreateMuscles.mac, e.g. "GGP_L", "SL"
  std::string group;                     // name without the _L/_R suffix, e.g. "GGP"
  std::vector<int> elements;             // 0-based hexahedron indices (the muscle's stiffening region)
  // Fibres as point lists: index >= 0 is a node; index < 0 is fixed point (-1 - index) of TongueModel::fixed_points.
  std::vector<std::vector<int>> fibres;
  double max_force = 0;                  // N for this muscle: the group's maximum, halved for a paired muscle
  double fibre_tension = 0;              // N per fibre at full activation: max_force / number of fibres
};

struct TongueModel {
  MatrixX3d rest;                          // n x 3 rest node positions in the scene frame, mm
  std::vector<std::array<int, 8>> hexes;   // 0-based, reordered to positive volume (ANSYS order)
  int reordered_hexes = 0;                 // hexahedra whose node order was flipped
  double min_rest_jacobian = 0;            // smallest det(dX/dxi) over all Gauss points, mm^3 (> 0)
  std::vector<TongueMuscle> muscles;
  std::vector<int> jaw_nodes, hyoid_nodes; // 0-based node indices
  std::vector<Eigen::Vector3d> fixed_points;  // styloid points, mm
  TriMesh surface;                          // the scene's tongue mesh, vertex order as in its file
  std::vector<int> surface_nodes;           // surface vertex v is node surface_nodes[v]
  double surface_match_error = 0;           // mm, largest |vertex - node|
};

// Loads and checks everything. InputError (file and line) for malformed files, unknown node or element ids,
// attachment indices out of range, a muscle without element set or fibres, a surface vertex with no node.
TongueModel load_tongue_model(const TongueModelFiles& files, const TongueModelOptions& options = {});

// Reorders hexahedra (bottom and top faces swapped) whose centre Jacobian is negative; returns how many.
int orient_hexahedra(const MatrixX3d& nodes, std::vector<std::array<int, 8>>& hexes);

// The surface mesh at node positions x (same triangles as TongueModel::surface).
TriMesh tongue_surface(const TongueModel& model, const MatrixX3d& x);

}  // namespace vtrecon
