#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>
#include <vtrecon/mesh/write_tet_mesh.hpp>

namespace vtrecon {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

void validate(const TetMesh& m, const fs::path& file) {
  const std::string where = "write_tet_mesh '" + file.string() + "': ";
  const int n = m.num_nodes();
  if (m.num_tets() == 0) throw InputError(where + "mesh has no tetrahedra");
  if (!m.V.allFinite()) throw InputError(where + "non-finite node coordinates");
  if (m.subdomains.size() != 0 && m.subdomains.size() != m.T.rows())
    throw InputError(where + std::to_string(m.subdomains.size()) + " subdomain ids for " +
                     std::to_string(m.T.rows()) + " tetrahedra, expected one per tetrahedron");
  if (m.boundary_labels.size() != 0 && m.boundary_labels.size() != m.B.rows())
    throw InputError(where + std::to_string(m.boundary_labels.size()) + " boundary labels for " +
                     std::to_string(m.B.rows()) + " boundary triangles, expected one per triangle");
  if (m.T.size() > 0 && (m.T.minCoeff() < 0 || m.T.maxCoeff() >= n))
    throw InputError(where + "a tetrahedron uses a node index outside [0, " + std::to_string(n) + ")");
  if (m.B.size() > 0 && (m.B.minCoeff() < 0 || m.B.maxCoeff() >= n))
    throw InputError(where + "a boundary triangle uses a node index outside [0, " + std::to_string(n) + ")");
  if (m.subdomains.size() != 0 && m.subdomains.minCoeff() < 1)
    throw InputError(where + "subdomain ids must be >= 1");
}

int subdomain_of(const TetMesh& m, int t) { return m.subdomains.size() == m.T.rows() ? m.subdomains[t] : 1; }
int label_of(const TetMesh& m, int f) {
  return m.boundary_labels.size() == m.B.rows() ? m.boundary_labels[f] : surface_label::unknown;
}
int physical_tag(int label) { return label > 0 ? label : kUnknownPhysicalTag; }

struct Groups {
  std::vector<int> labels;      // distinct boundary labels, sorted: surface entity k+1 holds labels[k]
  std::vector<int> subdomains;  // distinct subdomain ids, sorted: volume entity k+1 holds subdomains[k]
  std::map<int, int> label_entity, subdomain_entity;
};

Groups groups_of(const TetMesh& m) {
  Groups g;
  std::set<int> l, s;
  for (int f = 0; f < m.num_boundary_faces(); ++f) l.insert(label_of(m, f));
  for (int t = 0; t < m.num_tets(); ++t) s.insert(subdomain_of(m, t));
  g.labels.assign(l.begin(), l.end());
  g.subdomains.assign(s.begin(), s.end());
  for (size_t k = 0; k < g.labels.size(); ++k) g.label_entity[g.labels[k]] = static_cast<int>(k) + 1;
  for (size_t k = 0; k < g.subdomains.size(); ++k) g.subdomain_entity[g.subdomains[k]] = static_cast<int>(k) + 1;
  return g;
}

void write_physical_names(std::ostream& o, const Groups& g) {
  o << "$PhysicalNames\n" << g.labels.size() + g.subdomains.size() << "\n";
  for (int l : g.labels) o << "2 " << physical_tag(l) << " \"" << surface_label_name(l) << "\"\n";
  for (int s : g.subdomains) o << "3 " << s << " \"" << subdomain_name(s) << "\"\n";
  o << "$EndPhysicalNames\n";
}

void write_msh22(const TetMesh& m, std::ostream& o) {
  const Groups g = groups_of(m);
  o << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
  write_physical_names(o, g);
  o << "$Nodes\n" << m.num_nodes() << "\n";
  for (int v = 0; v < m.num_nodes(); ++v) o << v + 1 << ' ' << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2) << '\n';
  o << "$EndNodes\n$Elements\n" << m.num_boundary_faces() + m.num_tets() << "\n";
  int id = 1;
  for (int f = 0; f < m.num_boundary_faces(); ++f) {
    const int l = label_of(m, f);
    o << id++ << " 2 2 " << physical_tag(l) << ' ' << g.label_entity.at(l) << ' ' << m.B(f, 0) + 1 << ' '
      << m.B(f, 1) + 1 << ' ' << m.B(f, 2) + 1 << '\n';
  }
  for (int t = 0; t < m.num_tets(); ++t) {
    const int s = subdomain_of(m, t);
    o << id++ << " 4 2 " << s << ' ' << g.subdomain_entity.at(s) << ' ' << m.T(t, 0) + 1 << ' ' << m.T(t, 1) + 1
      << ' ' << m.T(t, 2) + 1 << ' ' << m.T(t, 3) + 1 << '\n';
  }
  o << "$EndElements\n";
}

template <typename Rows>
void bbox_line(std::ostream& o, const TetMesh& m, const std::vector<int>& elements, const Rows& rows) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (int e : elements)
    for (int k = 0; k < rows.cols(); ++k) {
      lo = lo.cwiseMin(m.V.row(rows(e, k)).transpose());
      hi = hi.cwiseMax(m.V.row(rows(e, k)).transpose());
    }
  o << lo.x() << ' ' << lo.y() << ' ' << lo.z() << ' ' << hi.x() << ' ' << hi.y() << ' ' << hi.z();
}

// MSH 4.1 classifies every element on a model entity: one surface entity per label and one volume entity per
// subdomain, each carrying its physical group. All nodes are listed on the first volume entity.
void write_msh41(const TetMesh& m, std::ostream& o) {
  const Groups g = groups_of(m);
  std::vector<std::vector<int>> by_label(g.labels.size()), by_sub(g.subdomains.size());
  for (int f = 0; f < m.num_boundary_faces(); ++f) by_label[g.label_entity.at(label_of(m, f)) - 1].push_back(f);
  for (int t = 0; t < m.num_tets(); ++t) by_sub[g.subdomain_entity.at(subdomain_of(m, t)) - 1].push_back(t);
  o << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  write_physical_names(o, g);
  o << "$Entities\n0 0 " << g.labels.size() << ' ' << g.subdomains.size() << '\n';
  for (size_t k = 0; k < g.labels.size(); ++k) {
    o << k + 1 << ' ';
    bbox_line(o, m, by_label[k], m.B);
    o << " 1 " << physical_tag(g.labels[k]) << " 0\n";
  }
  for (size_t k = 0; k < g.subdomains.size(); ++k) {
    o << k + 1 << ' ';
    bbox_line(o, m, by_sub[k], m.T);
    o << " 1 " << g.subdomains[k];
    // Which surfaces bound which subdomain is known only for a single subdomain (all of them).
    if (g.subdomains.size() == 1) {
      o << ' ' << g.labels.size();
      for (size_t l = 0; l < g.labels.size(); ++l) o << ' ' << l + 1;
      o << '\n';
    } else {
      o << " 0\n";
    }
  }
  o << "$EndEntities\n";
  const int n = m.num_nodes();
  o << "$Nodes\n1 " << n << " 1 " << n << "\n3 1 0 " << n << '\n';
  for (int v = 0; v < n; ++v) o << v + 1 << '\n';
  for (int v = 0; v < n; ++v) o << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2) << '\n';
  o << "$EndNodes\n";
  const int total = m.num_boundary_faces() + m.num_tets();
  size_t blocks = 0;
  for (const auto& b : by_label) blocks += b.empty() ? 0 : 1;
  for (const auto& b : by_sub) blocks += b.empty() ? 0 : 1;
  o << "$Elements\n" << blocks << ' ' << total << " 1 " << total << '\n';
  int id = 1;
  for (size_t k = 0; k < by_label.size(); ++k) {
    if (by_label[k].empty()) continue;
    o << "2 " << k + 1 << " 2 " << by_label[k].size() << '\n';
    for (int f : by_label[k]) o << id++ << ' ' << m.B(f, 0) + 1 << ' ' << m.B(f, 1) + 1 << ' ' << m.B(f, 2) + 1 << '\n';
  }
  for (size_t k = 0; k < by_sub.size(); ++k) {
    if (by_sub[k].empty()) continue;
    o << "3 " << k + 1 << " 4 " << by_sub[k].size() << '\n';
    for (int t : by_sub[k])
      o << id++ << ' ' << m.T(t, 0) + 1 << ' ' << m.T(t, 1) + 1 << ' ' << m.T(t, 2) + 1 << ' ' << m.T(t, 3) + 1
        << '\n';
  }
  o << "$EndElements\n";
}

// Each boundary facet is written exactly once (CGAL's own MEDIT writer repeats facets shared by two cells of
// different subdomains unless told otherwise; solvers then see doubled boundary conditions).
void write_medit(const TetMesh& m, std::ostream& o) {
  o << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << m.num_nodes() << '\n';
  for (int v = 0; v < m.num_nodes(); ++v) o << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2) << " 0\n";
  o << "Triangles\n" << m.num_boundary_faces() << '\n';
  for (int f = 0; f < m.num_boundary_faces(); ++f)
    o << m.B(f, 0) + 1 << ' ' << m.B(f, 1) + 1 << ' ' << m.B(f, 2) + 1 << ' ' << label_of(m, f) << '\n';
  o << "Tetrahedra\n" << m.num_tets() << '\n';
  for (int t = 0; t < m.num_tets(); ++t)
    o << m.T(t, 0) + 1 << ' ' << m.T(t, 1) + 1 << ' ' << m.T(t, 2) + 1 << ' ' << m.T(t, 3) + 1 << ' '
      << subdomain_of(m, t) << '\n';
  o << "End\n";
}

// ---- VTK XML ----
constexpr uint8_t kVtkTriangle = 5, kVtkTetra = 10;

struct VtuArrays {
  std::vector<double> points;
  std::vector<int64_t> connectivity, offsets;
  std::vector<uint8_t> types;
  std::vector<int32_t> subdomain, label;
};

// Tetrahedra first, then boundary triangles; "label" is -1 on tetrahedra, "subdomain" 0 on triangles.
VtuArrays vtu_arrays(const TetMesh& m) {
  VtuArrays a;
  a.points.assign(m.V.data(), m.V.data() + m.V.size());  // row-major n x 3 is exactly VTK's layout
  int64_t off = 0;
  for (int t = 0; t < m.num_tets(); ++t) {
    for (int k = 0; k < 4; ++k) a.connectivity.push_back(m.T(t, k));
    a.offsets.push_back(off += 4);
    a.types.push_back(kVtkTetra);
    a.subdomain.push_back(subdomain_of(m, t));
    a.label.push_back(-1);
  }
  for (int f = 0; f < m.num_boundary_faces(); ++f) {
    for (int k = 0; k < 3; ++k) a.connectivity.push_back(m.B(f, k));
    a.offsets.push_back(off += 3);
    a.types.push_back(kVtkTriangle);
    a.subdomain.push_back(0);
    a.label.push_back(label_of(m, f));
  }
  return a;
}

std::string base64(const uint8_t* data, size_t n) {
  static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  s.reserve((n + 2) / 3 * 4);
  for (size_t i = 0; i < n; i += 3) {
    uint32_t v = static_cast<uint32_t>(data[i]) << 16;
    if (i + 1 < n) v |= static_cast<uint32_t>(data[i + 1]) << 8;
    if (i + 2 < n) v |= data[i + 2];
    s += tbl[(v >> 18) & 63];
    s += tbl[(v >> 12) & 63];
    s += i + 1 < n ? tbl[(v >> 6) & 63] : '=';
    s += i + 2 < n ? tbl[v & 63] : '=';
  }
  return s;
}

// One appended block: the UInt64 byte count and the data, base64-encoded separately (as VTK writes them).
template <typename T>
std::string encoded_block(const std::vector<T>& v) {
  const uint64_t bytes = v.size() * sizeof(T);
  return base64(reinterpret_cast<const uint8_t*>(&bytes), sizeof bytes) +
         base64(reinterpret_cast<const uint8_t*>(v.data()), bytes);
}

template <typename T>
void ascii_values(std::ostream& o, const std::vector<T>& v) {
  for (size_t i = 0; i < v.size(); ++i) {
    if constexpr (sizeof(T) == 1)
      o << static_cast<int>(v[i]);
    else
      o << v[i];
    o << ((i + 1) % 12 == 0 || i + 1 == v.size() ? '\n' : ' ');
  }
}

void write_vtu(const TetMesh& m, std::ostream& o, bool appended, const std::vector<NodeVectorField>& fields = {}) {
  const VtuArrays a = vtu_arrays(m);
  std::string blob;
  auto array = [&](const char* type, const char* name, int components, const auto& values) {
    o << "<DataArray type=\"" << type << "\"";
    if (name) o << " Name=\"" << name << "\"";
    if (components > 1) o << " NumberOfComponents=\"" << components << "\"";
    if (appended) {
      o << " format=\"appended\" offset=\"" << blob.size() << "\"/>\n";
      blob += encoded_block(values);
    } else {
      o << " format=\"ascii\">\n";
      ascii_values(o, values);
      o << "</DataArray>\n";
    }
  };
  o << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << m.num_nodes() << "\" NumberOfCells=\""
    << a.types.size() << "\">\n<Points>\n";
  array("Float64", nullptr, 3, a.points);
  o << "</Points>\n<Cells>\n";
  array("Int64", "connectivity", 1, a.connectivity);
  array("Int64", "offsets", 1, a.offsets);
  array("UInt8", "types", 1, a.types);
  o << "</Cells>\n<CellData Scalars=\"label\">\n";
  array("Int32", "subdomain", 1, a.subdomain);
  array("Int32", "label", 1, a.label);
  o << "</CellData>\n";
  if (!fields.empty()) {
    o << "<PointData Vectors=\"" << fields.front().name << "\">\n";
    for (const NodeVectorField& f : fields) {
      const std::vector<double> v(f.values.data(), f.values.data() + f.values.size());  // row-major n x 3
      array("Float64", f.name.c_str(), 3, v);
    }
    o << "</PointData>\n";
  }
  o << "</Piece>\n</UnstructuredGrid>\n";
  if (appended) o << "<AppendedData encoding=\"base64\">\n_" << blob << "\n</AppendedData>\n";
  o << "</VTKFile>\n";
}

// TetGen numbers from 1 here (its readers accept the first index given in the file).
void write_tetgen(const TetMesh& m, const fs::path& file) {
  const fs::path stem = file.parent_path() / file.stem();
  auto node = [&](std::ostream& o) {
    o.precision(17);
    o << m.num_nodes() << " 3 0 0\n";
    for (int v = 0; v < m.num_nodes(); ++v)
      o << v + 1 << ' ' << m.V(v, 0) << ' ' << m.V(v, 1) << ' ' << m.V(v, 2) << '\n';
  };
  auto ele = [&](std::ostream& o) {
    o << m.num_tets() << " 4 1\n";
    for (int t = 0; t < m.num_tets(); ++t)
      o << t + 1 << ' ' << m.T(t, 0) + 1 << ' ' << m.T(t, 1) + 1 << ' ' << m.T(t, 2) + 1 << ' ' << m.T(t, 3) + 1 << ' '
        << subdomain_of(m, t) << '\n';
  };
  auto face = [&](std::ostream& o) {
    o << m.num_boundary_faces() << " 1\n";
    for (int f = 0; f < m.num_boundary_faces(); ++f)
      o << f + 1 << ' ' << m.B(f, 0) + 1 << ' ' << m.B(f, 1) + 1 << ' ' << m.B(f, 2) + 1 << ' ' << label_of(m, f)
        << '\n';
  };
  write_files_atomic({{stem.string() + ".node", node}, {stem.string() + ".ele", ele}, {stem.string() + ".face", face}},
                     true);
}

bool format_matches(TetMeshFormat f, const std::string& ext) {
  switch (f) {
    case TetMeshFormat::msh41:
    case TetMeshFormat::msh22: return ext == ".msh";
    case TetMeshFormat::vtu_ascii:
    case TetMeshFormat::vtu_base64: return ext == ".vtu";
    case TetMeshFormat::medit: return ext == ".mesh";
    case TetMeshFormat::tetgen: return ext == ".node" || ext == ".ele" || ext == ".face";
    case TetMeshFormat::surface: return ext == ".stl" || ext == ".obj" || ext == ".ply";
  }
  return false;
}

}  // namespace

std::string subdomain_name(int subdomain) {
  return subdomain == 1 ? std::string("cavity") : "subdomain_" + std::to_string(subdomain);
}

TetMeshFormat tet_mesh_format_for(const fs::path& file) {
  const std::string ext = lower(file.extension().string());
  if (ext == ".msh") return TetMeshFormat::msh41;
  if (ext == ".vtu") return TetMeshFormat::vtu_base64;
  if (ext == ".mesh") return TetMeshFormat::medit;
  if (ext == ".node" || ext == ".ele" || ext == ".face") return TetMeshFormat::tetgen;
  if (ext == ".stl" || ext == ".obj" || ext == ".ply") return TetMeshFormat::surface;
  throw InputError("volume mesh output '" + file.string() + "': unknown extension '" + ext +
                   "', expected .msh, .vtu, .mesh, .node (TetGen), .stl, .obj or .ply");
}

std::string tet_mesh_format_name(TetMeshFormat f) {
  switch (f) {
    case TetMeshFormat::msh41: return "msh41";
    case TetMeshFormat::msh22: return "msh22";
    case TetMeshFormat::vtu_ascii: return "vtu-ascii";
    case TetMeshFormat::vtu_base64: return "vtu";
    case TetMeshFormat::medit: return "medit";
    case TetMeshFormat::tetgen: return "tetgen";
    case TetMeshFormat::surface: return "surface";
  }
  return "unknown";
}

TetMeshFormat tet_mesh_format_from_name(const std::string& name) {
  for (auto f : {TetMeshFormat::msh41, TetMeshFormat::msh22, TetMeshFormat::vtu_ascii, TetMeshFormat::vtu_base64,
                 TetMeshFormat::medit, TetMeshFormat::tetgen, TetMeshFormat::surface})
    if (tet_mesh_format_name(f) == name) return f;
  throw InputError("volume mesh format '" + name +
                   "' is unknown, expected one of msh41, msh22, vtu, vtu-ascii, medit, tetgen, surface");
}

void write_tet_mesh(const TetMesh& mesh, const fs::path& file, const WriteTetMeshOptions& options) {
  const std::string ext = lower(file.extension().string());
  const TetMeshFormat format = options.format ? *options.format : tet_mesh_format_for(file);
  if (!format_matches(format, ext))
    throw InputError("volume mesh output '" + file.string() + "': format " + tet_mesh_format_name(format) +
                     " does not match the extension '" + ext + "'");
  validate(mesh, file);
  for (const NodeVectorField& f : options.point_vectors)
    if (f.values.rows() != mesh.num_nodes() || f.name.empty() || !f.values.allFinite())
      throw InputError("volume mesh output '" + file.string() + "': point field '" + f.name + "' has " +
                       std::to_string(f.values.rows()) + " rows, expected a named, finite field with one row per node (" +
                       std::to_string(mesh.num_nodes()) + ")");
  if (format == TetMeshFormat::surface) {
    save_mesh(boundary_surface(mesh), file);
    return;
  }
  if (format == TetMeshFormat::tetgen) {
    write_tetgen(mesh, file);
    return;
  }
  write_file_atomic(
      file,
      [&](std::ostream& out) {
        out.precision(17);
        switch (format) {
          case TetMeshFormat::msh41: write_msh41(mesh, out); break;
          case TetMeshFormat::msh22: write_msh22(mesh, out); break;
          case TetMeshFormat::vtu_ascii: write_vtu(mesh, out, false, options.point_vectors); break;
          case TetMeshFormat::vtu_base64: write_vtu(mesh, out, true, options.point_vectors); break;
          case TetMeshFormat::medit: write_medit(mesh, out); break;
          default: break;
        }
      },
      true);
}

}  // namespace vtrecon
