#pragma once
// Labelled closed surfaces with known volume for the volume-meshing tests and benchmark.
#include <cmath>

#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon::test {

// Cylinder along +z from z = 0 (inlet cap) to z = length (outlet cap), wall labelled wall_0, outward oriented.
// segments around and rings along; caps are fans around a centre vertex.
inline TriMesh labelled_cylinder(double radius, double length, int segments = 128, int rings = 40) {
  TriMesh m;
  m.name = "cylinder";
  const int ring_vertices = segments;
  const int n = ring_vertices * (rings + 1) + 2;
  m.V.resize(n, 3);
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * M_PI * i / segments;
      m.V.row(j * segments + i) << radius * std::cos(a), radius * std::sin(a), length * j / rings;
    }
  const int c0 = n - 2, c1 = n - 1;
  m.V.row(c0) << 0, 0, 0;
  m.V.row(c1) << 0, 0, length;
  const int faces = 2 * segments * rings + 2 * segments;
  m.F.resize(faces, 3);
  m.labels.resize(faces);
  int f = 0;
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      const int a = j * segments + i, b = j * segments + (i + 1) % segments;
      const int c = a + segments, d = b + segments;
      m.F.row(f) << a, b, d;
      m.labels[f++] = surface_label::wall(0);
      m.F.row(f) << a, d, c;
      m.labels[f++] = surface_label::wall(0);
    }
  for (int i = 0; i < segments; ++i) {
    const int a = i, b = (i + 1) % segments;
    m.F.row(f) << c0, b, a;  // normal -z
    m.labels[f++] = surface_label::inlet;
    const int top = rings * segments;
    m.F.row(f) << c1, top + a, top + b;  // normal +z
    m.labels[f++] = surface_label::outlet;
  }
  return m;
}

// Volume enclosed by labelled_cylinder's polygonal surface (the inscribed regular polygon prism).
inline double labelled_cylinder_volume(double radius, double length, int segments = 128) {
  return 0.5 * segments * radius * radius * std::sin(2.0 * M_PI / segments) * length;
}

}  // namespace vtrecon::test
