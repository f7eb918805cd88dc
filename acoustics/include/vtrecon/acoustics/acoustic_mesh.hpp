#pragma once
// The finite-element mesh the 3D Helmholtz solver works on: a labelled tetrahedral mesh (mesh/tet_mesh.hpp, mm)
// converted to metres, with linear (4-node) or quadratic (10-node, isoparametric) tetrahedra and its boundary
// triangles sorted into inlet (glottis), outlet (lips) and wall.
//
// Node order of a 10-node tetrahedron (VTK_QUADRATIC_TETRA): corners 0-3, then the mid-edge nodes of edges
// (0,1), (1,2), (2,0), (0,3), (1,3), (2,3). A 6-node triangle: corners 0-2, then edges (0,1), (1,2), (2,0).
// Quadratic meshes made here have straight edges (mid-edge nodes at edge midpoints); a caller may move mid-edge
// nodes onto a curved boundary (the element maps are isoparametric).
#include <Eigen/Core>
#include <string>
#include <vector>

#include <vtrecon/mesh/tet_mesh.hpp>

namespace vtrecon::acoustics {

// baffle_plane and far_field exist only on meshes with a radiation domain (build_radiation_domain.hpp): the rigid
// baffle around the lips and the hemisphere carrying the absorbing boundary condition.
enum class BoundaryGroup { inlet = 0, outlet = 1, wall = 2, baffle_plane = 3, far_field = 4 };

// Boundary labels of a radiation domain's faces in a TetMesh (negative: never a surface label of labels.hpp).
inline constexpr int radiation_baffle_label = -2;
inline constexpr int radiation_far_label = -3;

struct AcousticMesh {
  Eigen::MatrixX3d nodes;       // m (used nodes only)
  Eigen::MatrixXi elements;     // m x 4 or m x 10 node indices
  Eigen::MatrixXi faces;        // k x 3 or k x 6 boundary triangles
  std::vector<BoundaryGroup> face_group;  // per face
  Eigen::VectorXi face_label;   // per face, the surface label of the input mesh (labels.hpp)
  int order = 1;                // 1 linear, 2 quadratic
  std::string name;             // for messages
  int radiation_first_element = -1;  // elements from here on are a radiation domain's (-1: none)
  double far_radius = 0.0;           // m, radius of the far_field hemisphere (radiation domain only)

  int num_nodes() const { return static_cast<int>(nodes.rows()); }
  int num_elements() const { return static_cast<int>(elements.rows()); }
  int num_faces() const { return static_cast<int>(faces.rows()); }
};

struct AcousticMeshOptions {
  int order = 2;  // 1 or 2; 2 (quadratic) is the default: see the convergence study in docs/acoustics3d.md
};

// Throws InputError (one line, naming the mesh) when: the order is not 1 or 2; the mesh has no boundary triangles
// labelled inlet or outlet (the message lists the groups found); a tetrahedron is inverted or flat (signed volume
// <= 1e-12 of the mean; the message gives the count and the first one). Every boundary label other than inlet and
// outlet is wall. Unused nodes are dropped.
AcousticMesh make_acoustic_mesh(const TetMesh& mesh, const AcousticMeshOptions& options = {});

// The longest element edge (m) and the highest frequency the mesh resolves with `nodes_per_wavelength` nodes per
// wavelength along its longest edge: f = c * order / (nodes_per_wavelength * h_max).
struct MeshResolution {
  double longest_edge = 0.0;    // m
  double mean_edge = 0.0;       // m
  double f_max_resolved = 0.0;  // Hz
};
MeshResolution mesh_resolution(const AcousticMesh& mesh, double c, double nodes_per_wavelength = 6.0);

// "" when the mesh resolves f_max (Hz), else a one-line warning with the resolvable f_max.
std::string resolution_warning(const AcousticMesh& mesh, double c, double f_max, double nodes_per_wavelength = 6.0);

}  // namespace vtrecon::acoustics
