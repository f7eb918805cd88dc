#include <vtrecon/mesh/io.hpp>

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <set>
#include <vector>

#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/weld.hpp>

namespace vtrecon {

namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

// ---------------------------------------------------------------------------------------------------------------
// PLY reader (ascii, binary little/big endian). Assimp drops custom face properties, and labels must survive.

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

int ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
  }
  return 1;
}

bool ply_type(const std::string& s, PlyType& t) {
  if (s == "char" || s == "int8") t = PlyType::i8;
  else if (s == "uchar" || s == "uint8") t = PlyType::u8;
  else if (s == "short" || s == "int16") t = PlyType::i16;
  else if (s == "ushort" || s == "uint16") t = PlyType::u16;
  else if (s == "int" || s == "int32") t = PlyType::i32;
  else if (s == "uint" || s == "uint32") t = PlyType::u32;
  else if (s == "float" || s == "float32") t = PlyType::f32;
  else if (s == "double" || s == "float64") t = PlyType::f64;
  else return false;
  return true;
}

struct PlyProperty {
  std::string name;
  bool list = false;
  PlyType count_type = PlyType::u8, type = PlyType::f32;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> props;
};

class PlyReader {
 public:
  PlyReader(const fs::path& file, std::string data) : file_(file), data_(std::move(data)) {}

  TriMesh read() {
    parse_header();
    TriMesh m;
    std::vector<double> V;
    std::vector<int> F, L;
    bool have_labels = false;
    for (const PlyElement& e : elements_) {
      const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
      int ix = -1, iy = -1, iz = -1, iidx = -1, ilabel = -1;
      for (int p = 0; p < static_cast<int>(e.props.size()); ++p) {
        const auto& n = e.props[p].name;
        if (is_vertex && n == "x") ix = p;
        if (is_vertex && n == "y") iy = p;
        if (is_vertex && n == "z") iz = p;
        if (is_face && (n == "vertex_indices" || n == "vertex_index") && e.props[p].list) iidx = p;
        if (is_face && n == "label" && !e.props[p].list) ilabel = p;
      }
      if (is_vertex && (ix < 0 || iy < 0 || iz < 0)) fail("element vertex has no x, y, z properties");
      if (is_face && iidx < 0) fail("element face has no list property vertex_indices");
      if (is_face && ilabel >= 0) have_labels = true;
      std::vector<double> idx;
      for (long long i = 0; i < e.count; ++i) {
        double xyz[3] = {0, 0, 0};
        double label = 0;
        idx.clear();
        for (int p = 0; p < static_cast<int>(e.props.size()); ++p) {
          const PlyProperty& pr = e.props[p];
          if (pr.list) {
            const double cnt = value(pr.count_type);
            if (!(cnt >= 0) || cnt > 1e6) fail("bad list length in element " + e.name);
            for (int k = 0; k < static_cast<int>(cnt); ++k) {
              const double v = value(pr.type);
              if (p == iidx) idx.push_back(v);
            }
          } else {
            const double v = value(pr.type);
            if (p == ix) xyz[0] = v;
            if (p == iy) xyz[1] = v;
            if (p == iz) xyz[2] = v;
            if (p == ilabel) label = v;
          }
        }
        if (is_vertex) V.insert(V.end(), xyz, xyz + 3);
        if (is_face) {
          if (idx.size() < 3) fail("face " + std::to_string(i) + " has fewer than 3 vertices");
          // Float list types and 32-bit unsigned ones hold values no int can: reject them before the cast.
          for (double v : idx)
            if (!(v >= 0 && v < 2147483647.0) || v != std::floor(v))
              fail("face " + std::to_string(i) + " refers to vertex " + std::to_string(v) +
                   ", expected a vertex index (an integer >= 0)");
          if (!(std::abs(label) < 2147483647.0))
            fail("face " + std::to_string(i) + " has label " + std::to_string(label) + ", expected a 32-bit integer");
          for (size_t k = 1; k + 1 < idx.size(); ++k) {  // fan: polygons become triangles
            F.push_back(static_cast<int>(idx[0]));
            F.push_back(static_cast<int>(idx[k]));
            F.push_back(static_cast<int>(idx[k + 1]));
            L.push_back(static_cast<int>(label));
          }
        }
      }
    }
    const Eigen::Index n = static_cast<Eigen::Index>(V.size() / 3), f = static_cast<Eigen::Index>(F.size() / 3);
    m.V = Eigen::Map<MatrixX3d>(V.data(), n, 3);
    m.F = Eigen::Map<MatrixX3i>(F.data(), f, 3);
    for (Eigen::Index i = 0; i < m.F.size(); ++i)
      if (m.F.data()[i] < 0 || m.F.data()[i] >= n)
        fail("face " + std::to_string(i / 3) + " refers to vertex " + std::to_string(m.F.data()[i]) +
             ", expected 0.." + std::to_string(n - 1));
    if (have_labels) m.labels = Eigen::Map<Eigen::VectorXi>(L.data(), f);
    return m;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_.string() + ": invalid PLY: " + what);
  }

  void parse_header() {
    size_t pos = 0;
    auto next_line = [&]() -> std::string {
      if (pos >= data_.size()) fail("header ends before end_header");
      size_t e = data_.find('\n', pos);
      if (e == std::string::npos) fail("header ends before end_header");
      std::string line = data_.substr(pos, e - pos);
      pos = e + 1;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return line;
    };
    if (next_line() != "ply") fail("first line is not 'ply'");
    bool have_format = false;
    for (;;) {
      std::istringstream ss(next_line());
      std::string kw;
      ss >> kw;
      if (kw == "end_header") break;
      if (kw == "comment" || kw == "obj_info" || kw.empty()) continue;
      if (kw == "format") {
        std::string f;
        ss >> f;
        if (f == "ascii") ascii_ = true;
        else if (f == "binary_little_endian") big_ = false;
        else if (f == "binary_big_endian") big_ = true;
        else fail("unknown format '" + f + "'");
        have_format = true;
      } else if (kw == "element") {
        PlyElement e;
        ss >> e.name >> e.count;
        if (!ss || e.count < 0) fail("bad element line");
        elements_.push_back(e);
      } else if (kw == "property") {
        if (elements_.empty()) fail("property before any element");
        PlyProperty p;
        std::string t;
        ss >> t;
        if (t == "list") {
          std::string ct, it;
          ss >> ct >> it >> p.name;
          p.list = true;
          if (!ply_type(ct, p.count_type) || !ply_type(it, p.type)) fail("unknown list types " + ct + " " + it);
        } else {
          ss >> p.name;
          if (!ply_type(t, p.type)) fail("unknown property type '" + t + "'");
        }
        elements_.back().props.push_back(p);
      } else {
        fail("unknown header keyword '" + kw + "'");
      }
    }
    if (!have_format) fail("no format line");
    pos_ = pos;
  }

  double value(PlyType t) {
    if (ascii_) {
      while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
      if (pos_ >= data_.size()) fail("file ends early (truncated?)");
      const char* b = data_.data() + pos_;
      char* e = nullptr;
      const double v = std::strtod(b, &e);
      if (e == b) fail("expected a number at byte " + std::to_string(pos_));
      pos_ += static_cast<size_t>(e - b);
      return v;
    }
    const int n = ply_size(t);
    if (pos_ + static_cast<size_t>(n) > data_.size()) fail("file ends early (truncated?)");
    unsigned char buf[8];
    std::memcpy(buf, data_.data() + pos_, static_cast<size_t>(n));
    pos_ += static_cast<size_t>(n);
    if (big_ != (std::endian::native == std::endian::big)) std::reverse(buf, buf + n);
    switch (t) {
      case PlyType::i8: { std::int8_t v; std::memcpy(&v, buf, 1); return v; }
      case PlyType::u8: return buf[0];
      case PlyType::i16: { std::int16_t v; std::memcpy(&v, buf, 2); return v; }
      case PlyType::u16: { std::uint16_t v; std::memcpy(&v, buf, 2); return v; }
      case PlyType::i32: { std::int32_t v; std::memcpy(&v, buf, 4); return v; }
      case PlyType::u32: { std::uint32_t v; std::memcpy(&v, buf, 4); return v; }
      case PlyType::f32: { float v; std::memcpy(&v, buf, 4); return v; }
      case PlyType::f64: { double v; std::memcpy(&v, buf, 8); return v; }
    }
    return 0;
  }

  fs::path file_;
  std::string data_;
  std::vector<PlyElement> elements_;
  bool ascii_ = false, big_ = false;
  size_t pos_ = 0;
};

// ---------------------------------------------------------------------------------------------------------------
// OBJ reader. Assimp hands back one vertex per face corner in face order; ours keeps the file's vertex order,
// which sequences of frames with fixed connectivity (ArtiSynth exports) rely on.

TriMesh read_obj(const fs::path& file, const std::string& data) {
  std::vector<double> V;
  std::vector<int> F;
  std::vector<long long> poly;
  size_t pos = 0;
  int line = 0;
  auto fail = [&](const std::string& what) -> void {
    throw InputError(file.string() + ":" + std::to_string(line) + ": invalid OBJ: " + what);
  };
  while (pos < data.size()) {
    size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    const char* p = data.data() + pos;
    const char* e = data.data() + end;
    pos = end + 1;
    ++line;
    while (p < e && (*p == ' ' || *p == '\t')) ++p;
    if (p + 1 < e && p[0] == 'v' && (p[1] == ' ' || p[1] == '\t')) {
      p += 2;
      for (int k = 0; k < 3; ++k) {
        while (p < e && (*p == ' ' || *p == '\t')) ++p;
        char* q = nullptr;
        const double x = std::strtod(p, &q);
        if (q == p || q > e) fail("expected 3 coordinates after 'v'");
        V.push_back(x);
        p = q;
      }
    } else if (p + 1 < e && p[0] == 'f' && (p[1] == ' ' || p[1] == '\t')) {
      p += 2;
      poly.clear();
      for (;;) {
        while (p < e && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
        if (p >= e) break;
        char* q = nullptr;
        long long idx = std::strtoll(p, &q, 10);
        if (q == p) fail("expected a vertex index in 'f'");
        p = q;
        while (p < e && *p != ' ' && *p != '\t' && *p != '\r') ++p;  // skip /vt/vn
        const long long nv = static_cast<long long>(V.size() / 3);
        if (idx < 0) idx = nv + idx + 1;  // relative index
        if (idx < 1 || idx > nv)
          fail("face refers to vertex " + std::to_string(idx) + ", expected 1.." + std::to_string(nv) +
               " (vertices defined so far)");
        poly.push_back(idx - 1);
      }
      if (poly.size() < 3) fail("face with fewer than 3 vertices");
      for (size_t k = 1; k + 1 < poly.size(); ++k)
        F.insert(F.end(), {static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
    }
  }
  TriMesh m;
  m.V = Eigen::Map<MatrixX3d>(V.data(), static_cast<Eigen::Index>(V.size() / 3), 3);
  m.F = Eigen::Map<MatrixX3i>(F.data(), static_cast<Eigen::Index>(F.size() / 3), 3);
  return m;
}

// ---------------------------------------------------------------------------------------------------------------
// OFF reader (ASCII: "OFF", counts, vertices, faces "n i1 .. in [colour]"). assimp 5.2's OFF importer reads out of
// bounds on malformed counts and crashed the process under fuzzing (tests/fuzz/regressions/assimp).

TriMesh read_off(const fs::path& file, const std::string& data) {
  std::string text;
  text.reserve(data.size());
  for (size_t i = 0; i < data.size(); ++i) {  // comments run from '#' to the end of the line
    if (data[i] == '#')
      while (i < data.size() && data[i] != '\n') ++i;
    if (i < data.size()) text.push_back(data[i]);
  }
  std::istringstream in(text);
  auto fail = [&](const std::string& what) { return InputError(file.string() + ": invalid OFF: " + what); };
  std::string magic;
  if (!(in >> magic) || magic != "OFF") throw fail("expected the keyword OFF first, found '" + magic.substr(0, 20) + "'");
  long long nv = -1, nf = -1, ne = -1;
  if (!(in >> nv >> nf >> ne) || nv < 0 || nf < 0 || ne < 0)
    throw fail("expected the counts \"<vertices> <faces> <edges>\" (integers >= 0)");
  // Every vertex needs at least 6 bytes ("0 0 0\n") and every face 8: larger counts are lies, not big meshes.
  if (nv > static_cast<long long>(data.size()) / 6 || nf > static_cast<long long>(data.size()) / 8)
    throw fail("the counts (" + std::to_string(nv) + " vertices, " + std::to_string(nf) +
               " faces) exceed what the file's size can hold");
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(nv), 3);
  for (long long i = 0; i < nv; ++i)
    if (!(in >> m.V(i, 0) >> m.V(i, 1) >> m.V(i, 2))) throw fail("vertex " + std::to_string(i) + ": expected x y z");
  std::vector<Eigen::Vector3i> tris;
  std::string rest;
  for (long long f = 0; f < nf; ++f) {
    long long n = 0;
    if (!(in >> n) || n < 3 || n > nv) throw fail("face " + std::to_string(f) + ": expected a corner count 3.." + std::to_string(nv));
    std::vector<int> c(static_cast<size_t>(n));
    for (int& k : c) {
      long long v = -1;
      if (!(in >> v) || v < 0 || v >= nv)
        throw fail("face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + ", expected 0.." +
                   std::to_string(nv - 1));
      k = static_cast<int>(v);
    }
    std::getline(in, rest);  // an optional colour
    for (size_t k = 1; k + 1 < c.size(); ++k) tris.emplace_back(c[0], c[k], c[k + 1]);
  }
  m.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = tris[i].transpose();
  return m;
}

std::string read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TriMesh read_with_assimp(const fs::path& file) {
  Assimp::Importer importer;
  // Points and lines are removed rather than failing the load: some exporters leave stray ones.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Read without post-processing first and check every face: assimp's importers pass on faces with no corners
  // or corners past the vertex count (an OFF file saying so), and its post-processing steps abort the process on
  // them (fuzz_assimp, tests/fuzz/regressions/assimp).
  const aiScene* sc = importer.ReadFile(file.string(), 0);
  auto cannot_read = [&] {
    std::string why = importer.GetErrorString();
    return InputError(file.string() + ": cannot read mesh: " + (why.empty() ? "unknown format" : why));
  };
  if (!sc) throw cannot_read();
  for (unsigned i = 0; i < sc->mNumMeshes; ++i) {
    const aiMesh* am = sc->mMeshes[i];
    if (!am || (am->mNumFaces > 0 && !am->mFaces) || (am->mNumVertices > 0 && !am->mVertices))
      throw InputError(file.string() + ": mesh " + std::to_string(i) + " has no vertex or face data");
    for (unsigned k = 0; k < am->mNumFaces; ++k) {
      const aiFace& af = am->mFaces[k];
      if (af.mNumIndices == 0 || !af.mIndices)
        throw InputError(file.string() + ": face " + std::to_string(k) + " has no corners, expected 3 or more");
      for (unsigned c = 0; c < af.mNumIndices; ++c)
        if (af.mIndices[c] >= am->mNumVertices)
          throw InputError(file.string() + ": face " + std::to_string(k) + " refers to vertex " +
                           std::to_string(af.mIndices[c]) + ", expected 0.." +
                           std::to_string(static_cast<long long>(am->mNumVertices) - 1));
    }
  }
  sc = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_PreTransformVertices);
  if (!sc) throw cannot_read();
  size_t nv = 0, nf = 0;
  for (unsigned i = 0; i < sc->mNumMeshes; ++i) {
    nv += sc->mMeshes[i]->mNumVertices;
    nf += sc->mMeshes[i]->mNumFaces;
  }
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(nv), 3);
  m.F.resize(static_cast<Eigen::Index>(nf), 3);
  Eigen::Index v0 = 0, f = 0;
  for (unsigned i = 0; i < sc->mNumMeshes; ++i) {
    const aiMesh* am = sc->mMeshes[i];
    for (unsigned v = 0; v < am->mNumVertices; ++v)
      m.V.row(v0 + v) << am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z;
    for (unsigned k = 0; k < am->mNumFaces; ++k) {
      const aiFace& af = am->mFaces[k];
      if (af.mNumIndices != 3) continue;
      for (int c = 0; c < 3; ++c) m.F(f, c) = static_cast<int>(v0 + af.mIndices[c]);
      ++f;
    }
    v0 += am->mNumVertices;
  }
  m.F.conservativeResize(f, 3);
  return m;
}

void require_finite(const TriMesh& m, const fs::path& file) {
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (!m.V.row(i).allFinite())
      throw InputError(file.string() + ": vertex " + std::to_string(i) +
                       " has a NaN or infinite coordinate; expected finite numbers");
}

// ---------------------------------------------------------------------------------------------------------------
// Writers

void put_double(std::string& s, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest exact representation: lossless round trip
  s.append(buf, r.ptr);
}

template <class T>
void put_le(std::ostream& out, T v) {
  if constexpr (std::endian::native == std::endian::big) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    std::reverse(b, b + sizeof(T));
    out.write(reinterpret_cast<const char*>(b), sizeof(T));
  } else {
    out.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
}

void put_vertex_lines(std::string& s, const TriMesh& m) {
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    s += "v ";
    put_double(s, m.V(i, 0));
    s += ' ';
    put_double(s, m.V(i, 1));
    s += ' ';
    put_double(s, m.V(i, 2));
    s += '\n';
  }
}

// Face indices in label order (stable: file order within a label), or file order when the mesh has no labels.
std::vector<Eigen::Index> faces_by_label(const TriMesh& m) {
  std::vector<Eigen::Index> order(static_cast<size_t>(m.F.rows()));
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
  if (m.has_labels())
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return m.labels(a) < m.labels(b); });
  return order;
}

// A labelled mesh gets one group per label ("g inlet", "g wall_2", ...), faces ordered by label, so Blender (split
// by group), assimp (one mesh per group) and meshio (one cell block per group) see the labels.
void write_obj(const TriMesh& m, std::ostream& out) {
  std::string s = "# written by vtrecon\n";
  if (!m.name.empty()) s += "o " + m.name + "\n";
  put_vertex_lines(s, m);
  const bool labels = m.has_labels();
  int group = 0;
  bool first = true;
  for (const Eigen::Index f : faces_by_label(m)) {
    if (labels && (first || m.labels(f) != group)) {
      group = m.labels(f);
      s += "g " + surface_label_name(group) + "\n";
    }
    first = false;
    s += "f " + std::to_string(m.F(f, 0) + 1) + ' ' + std::to_string(m.F(f, 1) + 1) + ' ' +
         std::to_string(m.F(f, 2) + 1) + '\n';
  }
  out << s;
}

void write_stl(const TriMesh& m, std::ostream& out) {
  char header[80] = {};
  // A binary STL header must not start with "solid", or readers take the file for ASCII STL.
  std::snprintf(header, sizeof header, "binary STL written by vtrecon: %s", m.name.c_str());
  out.write(header, 80);
  put_le<std::uint32_t>(out, static_cast<std::uint32_t>(m.F.rows()));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() > 0) n.normalize();
    for (int k = 0; k < 3; ++k) put_le<float>(out, static_cast<float>(n[k]));
    for (const auto* p : {&a, &b, &c})
      for (int k = 0; k < 3; ++k) put_le<float>(out, static_cast<float>((*p)[k]));
    put_le<std::uint16_t>(out, 0);
  }
}

// Unlabelled: binary little endian. Labelled: ASCII with "label" after the index list, because meshio 5.0 (Debian
// 12) misreads any binary face property besides the list; coordinates in shortest round-trip form, so lossless.
void write_ply(const TriMesh& m, std::ostream& out) {
  const bool labels = m.has_labels();
  out << "ply\nformat " << (labels ? "ascii" : "binary_little_endian") << " 1.0\ncomment written by vtrecon";
  if (!m.name.empty()) out << ": " << m.name;
  out << "\nelement vertex " << m.V.rows() << "\nproperty double x\nproperty double y\nproperty double z\n"
      << "element face " << m.F.rows() << "\nproperty list uchar int vertex_indices\n";
  if (labels) out << "property int label\n";
  out << "end_header\n";
  if (labels) {
    std::string s;
    for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
      put_double(s, m.V(i, 0));
      s += ' ';
      put_double(s, m.V(i, 1));
      s += ' ';
      put_double(s, m.V(i, 2));
      s += '\n';
    }
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      s += "3 " + std::to_string(m.F(f, 0)) + ' ' + std::to_string(m.F(f, 1)) + ' ' + std::to_string(m.F(f, 2)) +
           ' ' + std::to_string(m.labels(f)) + '\n';
    out << s;
    return;
  }
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) put_le<double>(out, m.V(i, k));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    put_le<std::uint8_t>(out, 3);
    for (int k = 0; k < 3; ++k) put_le<std::int32_t>(out, m.F(f, k));
  }
}

// VTK XML PolyData (ASCII): points (Float64), triangles, cell data "label" and, in field data, the label names
// ("label_name", strings) beside their values ("label_value"), in ascending label order.
void write_vtp(const TriMesh& m, std::ostream& out) {
  std::string s = "<?xml version=\"1.0\"?>\n<!-- written by vtrecon -->\n"
                  "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  const bool labels = m.has_labels();
  if (labels) {
    std::set<int> distinct(m.labels.data(), m.labels.data() + m.labels.size());
    s += "<FieldData>\n<DataArray type=\"String\" Name=\"label_name\" NumberOfTuples=\"" +
         std::to_string(distinct.size()) + "\" format=\"ascii\">\n";
    for (int l : distinct) {  // VTK's ASCII strings: character codes, each string ended by 0
      for (unsigned char c : surface_label_name(l)) s += std::to_string(static_cast<int>(c)) + ' ';
      s += "0\n";
    }
    s += "</DataArray>\n<DataArray type=\"Int32\" Name=\"label_value\" NumberOfTuples=\"" +
         std::to_string(distinct.size()) + "\" format=\"ascii\">\n";
    for (int l : distinct) s += std::to_string(l) + '\n';
    s += "</DataArray>\n</FieldData>\n";
  }
  s += "<Piece NumberOfPoints=\"" + std::to_string(m.V.rows()) + "\" NumberOfPolys=\"" + std::to_string(m.F.rows()) +
       "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    put_double(s, m.V(i, 0));
    s += ' ';
    put_double(s, m.V(i, 1));
    s += ' ';
    put_double(s, m.V(i, 2));
    s += '\n';
  }
  s += "</DataArray>\n</Points>\n";
  if (labels) {
    s += "<CellData Scalars=\"label\">\n<DataArray type=\"Int32\" Name=\"label\" format=\"ascii\">\n";
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) s += std::to_string(m.labels(f)) + '\n';
    s += "</DataArray>\n</CellData>\n";
  }
  s += "<Polys>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    s += std::to_string(m.F(f, 0)) + ' ' + std::to_string(m.F(f, 1)) + ' ' + std::to_string(m.F(f, 2)) + '\n';
  s += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) s += std::to_string(3 * (f + 1)) + '\n';
  s += "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  out << s;
}

}  // namespace

TriMesh load_mesh(const fs::path& file, const LoadOptions& options) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw InputError(file.string() + ": no such file");
  if (fs::is_directory(file, ec)) throw InputError(file.string() + ": is a directory, expected a mesh file");
  if (fs::file_size(file, ec) == 0) throw InputError(file.string() + ": empty file, expected a mesh");
  if (!(options.weld_tolerance_mm >= 0) || !std::isfinite(options.weld_tolerance_mm))
    throw InputError(file.string() + ": weld tolerance must be a finite number >= 0");
  if (!options.transform.allFinite()) throw InputError(file.string() + ": the load transform has non-finite entries");

  const std::string ext = lower_extension(file);
  TriMesh raw = ext == ".ply"   ? PlyReader(file, read_all(file)).read()
                : ext == ".obj" ? read_obj(file, read_all(file))
                : ext == ".off" ? read_off(file, read_all(file))
                                : read_with_assimp(file);
  require_finite(raw, file);
  if (raw.F.rows() == 0) throw InputError(file.string() + ": the file holds no triangles, expected a surface mesh");

  const double s = units_to_mm(options.units);
  if (s != 1.0) raw.V *= s;
  if (!options.transform.isIdentity(0.0)) {
    const Eigen::Matrix3d R = options.transform.topLeftCorner<3, 3>();
    const Eigen::RowVector3d t = options.transform.topRightCorner<3, 1>().transpose();
    raw.V = (raw.V * R.transpose()).rowwise() + t;
  }
  WeldOptions wo;
  wo.tolerance_mm = options.weld_tolerance_mm;
  // Exact welding keeps every face (a face whose corners coincide is degenerate input that check_mesh must
  // see); a tolerance weld removes the faces it collapses itself.
  wo.remove_collapsed_faces = options.weld_tolerance_mm > 0;
  TriMesh m = weld_vertices(raw, wo).mesh;
  if (m.F.rows() == 0) throw InputError(file.string() + ": no triangles left after welding");
  m.name = file.stem().string();
  return m;
}

void save_mesh(const TriMesh& mesh, const fs::path& file) {
  const std::string ext = lower_extension(file);
  if (ext != ".obj" && ext != ".stl" && ext != ".ply" && ext != ".vtp")
    throw InputError(file.string() + ": unknown mesh extension '" + ext + "', expected .obj, .stl, .ply or .vtp");
  const Eigen::Index n = mesh.V.rows();
  for (Eigen::Index i = 0; i < mesh.F.size(); ++i)
    if (mesh.F.data()[i] < 0 || mesh.F.data()[i] >= n)
      throw InputError(file.string() + ": cannot save: face " + std::to_string(i / 3) + " refers to vertex " +
                       std::to_string(mesh.F.data()[i]) + " of " + std::to_string(n));
  if (!mesh.V.allFinite()) throw InputError(file.string() + ": cannot save: non-finite vertex coordinates");
  write_file_atomic(
      file,
      [&](std::ostream& out) {
        if (ext == ".obj") write_obj(mesh, out);
        else if (ext == ".stl") write_stl(mesh, out);
        else if (ext == ".vtp") write_vtp(mesh, out);
        else write_ply(mesh, out);
      },
      ext == ".stl" || (ext == ".ply" && !mesh.has_labels()));
}

}  // namespace vtrecon
