#pragma once
// A structured tetrahedral mesh of a cylinder along z (mm), for the analytic duct tests of the 3D Helmholtz
// solver: the disk is triangulated in rings (ring k of rings has 6k nodes at radius k a / rings), extruded in
// `layers` prisms, each prism split into 3 tetrahedra by the global-index rule (so neighbouring prisms agree on
// their shared quad diagonals). Bottom (z = 0) faces are the inlet, top (z = L) the outlet, the side wall_0.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <vtrecon/acoustics/acoustic_mesh.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/tet_mesh.hpp>

namespace vtrecon::test {

struct DiskTriangulation {
  std::vector<Eigen::Vector2d> points;
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> rim;  // indices of the outer ring, in angular order
};

inline DiskTriangulation ring_disk(double a, int rings) {
  DiskTriangulation d;
  d.points.push_back({0, 0});
  std::vector<int> inner{0};
  for (int k = 1; k <= rings; ++k) {
    const int n = 6 * k;
    std::vector<int> outer;
    for (int j = 0; j < n; ++j) {
      const double t = 2 * std::numbers::pi * j / n;
      outer.push_back(static_cast<int>(d.points.size()));
      d.points.push_back({a * k / rings * std::cos(t), a * k / rings * std::sin(t)});
    }
    // Zipper the two rings by angle.
    const int n1 = static_cast<int>(inner.size()), n2 = n;
    int i = n1 == 1 ? 1 : 0, j = 0;  // a single centre node is never advanced
    while (i < n1 || j < n2) {
      const double next_outer = 2 * std::numbers::pi * (j + 1) / n2;
      const double next_inner = n1 == 1 ? 1e9 : 2 * std::numbers::pi * (i + 1) / n1;
      if (j < n2 && (next_outer <= next_inner + 1e-12 || i >= n1)) {
        d.triangles.push_back({inner[i % n1], outer[j % n2], outer[(j + 1) % n2]});
        ++j;
      } else {
        d.triangles.push_back({inner[i % n1], outer[j % n2], inner[(i + 1) % n1]});
        ++i;
      }
    }
    inner = outer;
  }
  d.rim = inner;
  return d;
}

inline TetMesh structured_cylinder(double a_mm, double length_mm, int rings, int layers) {
  const DiskTriangulation d = ring_disk(a_mm, rings);
  const int np = static_cast<int>(d.points.size());
  TetMesh m;
  m.name = "structured_cylinder";
  m.V.resize(np * (layers + 1), 3);
  for (int l = 0; l <= layers; ++l)
    for (int i = 0; i < np; ++i) m.V.row(l * np + i) << d.points[i].x(), d.points[i].y(), length_mm * l / layers;
  std::vector<std::array<int, 4>> tets;
  std::vector<std::array<int, 3>> faces;
  std::vector<int> labels;
  for (int l = 0; l < layers; ++l) {
    const int lo = l * np, hi = (l + 1) * np;
    for (auto t : d.triangles) {
      std::sort(t.begin(), t.end());
      const int a = t[0], b = t[1], c = t[2];
      tets.push_back({lo + a, lo + b, lo + c, hi + a});
      tets.push_back({lo + b, lo + c, hi + a, hi + b});
      tets.push_back({lo + c, hi + a, hi + b, hi + c});
    }
    for (size_t k = 0; k < d.rim.size(); ++k) {
      const int p = d.rim[k], q = d.rim[(k + 1) % d.rim.size()];
      const int s = std::min(p, q), g = std::max(p, q);  // diagonal: larger bottom to smaller top
      faces.push_back({lo + s, lo + g, hi + s});
      faces.push_back({lo + g, hi + g, hi + s});
      labels.push_back(surface_label::wall(0));
      labels.push_back(surface_label::wall(0));
    }
  }
  for (const auto& t : d.triangles) {
    faces.push_back({t[0], t[2], t[1]});
    labels.push_back(surface_label::inlet);
    faces.push_back({layers * np + t[0], layers * np + t[1], layers * np + t[2]});
    labels.push_back(surface_label::outlet);
  }
  m.T.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (size_t i = 0; i < tets.size(); ++i) {
    auto t = tets[i];
    const Eigen::Vector3d p0 = m.V.row(t[0]), p1 = m.V.row(t[1]), p2 = m.V.row(t[2]), p3 = m.V.row(t[3]);
    if ((p1 - p0).cross(p2 - p0).dot(p3 - p0) < 0) std::swap(t[2], t[3]);
    for (int k = 0; k < 4; ++k) m.T(static_cast<Eigen::Index>(i), k) = t[k];
  }
  m.subdomains = Eigen::VectorXi::Ones(m.T.rows());
  m.B.resize(static_cast<Eigen::Index>(faces.size()), 3);
  m.boundary_labels.resize(static_cast<Eigen::Index>(faces.size()));
  for (size_t i = 0; i < faces.size(); ++i) {
    for (int k = 0; k < 3; ++k) m.B(static_cast<Eigen::Index>(i), k) = faces[i][k];
    m.boundary_labels[static_cast<Eigen::Index>(i)] = labels[i];
  }
  return m;
}

// Moves the mid-edge nodes of quadratic wall faces onto the cylinder r = a (m): isoparametric curved walls.
inline int curve_cylinder_wall(acoustics::AcousticMesh& mesh, double a_m) {
  int moved = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.face_group[static_cast<size_t>(f)] != acoustics::BoundaryGroup::wall || mesh.faces.cols() != 6) continue;
    for (int e = 3; e < 6; ++e) {
      auto p = mesh.nodes.row(mesh.faces(f, e));
      const double r = std::hypot(p[0], p[1]);
      if (r > 0.5 * a_m && std::abs(r - a_m) > 1e-12) {
        p[0] *= a_m / r;
        p[1] *= a_m / r;
        ++moved;
      }
    }
  }
  return moved;
}

}  // namespace vtrecon::test
