#pragma once
// Small analytic meshes for the geometry and slicing tests (header-only, no module dependency beyond geom).
// All closed shapes are outward oriented (counter-clockwise seen from outside).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include <vtrecon/geom/embree_scene.hpp>

namespace vtrecon::test {

struct Shape {
  std::vector<double> V;  // 3 per vertex, mm
  std::vector<int> F;     // 3 per face
  int num_vertices() const { return static_cast<int>(V.size() / 3); }
  int num_faces() const { return static_cast<int>(F.size() / 3); }
  MeshView view() const { return {V.data(), num_vertices(), F.data(), num_faces()}; }
  Eigen::Vector3d vertex(int i) const { return {V[3 * i], V[3 * i + 1], V[3 * i + 2]}; }
  int add(const Eigen::Vector3d& p) {
    V.insert(V.end(), {p.x(), p.y(), p.z()});
    return num_vertices() - 1;
  }
  void tri(int a, int b, int c) { F.insert(F.end(), {a, b, c}); }
  void translate(const Eigen::Vector3d& d) {
    for (size_t i = 0; i < V.size(); ++i) V[i] += d[i % 3];
  }
};

// Axis-aligned box [lo, hi], 12 triangles.
inline Shape box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  Shape s;
  for (int i = 0; i < 8; ++i)
    s.add({(i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z()});
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    s.tri(f[0], f[1], f[2]);
    s.tri(f[0], f[2], f[3]);
  }
  return s;
}

// Icosphere of radius r: 20 * 4^level triangles, all vertices exactly on the sphere (up to rounding).
inline Shape icosphere(double r, int level, const Eigen::Vector3d& c = Eigen::Vector3d::Zero()) {
  Shape s;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> P = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : P) p.normalize();
  std::vector<std::array<int, 3>> T = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      P.push_back((P[a] + P[b]).normalized());
      return mid[key] = static_cast<int>(P.size()) - 1;
    };
    std::vector<std::array<int, 3>> N;
    for (const auto& f : T) {
      const int a = m(f[0], f[1]), b = m(f[1], f[2]), cc = m(f[2], f[0]);
      N.push_back({f[0], a, cc});
      N.push_back({f[1], b, a});
      N.push_back({f[2], cc, b});
      N.push_back({a, b, cc});
    }
    T.swap(N);
  }
  for (const auto& p : P) s.add(c + r * p);
  for (const auto& f : T) s.tri(f[0], f[1], f[2]);
  return s;
}

// Flat open sheet in the plane z = z0 over [x0,x1] x [y0,y1], nx * ny quads, normal +z.
inline Shape sheet(double x0, double x1, double y0, double y1, double z0, int nx, int ny) {
  Shape s;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) s.add({x0 + (x1 - x0) * i / nx, y0 + (y1 - y0) * j / ny, z0});
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      s.tri(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      s.tri(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return s;
}

// Open tube (no caps) of radius r swept along a polyline of centre points with frames transported along it;
// `segments` vertices around. Normals point INTO the lumen (the air side), as the walls of a cavity do.
inline Shape tube(const std::vector<Eigen::Vector3d>& centre, double r, int segments) {
  Shape s;
  const int n = static_cast<int>(centre.size());
  Eigen::Vector3d t0 = (centre[1] - centre[0]).normalized();
  Eigen::Vector3d u = t0.unitOrthogonal();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d t = (i == 0)       ? (centre[1] - centre[0]).normalized()
                              : (i == n - 1) ? (centre[n - 1] - centre[n - 2]).normalized()
                                             : (centre[i + 1] - centre[i - 1]).normalized();
    u = (u - u.dot(t) * t).normalized();
    const Eigen::Vector3d v = t.cross(u);
    for (int k = 0; k < segments; ++k) {
      const double a = 2.0 * M_PI * k / segments;
      s.add(centre[i] + r * (std::cos(a) * u + std::sin(a) * v));
    }
  }
  for (int i = 0; i + 1 < n; ++i)
    for (int k = 0; k < segments; ++k) {
      const int a = i * segments + k, b = i * segments + (k + 1) % segments;
      const int c = a + segments, d = b + segments;
      // Outward of the tube solid would be (a, b, d); the lumen side is the reverse.
      s.tri(a, d, b);
      s.tri(a, c, d);
    }
  return s;
}

}  // namespace vtrecon::test
