#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/labels.hpp>
#include <vtrecon/mesh/read_tet_mesh.hpp>
#include <vtrecon/mesh/write_tet_mesh.hpp>

namespace vtrecon {
namespace {

// Nodes per element for the Gmsh element types a tetrahedral mesh file may contain (others are refused, since
// skipping an element of unknown size would desynchronise the parse).
int nodes_of_type(int type) {
  switch (type) {
    case 1: return 2;    // line
    case 2: return 3;    // triangle
    case 3: return 4;    // quadrangle
    case 4: return 4;    // tetrahedron
    case 5: return 8;    // hexahedron
    case 6: return 6;    // prism
    case 7: return 5;    // pyramid
    case 8: return 3;    // 3-node line
    case 9: return 6;    // 6-node triangle
    case 11: return 10;  // 10-node tetrahedron
    case 15: return 1;   // point
    default: return -1;
  }
}

class Parser {
 public:
  explicit Parser(const std::filesystem::path& file) : file_(file), in_(file) {
    if (!in_) throw InputError("read_tet_mesh: cannot open '" + file.string() + "'");
  }

  TetMesh parse() {
    std::string word;
    bool have_format = false, have_nodes = false, have_elements = false;
    while (in_ >> word) {
      if (word == "$MeshFormat") {
        read_format();
        have_format = true;
      } else if (word == "$PhysicalNames") {
        read_physical_names();
      } else if (word == "$Entities") {
        need_format(have_format, word);
        read_entities();
      } else if (word == "$Nodes") {
        need_format(have_format, word);
        version_ >= 4 ? read_nodes41() : read_nodes22();
        have_nodes = true;
      } else if (word == "$Elements") {
        need_format(have_format, word);
        if (!have_nodes) fail("$Elements comes before $Nodes");
        version_ >= 4 ? read_elements41() : read_elements22();
        have_elements = true;
      } else if (word.size() > 1 && word[0] == '$') {
        skip_section(word.substr(1));
      } else {
        fail("unexpected '" + word + "' outside a section");
      }
    }
    if (!have_format) fail("no $MeshFormat section: not a Gmsh MSH file");
    if (!have_elements) fail("no $Elements section");
    if (tets_.empty()) fail("no tetrahedra (element type 4)");
    return assemble();
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError("read_tet_mesh '" + file_.string() + "': " + what);
  }
  void need_format(bool have, const std::string& section) const {
    if (!have) fail(section + " before $MeshFormat");
  }
  template <typename T>
  T next(const char* what) {
    T v{};
    if (!(in_ >> v)) fail(std::string("truncated or malformed while reading ") + what);
    return v;
  }
  void expect_end(const std::string& name) {
    std::string w;
    if (!(in_ >> w) || w != "$End" + name) fail("expected $End" + name + ", found '" + w + "'");
  }
  void skip_section(const std::string& name) {
    std::string w;
    while (in_ >> w)
      if (w == "$End" + name) return;
    fail("section $" + name + " is not closed by $End" + name);
  }

  void read_format() {
    const double version = next<double>("$MeshFormat version");
    const int file_type = next<int>("$MeshFormat file-type");
    next<int>("$MeshFormat data-size");
    if (file_type != 0) fail("binary MSH is not supported, expected ASCII (gmsh -format msh41 without -bin)");
    if (!(std::abs(version - 4.1) < 1e-9 || (version >= 2.0 && version < 3.0)))
      fail("MSH version " + std::to_string(version) + " is not supported, expected 4.1 or 2.x");
    version_ = version;
    expect_end("MeshFormat");
  }

  // `dim tag "name"` per line. Names let files from other tools (gmsh: "wall", "inlet", ...) map by name, whatever
  // their tag numbers; a triangle group without a name keeps the tag-number mapping of our own files.
  void read_physical_names() {
    const int n = next<int>("$PhysicalNames count");
    for (int i = 0; i < n; ++i) {
      const int dim = next<int>("physical name dimension");
      const int tag = next<int>("physical name tag");
      std::string rest;
      std::getline(in_, rest);
      const size_t a = rest.find('"'), b = rest.rfind('"');
      if (a == std::string::npos || b == a) fail("physical name of tag " + std::to_string(tag) + " is not quoted");
      physical_names_[{dim, tag}] = rest.substr(a + 1, b - a - 1);
    }
    expect_end("PhysicalNames");
  }

  // A named triangle group takes the label of its name (surface_label_from_name; an unknown name -> unknown);
  // an unnamed one keeps its tag as the label, kUnknownPhysicalTag meaning unknown.
  int boundary_label(int physical) const {
    auto it = physical_names_.find({2, physical});
    if (it != physical_names_.end()) return std::max(surface_label_from_name(it->second), surface_label::unknown);
    return physical == kUnknownPhysicalTag ? surface_label::unknown : physical;
  }

  void read_entities() {
    int count[4];
    for (int& c : count) c = next<int>("$Entities counts");
    for (int dim = 0; dim < 4; ++dim)
      for (int i = 0; i < count[dim]; ++i) {
        const int tag = next<int>("entity tag");
        for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) next<double>("entity bounding box");
        const int nphys = next<int>("entity physical tag count");
        int phys = 0;
        for (int k = 0; k < nphys; ++k) {
          const int p = next<int>("entity physical tag");
          if (k == 0) phys = p;
        }
        physical_[{dim, tag}] = phys;
        if (dim > 0) {
          const int nb = next<int>("entity bounding entity count");
          for (int k = 0; k < nb; ++k) next<int>("entity bounding entity");
        }
      }
    expect_end("Entities");
  }

  void add_node(long tag, double x, double y, double z) {
    if (!node_index_.emplace(tag, static_cast<int>(nodes_.size())).second)
      fail("node tag " + std::to_string(tag) + " is defined twice");
    nodes_.push_back({x, y, z});
  }
  int node(long tag) const {
    auto it = node_index_.find(tag);
    if (it == node_index_.end()) fail("an element uses node tag " + std::to_string(tag) + ", which is not defined");
    return it->second;
  }

  void read_nodes22() {
    const long n = next<long>("$Nodes count");
    for (long i = 0; i < n; ++i) {
      const long tag = next<long>("node tag");
      const double x = next<double>("node x"), y = next<double>("node y"), z = next<double>("node z");
      add_node(tag, x, y, z);
    }
    expect_end("Nodes");
  }

  void read_nodes41() {
    const long blocks = next<long>("$Nodes block count");
    next<long>("$Nodes node count");
    next<long>("$Nodes min tag");
    next<long>("$Nodes max tag");
    for (long b = 0; b < blocks; ++b) {
      const int dim = next<int>("node block entity dimension");
      next<int>("node block entity tag");
      const int parametric = next<int>("node block parametric flag");
      const long n = next<long>("node block size");
      std::vector<long> tags(static_cast<size_t>(n));
      for (auto& t : tags) t = next<long>("node tag");
      for (long i = 0; i < n; ++i) {
        const double x = next<double>("node x"), y = next<double>("node y"), z = next<double>("node z");
        if (parametric)
          for (int k = 0; k < dim; ++k) next<double>("node parametric coordinate");
        add_node(tags[static_cast<size_t>(i)], x, y, z);
      }
    }
    expect_end("Nodes");
  }

  void add_element(int type, int physical, int entity, const std::vector<long>& tags) {
    if (type == 4) {
      tets_.push_back({node(tags[0]), node(tags[1]), node(tags[2]), node(tags[3])});
      subdomain_.push_back(physical > 0 ? physical : std::max(entity, 1));
    } else if (type == 2) {
      tris_.push_back({node(tags[0]), node(tags[1]), node(tags[2])});
      labels_.push_back(boundary_label(physical));
    }
  }

  void read_elements22() {
    const long n = next<long>("$Elements count");
    std::vector<long> tags;
    for (long i = 0; i < n; ++i) {
      next<long>("element id");
      const int type = next<int>("element type");
      const int ntags = next<int>("element tag count");
      int physical = 0, entity = 0;
      for (int k = 0; k < ntags; ++k) {
        const int t = next<int>("element tag");
        if (k == 0) physical = t;
        if (k == 1) entity = t;
      }
      const int nn = nodes_of_type(type);
      if (nn < 0) fail("element type " + std::to_string(type) + " is not supported");
      tags.assign(static_cast<size_t>(nn), 0);
      for (auto& t : tags) t = next<long>("element node");
      add_element(type, physical, entity, tags);
    }
    expect_end("Elements");
  }

  void read_elements41() {
    const long blocks = next<long>("$Elements block count");
    next<long>("$Elements count");
    next<long>("$Elements min tag");
    next<long>("$Elements max tag");
    std::vector<long> tags;
    for (long b = 0; b < blocks; ++b) {
      const int dim = next<int>("element block entity dimension");
      const int entity = next<int>("element block entity tag");
      const int type = next<int>("element block type");
      const long n = next<long>("element block size");
      const int nn = nodes_of_type(type);
      if (nn < 0) fail("element type " + std::to_string(type) + " is not supported");
      auto it = physical_.find({dim, entity});
      const int physical = it == physical_.end() ? 0 : it->second;
      for (long i = 0; i < n; ++i) {
        next<long>("element tag");
        tags.assign(static_cast<size_t>(nn), 0);
        for (auto& t : tags) t = next<long>("element node");
        add_element(type, physical, entity, tags);
      }
    }
    expect_end("Elements");
  }

  // Nodes keep their file order; unused nodes (e.g. geometry points) are kept so indices match the file.
  TetMesh assemble() const {
    TetMesh m;
    m.name = file_.stem().string();
    m.V.resize(static_cast<Eigen::Index>(nodes_.size()), 3);
    for (size_t i = 0; i < nodes_.size(); ++i)
      for (int k = 0; k < 3; ++k) m.V(static_cast<Eigen::Index>(i), k) = nodes_[i][k];
    m.T.resize(static_cast<Eigen::Index>(tets_.size()), 4);
    m.subdomains.resize(static_cast<Eigen::Index>(tets_.size()));
    for (size_t i = 0; i < tets_.size(); ++i) {
      for (int k = 0; k < 4; ++k) m.T(static_cast<Eigen::Index>(i), k) = tets_[i][k];
      m.subdomains[static_cast<Eigen::Index>(i)] = subdomain_[i];
    }
    m.B.resize(static_cast<Eigen::Index>(tris_.size()), 3);
    m.boundary_labels.resize(static_cast<Eigen::Index>(tris_.size()));
    for (size_t i = 0; i < tris_.size(); ++i) {
      for (int k = 0; k < 3; ++k) m.B(static_cast<Eigen::Index>(i), k) = tris_[i][k];
      m.boundary_labels[static_cast<Eigen::Index>(i)] = labels_[i];
    }
    return m;
  }

  std::filesystem::path file_;
  std::ifstream in_;
  double version_ = 0;
  std::map<std::pair<int, int>, int> physical_;  // (dim, entity tag) -> first physical tag
  std::map<std::pair<int, int>, std::string> physical_names_;  // (dim, physical tag) -> name
  std::unordered_map<long, int> node_index_;
  std::vector<std::array<double, 3>> nodes_;
  std::vector<std::array<int, 4>> tets_;
  std::vector<int> subdomain_;
  std::vector<std::array<int, 3>> tris_;
  std::vector<int> labels_;
};

}  // namespace

TetMesh read_tet_mesh(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file))
    throw InputError("read_tet_mesh: '" + file.string() + "' does not exist or is not a file");
  return Parser(file).parse();
}

}  // namespace vtrecon
