#include <vtrecon/mesh/fem_io.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/signed_volume.hpp>

namespace vtrecon {

namespace fs = std::filesystem;

namespace {

// Numeric rows of a text file with '#' comments and blank lines removed, each with its 1-based line number.
struct Row {
  int line;
  std::vector<double> v;
};

std::vector<Row> read_rows(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(file.string() + ": no such file");
  if (fs::is_directory(file, ec)) throw InputError(file.string() + ": is a directory, expected a FEM file");
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open for reading");
  std::vector<Row> rows;
  std::string s;
  int line = 0;
  while (std::getline(in, s)) {
    ++line;
    if (auto h = s.find('#'); h != std::string::npos) s.resize(h);
    Row r{line, {}};
    const char* p = s.c_str();
    for (;;) {
      while (*p == ' ' || *p == '\t' || *p == '\r' || *p == ',') ++p;
      if (!*p) break;
      char* e = nullptr;
      const double x = std::strtod(p, &e);
      if (e == p)
        throw InputError(file.string() + ":" + std::to_string(line) + ": expected numbers, found \"" +
                         std::string(p).substr(0, 30) + "\"");
      r.v.push_back(x);
      p = e;
    }
    if (!r.v.empty()) rows.push_back(std::move(r));
  }
  if (rows.empty()) throw InputError(file.string() + ": empty file, expected FEM nodes or elements");
  return rows;
}

[[noreturn]] void bad(const fs::path& f, int line, const std::string& what) {
  throw InputError(f.string() + ":" + std::to_string(line) + ": " + what);
}

// An integer that a long long holds exactly (ids and counts beyond 2^53 are not exact in the parsed double, and a
// cast of a larger value is undefined behaviour).
bool is_integer(double x) { return std::isfinite(x) && std::floor(x) == x && std::abs(x) <= 9007199254740992.0; }

struct Nodes {
  MatrixX3d xyz;
  std::vector<long long> ids;
  std::unordered_map<long long, int> index;  // file id -> row
};

Nodes read_nodes(const fs::path& file, bool tetgen_header, double scale) {
  std::vector<Row> rows = read_rows(file);
  size_t first = 0;
  long long expected = -1;
  if (tetgen_header) {
    const Row& h = rows[0];
    if (h.v.size() < 2 || !is_integer(h.v[0]) || h.v[0] < 1 || h.v[1] != 3)
      bad(file, h.line, "expected a TetGen header \"<nodes> 3 <attributes> <boundary markers>\"");
    expected = static_cast<long long>(h.v[0]);
    first = 1;
  }
  Nodes n;
  n.xyz.resize(static_cast<Eigen::Index>(rows.size() - first), 3);
  for (size_t i = first; i < rows.size(); ++i) {
    const Row& r = rows[i];
    if (r.v.size() < 4) bad(file, r.line, "expected \"id x y z\", found " + std::to_string(r.v.size()) + " numbers");
    if (!is_integer(r.v[0])) bad(file, r.line, "node id is not an integer within +-2^53");
    for (int k = 1; k <= 3; ++k)
      if (!std::isfinite(r.v[k])) bad(file, r.line, "NaN or infinite coordinate; expected finite numbers");
    const int row = static_cast<int>(i - first);
    if (!n.index.emplace(static_cast<long long>(r.v[0]), row).second)
      bad(file, r.line, "duplicate node id " + std::to_string(static_cast<long long>(r.v[0])));
    n.ids.push_back(static_cast<long long>(r.v[0]));
    n.xyz.row(row) << r.v[1] * scale, r.v[2] * scale, r.v[3] * scale;
  }
  if (expected >= 0 && expected != n.xyz.rows())
    throw InputError(file.string() + ": header announces " + std::to_string(expected) + " nodes, found " +
                     std::to_string(n.xyz.rows()));
  return n;
}

int node_row(const Nodes& n, double id, const fs::path& file, int line) {
  if (!is_integer(id)) bad(file, line, "node id is not an integer within +-2^53");
  auto it = n.index.find(static_cast<long long>(id));
  if (it == n.index.end()) bad(file, line, "unknown node id " + std::to_string(static_cast<long long>(id)));
  return it->second;
}

void classify(FemMesh& m, const std::array<int, 8>& c, const fs::path& file, int line) {
  std::set<int> distinct(c.begin(), c.end());
  switch (distinct.size()) {
    case 8: ++m.hexahedra; break;
    case 6: ++m.wedges; break;
    case 5: ++m.pyramids; break;
    case 4: ++m.tetrahedra; break;
    default:
      bad(file, line, "element with " + std::to_string(distinct.size()) +
                          " distinct nodes; expected 4 (tetrahedron), 5, 6 or 8 (hexahedron)");
  }
  m.cells.push_back(c);
}

}  // namespace

FemMesh read_fem(const fs::path& node_file, const fs::path& element_file, const LoadOptions& options) {
  std::string ext = element_file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext != ".elem" && ext != ".ele")
    throw InputError(element_file.string() + ": unknown element file extension '" + ext +
                     "', expected .elem (ANSYS) or .ele (TetGen)");
  const bool tetgen = ext == ".ele";
  const Nodes nodes = read_nodes(node_file, tetgen, units_to_mm(options.units));
  FemMesh m;
  m.nodes = nodes.xyz;
  m.node_ids = nodes.ids;
  if (!options.transform.isIdentity(0.0)) {
    const Eigen::Matrix3d R = options.transform.topLeftCorner<3, 3>();
    const Eigen::RowVector3d t = options.transform.topRightCorner<3, 1>().transpose();
    m.nodes = (m.nodes * R.transpose()).rowwise() + t;
  }
  std::vector<Row> rows = read_rows(element_file);
  if (tetgen) {
    const Row& h = rows[0];
    if (h.v.size() < 2 || !is_integer(h.v[0]) || (h.v[1] != 4 && h.v[1] != 10))
      bad(element_file, h.line, "expected a TetGen header \"<tetrahedra> 4|10 <attributes>\"");
    const long long expected = static_cast<long long>(h.v[0]);
    const size_t per = static_cast<size_t>(h.v[1]);
    for (size_t i = 1; i < rows.size(); ++i) {
      const Row& r = rows[i];
      if (r.v.size() < 1 + per) bad(element_file, r.line, "expected \"id n1 n2 n3 n4 ...\"");
      int a[4];
      for (int k = 0; k < 4; ++k) a[k] = node_row(nodes, r.v[1 + k], element_file, r.line);
      classify(m, {a[0], a[1], a[2], a[2], a[3], a[3], a[3], a[3]}, element_file, r.line);
      m.cell_ids.push_back(static_cast<long long>(r.v[0]));
    }
    if (expected != static_cast<long long>(m.cells.size()))
      throw InputError(element_file.string() + ": header announces " + std::to_string(expected) +
                       " tetrahedra, found " + std::to_string(m.cells.size()));
  } else {
    for (const Row& r : rows) {
      if (r.v.size() < 8) bad(element_file, r.line, "expected 8 node ids (then attributes and an element id)");
      std::array<int, 8> c;
      for (int k = 0; k < 8; ++k) c[k] = node_row(nodes, r.v[k], element_file, r.line);
      classify(m, c, element_file, r.line);
      m.cell_ids.push_back(static_cast<long long>(r.v.back()));
    }
  }
  return m;
}

FemSurface extract_fem_surface(const FemMesh& fem) {
  // Hexahedron faces in the 8-node form; repeated ids collapse them into triangles or nothing.
  static constexpr int kFaces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                       {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  struct Face {
    std::vector<int> nodes;  // polygon, 3 or 4 distinct nodes in cyclic order
    int cell;
  };
  std::map<std::vector<int>, std::pair<int, Face>> faces;  // sorted node set -> (use count, first face)
  for (int ci = 0; ci < static_cast<int>(fem.cells.size()); ++ci) {
    const auto& c = fem.cells[ci];
    for (const auto& fd : kFaces) {
      std::vector<int> poly;
      for (int k = 0; k < 4; ++k) {
        const int n = c[fd[k]];
        if (std::find(poly.begin(), poly.end(), n) == poly.end()) poly.push_back(n);
      }
      if (poly.size() < 3) continue;
      std::vector<int> key = poly;
      std::sort(key.begin(), key.end());
      auto [it, fresh] = faces.try_emplace(key, 0, Face{poly, ci});
      ++it->second.first;
    }
  }

  auto centroid = [&](int ci) {
    const auto& c = fem.cells[ci];
    std::set<int> d(c.begin(), c.end());
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (int n : d) s += fem.nodes.row(n).transpose();
    return Eigen::Vector3d(s / static_cast<double>(d.size()));
  };

  FemSurface out;
  std::vector<int> tri;
  std::vector<std::vector<int>> quads;
  for (auto& [key, entry] : faces) {
    if (entry.first != 1) continue;  // interior faces are shared by two cells
    Face& f = entry.second;
    // Orient away from the owning cell (Newell normal vs. centroid offset): robust to any node-order convention.
    Eigen::Vector3d nrm = Eigen::Vector3d::Zero(), fc = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < f.nodes.size(); ++k) {
      const Eigen::Vector3d p = fem.nodes.row(f.nodes[k]).transpose(),
                            q = fem.nodes.row(f.nodes[(k + 1) % f.nodes.size()]).transpose();
      nrm += p.cross(q);
      fc += p;
    }
    fc /= static_cast<double>(f.nodes.size());
    if (nrm.dot(fc - centroid(f.cell)) < 0) std::reverse(f.nodes.begin(), f.nodes.end());
    if (f.nodes.size() == 3) {
      ++out.boundary_triangles;
      tri.insert(tri.end(), f.nodes.begin(), f.nodes.end());
    } else {
      ++out.boundary_quads;
      quads.push_back(f.nodes);
    }
  }
  // Split quads along the shorter diagonal unless that edge exists already: where two boundary quads share three
  // nodes (notches in hex models), the same diagonal in both would make a non-manifold edge.
  std::set<std::pair<int, int>> edges;
  auto edge = [](int a, int b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
  for (size_t i = 0; i < tri.size(); i += 3)
    for (int k = 0; k < 3; ++k) edges.insert(edge(tri[i + k], tri[i + (k + 1) % 3]));
  for (const auto& n : quads)
    for (int k = 0; k < 4; ++k) edges.insert(edge(n[k], n[(k + 1) % 4]));
  for (const auto& n : quads) {
    const double d02 = (fem.nodes.row(n[0]) - fem.nodes.row(n[2])).squaredNorm();
    const double d13 = (fem.nodes.row(n[1]) - fem.nodes.row(n[3])).squaredNorm();
    bool use02 = d02 <= d13;
    if (use02 && edges.count(edge(n[0], n[2])) && !edges.count(edge(n[1], n[3]))) use02 = false;
    else if (!use02 && edges.count(edge(n[1], n[3])) && !edges.count(edge(n[0], n[2]))) use02 = true;
    if (use02) {
      tri.insert(tri.end(), {n[0], n[1], n[2], n[0], n[2], n[3]});
      edges.insert(edge(n[0], n[2]));
    } else {
      tri.insert(tri.end(), {n[0], n[1], n[3], n[1], n[2], n[3]});
      edges.insert(edge(n[1], n[3]));
    }
  }

  // Keep only the surface nodes, in node order.
  std::vector<int> remap(static_cast<size_t>(fem.nodes.rows()), -1);
  for (int n : tri) remap[n] = 0;
  int nv = 0;
  for (auto& r : remap)
    if (r == 0) r = nv++;
  out.used_nodes = nv;
  out.surface.V.resize(nv, 3);
  for (Eigen::Index i = 0; i < fem.nodes.rows(); ++i)
    if (remap[i] >= 0) out.surface.V.row(remap[i]) = fem.nodes.row(i);
  out.surface.F.resize(static_cast<Eigen::Index>(tri.size() / 3), 3);
  for (size_t i = 0; i < tri.size(); ++i) out.surface.F(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = remap[tri[i]];

  // Cells that cancel out (the same cell twice) leave no boundary face: say so before averaging no vertices.
  if (out.surface.F.rows() == 0) throw RunError("FEM surface: the cells have no boundary faces");
  const Eigen::Vector3d o = out.surface.V.colwise().mean().transpose();
  if (signed_volume(out.surface, o) <= 0)
    throw RunError("FEM surface: the extracted surface encloses a non-positive volume (inverted elements?)");
  return out;
}

TriMesh load_fem_surface(const fs::path& node_file, const LoadOptions& options) {
  fs::path elem = node_file, ele = node_file;
  elem.replace_extension(".elem");
  ele.replace_extension(".ele");
  std::error_code ec;
  if (!fs::exists(node_file, ec)) throw InputError(node_file.string() + ": no such file");
  const bool has_elem = fs::exists(elem, ec), has_ele = fs::exists(ele, ec);
  if (!has_elem && !has_ele)
    throw InputError(node_file.string() + ": no element file beside it; expected " + elem.string() + " (ANSYS) or " +
                     ele.string() + " (TetGen)");
  FemSurface s = extract_fem_surface(read_fem(node_file, has_elem ? elem : ele, options));
  s.surface.name = node_file.stem().string();
  return std::move(s.surface);
}

}  // namespace vtrecon
