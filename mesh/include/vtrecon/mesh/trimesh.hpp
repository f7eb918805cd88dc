#pragma once
// The triangle mesh every module exchanges: plain Eigen matrices, libigl style.
// Geometry in millimetres inside the library (convert at the IO edge).
#include <Eigen/Core>
#include <string>

namespace vtrecon {

using MatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct TriMesh {
  MatrixX3d V;              // n x 3 vertex positions, mm
  MatrixX3i F;              // m x 3 vertex indices, counter-clockwise seen from outside (outward normals)
  Eigen::VectorXi labels;   // empty, or one integer label per face (see labels.hpp for the cavity surface)
  std::string name;

  int num_vertices() const { return static_cast<int>(V.rows()); }
  int num_faces() const { return static_cast<int>(F.rows()); }
  bool has_labels() const { return labels.size() == F.rows() && F.rows() > 0; }
};

}  // namespace vtrecon
