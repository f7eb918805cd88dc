#pragma once
// Structured hexahedral box meshes for the FEM verification tests (ANSYS node order, positive volume).
#include <array>
#include <cmath>
#include <vector>

#include <vtrecon/mesh/trimesh.hpp>

struct BoxMesh {
  vtrecon::MatrixX3d nodes;
  std::vector<std::array<int, 8>> hexes;
  std::vector<bool> on_boundary;
  std::array<int, 3> n{};
};

inline BoxMesh make_box_mesh(std::array<double, 3> size, std::array<int, 3> n) {
  BoxMesh b;
  b.n = n;
  auto id = [&](int i, int j, int k) { return i + (n[0] + 1) * (j + (n[1] + 1) * k); };
  b.nodes.resize((n[0] + 1) * (n[1] + 1) * (n[2] + 1), 3);
  b.on_boundary.resize(static_cast<size_t>(b.nodes.rows()));
  for (int k = 0; k <= n[2]; ++k)
    for (int j = 0; j <= n[1]; ++j)
      for (int i = 0; i <= n[0]; ++i) {
        b.nodes.row(id(i, j, k)) << size[0] * i / n[0], size[1] * j / n[1], size[2] * k / n[2];
        b.on_boundary[static_cast<size_t>(id(i, j, k))] =
            i == 0 || j == 0 || k == 0 || i == n[0] || j == n[1] || k == n[2];
      }
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        b.hexes.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                           id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
  return b;
}

// Moves interior nodes by a deterministic offset of up to `fraction` of half a cell (keeps elements valid).
inline void distort_interior(BoxMesh& b, double fraction) {
  const double h = (b.nodes.col(0).maxCoeff() - b.nodes.col(0).minCoeff()) / b.n[0];
  for (int i = 0; i < b.nodes.rows(); ++i)
    if (!b.on_boundary[static_cast<size_t>(i)])
      b.nodes.row(i) += 0.5 * fraction * h *
                        Eigen::RowVector3d(std::sin(1.7 * i + 0.3), std::cos(2.3 * i + 0.1), std::sin(0.9 * i + 1.1));
}
