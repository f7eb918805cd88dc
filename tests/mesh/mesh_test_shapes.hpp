#pragma once
// Constructed meshes with known topology for the IO and check tests.
#include <vtrecon/mesh/trimesh.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace vtrecon::test {

// Axis-aligned cube [0,s]^3, 8 vertices, 12 faces, outward.
inline TriMesh cube(double s = 2.0) {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << s * (i & 1), s * ((i >> 1) & 1), s * ((i >> 2) & 1);
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3,   // z = 0, normal -z
      4, 5, 6, 5, 7, 6,      // z = s, +z
      0, 1, 4, 1, 5, 4,      // y = 0, -y
      2, 6, 3, 3, 6, 7,      // y = s, +y
      0, 4, 2, 2, 4, 6,      // x = 0, -x
      1, 3, 5, 3, 7, 5;      // x = s, +x
  m.name = "cube";
  return m;
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

}  // namespace vtrecon::test
