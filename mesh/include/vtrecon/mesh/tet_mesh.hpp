#pragma once
// The tetrahedral volume mesh every exporter and quality measure works on: plain Eigen matrices like TriMesh.
// Geometry in millimetres. Boundary triangles are stored explicitly with their surface labels (labels.hpp), because
// solvers take boundary conditions (inlet, outlet) and wall impedances (per articulator) from them.
#include <Eigen/Core>
#include <string>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

using MatrixX4i = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;

struct TetMesh {
  MatrixX3d V;                      // n x 3 node positions, mm
  MatrixX4i T;                      // m x 4 node indices, positively oriented: ((v1-v0) x (v2-v0)) . (v3-v0) > 0
  Eigen::VectorXi subdomains;       // one id (>= 1) per tetrahedron; 1 for a single cavity
  MatrixX3i B;                      // k x 3 boundary triangles, counter-clockwise seen from outside the domain
  Eigen::VectorXi boundary_labels;  // one surface label per boundary triangle (labels.hpp)
  std::string name;

  int num_nodes() const { return static_cast<int>(V.rows()); }
  int num_tets() const { return static_cast<int>(T.rows()); }
  int num_boundary_faces() const { return static_cast<int>(B.rows()); }
};

// The boundary triangles as a labelled surface (same node numbering, unused nodes kept), e.g. for STL/OBJ/PLY.
TriMesh boundary_surface(const TetMesh& mesh);

}  // namespace vtrecon
