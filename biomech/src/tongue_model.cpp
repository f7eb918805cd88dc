#include <vtrecon/biomech/tongue_model.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

#include <vtrecon/biomech/hex_mooney_rivlin.hpp>
#include <vtrecon/biomech/read_muscle_macros.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/fem_io.hpp>
#include <vtrecon/mesh/io.hpp>

namespace vtrecon {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const fs::path& f, int line, const std::string& what) {
  throw InputError(f.string() + ":" + std::to_string(line) + ": " + what);
}

// Whitespace-separated tokens of a text file with their line numbers.
std::vector<std::pair<std::string, int>> tokens(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": no such file or not readable");
  std::vector<std::pair<std::string, int>> out;
  std::string s, t;
  for (int line = 1; std::getline(in, s); ++line) {
    std::istringstream ls(s);
    while (ls >> t) out.emplace_back(t, line);
  }
  return out;
}

double number(const std::pair<std::string, int>& tok, const fs::path& f) {
  char* end = nullptr;
  const double v = std::strtod(tok.first.c_str(), &end);
  if (end == tok.first.c_str() || *end != '\0' || !std::isfinite(v))
    bad(f, tok.second, "expected a finite number, found \"" + tok.first + "\"");
  return v;
}

// Rows of 3 coordinates (mm).
std::vector<Eigen::Vector3d> read_points(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": no such file or not readable");
  std::vector<Eigen::Vector3d> pts;
  std::string s;
  for (int line = 1; std::getline(in, s); ++line) {
    std::istringstream ls(s);
    std::vector<std::pair<std::string, int>> row;
    std::string t;
    while (ls >> t) row.emplace_back(t, line);
    if (row.empty()) continue;
    if (row.size() != 3) bad(file, line, "expected 3 coordinates x y z, found " + std::to_string(row.size()) + " values");
    pts.emplace_back(number(row[0], file), number(row[1], file), number(row[2], file));
  }
  return pts;
}

std::vector<int> read_attachments(const fs::path& file, int num_nodes) {
  std::vector<int> out;
  for (const auto& tok : tokens(file)) {
    const double v = number(tok, file);
    if (v != std::floor(v) || v < 0 || v >= num_nodes)
      bad(file, tok.second, "attachment node index " + tok.first + " out of range, expected an integer 0.." +
                                std::to_string(num_nodes - 1));
    out.push_back(static_cast<int>(v));
  }
  if (out.empty()) throw InputError(file.string() + ": no attachment node indices");
  return out;
}

std::map<std::string, double> read_max_forces(const fs::path& file) {
  std::map<std::string, double> out;
  const auto t = tokens(file);
  if (t.size() % 2) bad(file, t.back().second, "expected \"NAME force_N\" pairs");
  for (size_t i = 0; i < t.size(); i += 2) {
    const double f = number(t[i + 1], file);
    if (f < 0) bad(file, t[i + 1].second, "negative maximum force " + t[i + 1].first + ", expected >= 0 N");
    out[t[i].first] = f;
  }
  return out;
}

std::string group_of(const std::string& name) {
  if (name.size() > 2 && (name.ends_with("_L") || name.ends_with("_R"))) return name.substr(0, name.size() - 2);
  return name;
}

// Fibre node ids -> point indices; ids outside the mesh are fixed points, matched to the extra rest rows by side
// (sign of y of the fibres' tongue nodes), in order of first use otherwise.
void assign_fibres(TongueModel& m, const MuscleFibres& fib, const FemMesh& fem, const fs::path& fibre_file) {
  std::unordered_map<long long, int> row;
  for (size_t i = 0; i < fem.node_ids.size(); ++i) row[fem.node_ids[i]] = static_cast<int>(i);
  std::map<long long, double> external_side;  // id -> sum of y of the tongue nodes on its fibres
  std::vector<long long> order;
  for (const auto& muscle : fib.fibres)
    for (const auto& f : muscle)
      for (int id : f)
        if (!row.count(id)) {
          if (!external_side.count(id)) order.push_back(id);
          for (int o : f)
            if (row.count(o)) external_side[id] += m.rest(row[o], 1);
        }
  if (order.size() > m.fixed_points.size())
    throw InputError(fibre_file.string() + ": " + std::to_string(order.size()) + " fibre node ids are not in the "
                     "mesh (first " + std::to_string(order.front()) + ") but the rest posture has only " +
                     std::to_string(m.fixed_points.size()) + " extra rows for fixed points");
  std::map<long long, int> point;
  std::vector<bool> used(m.fixed_points.size(), false);
  for (long long id : order) {
    int best = -1;
    for (size_t p = 0; p < m.fixed_points.size(); ++p)
      if (!used[p] && (best < 0 || (m.fixed_points[p].y() * external_side[id] > 0 &&
                                    m.fixed_points[static_cast<size_t>(best)].y() * external_side[id] <= 0)))
        best = static_cast<int>(p);
    used[static_cast<size_t>(best)] = true;
    point[id] = best;
  }
  for (size_t k = 0; k < m.muscles.size() && k < fib.fibres.size(); ++k)
    for (const auto& f : fib.fibres[k]) {
      std::vector<int> pts;
      for (int id : f) pts.push_back(row.count(id) ? row[id] : -1 - point[id]);
      m.muscles[k].fibres.push_back(std::move(pts));
    }
}

void map_surface(TongueModel& m, const fs::path& file, const TongueModelOptions& o) {
  m.surface = load_mesh(file);
  m.surface_nodes.resize(static_cast<size_t>(m.surface.num_vertices()));
  for (int v = 0; v < m.surface.num_vertices(); ++v) {
    Eigen::Index best = 0;
    const double d2 = (m.rest.rowwise() - m.surface.V.row(v)).rowwise().squaredNorm().minCoeff(&best);
    const double d = std::sqrt(d2);
    if (d > o.surface_match_tolerance_mm)
      throw InputError(file.string() + ": vertex " + std::to_string(v) + " is " + std::to_string(d) +
                       " mm from the nearest FEM node, expected <= " + std::to_string(o.surface_match_tolerance_mm) +
                       " mm (the surface must be made of the rest-posture nodes)");
    m.surface_match_error = std::max(m.surface_match_error, d);
    m.surface_nodes[static_cast<size_t>(v)] = static_cast<int>(best);
  }
}

}  // namespace

int orient_hexahedra(const MatrixX3d& nodes, std::vector<std::array<int, 8>>& hexes) {
  int flipped = 0;
  for (auto& c : hexes) {
    HexNodes x;
    for (int a = 0; a < 8; ++a) x.row(a) = nodes.row(c[a]);
    if (hex_centre_jacobian(x) < 0) {
      for (int a = 0; a < 4; ++a) std::swap(c[a], c[a + 4]);
      ++flipped;
    }
  }
  return flipped;
}

TongueModel load_tongue_model(const TongueModelFiles& f, const TongueModelOptions& o) {
  const fs::path dir = f.directory;
  const FemMesh fem = read_fem(dir / f.nodes, dir / f.elements);
  TongueModel m;
  const std::vector<Eigen::Vector3d> rest = read_points(dir / f.rest);
  const Eigen::Index n = fem.nodes.rows();
  if (static_cast<Eigen::Index>(rest.size()) < n)
    throw InputError((dir / f.rest).string() + ": " + std::to_string(rest.size()) + " rows, expected at least " +
                     std::to_string(n) + " (one per node of " + f.nodes + ")");
  m.rest.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) m.rest.row(i) = rest[static_cast<size_t>(i)].transpose();
  m.fixed_points.assign(rest.begin() + n, rest.end());
  m.hexes = fem.cells;
  m.reordered_hexes = orient_hexahedra(m.rest, m.hexes);
  m.min_rest_jacobian = std::numeric_limits<double>::infinity();
  for (const auto& c : m.hexes) {
    HexNodes x;
    for (int a = 0; a < 8; ++a) x.row(a) = m.rest.row(c[a]);
    m.min_rest_jacobian = std::min(m.min_rest_jacobian, hex_reference(x).min_jacobian);
  }
  if (!(m.min_rest_jacobian > 0))
    throw InputError((dir / f.elements).string() + ": an element is inverted at a Gauss point in the rest posture");

  const MuscleElementSets sets = read_muscle_element_sets(dir / f.element_sets);
  const MuscleFibres fib = read_muscle_fibres(dir / f.fibres);
  const auto forces = read_max_forces(dir / f.max_forces);
  std::unordered_map<long long, int> cell;
  for (size_t i = 0; i < fem.cell_ids.size(); ++i) cell[fem.cell_ids[i]] = static_cast<int>(i);
  if (fib.fibres.size() != sets.names.size())
    throw InputError((dir / f.fibres).string() + ": fibres for " + std::to_string(fib.fibres.size()) +
                     " muscles, expected " + std::to_string(sets.names.size()) + " (muscleName in " + f.element_sets + ")");
  for (const std::string& name : sets.names) {
    TongueMuscle mu;
    mu.name = name;
    mu.group = group_of(name);
    auto es = sets.elements.find(name);
    if (es == sets.elements.end())
      throw InputError((dir / f.element_sets).string() + ": muscle " + name + " has no CM," + name + ",ELEM component");
    for (int id : es->second) {
      auto c = cell.find(id);
      if (c == cell.end())
        throw InputError((dir / f.element_sets).string() + ": component " + name + " selects element " +
                         std::to_string(id) + ", which is not in " + f.elements);
      mu.elements.push_back(c->second);
    }
    auto fo = forces.find(mu.group);
    if (fo == forces.end())
      throw InputError((dir / f.max_forces).string() + ": no maximum force for muscle group " + mu.group);
    mu.max_force = fo->second * (mu.group == name ? 1.0 : 0.5);
    m.muscles.push_back(std::move(mu));
  }
  assign_fibres(m, fib, fem, dir / f.fibres);
  for (auto& mu : m.muscles) mu.fibre_tension = mu.fibres.empty() ? 0 : mu.max_force / static_cast<double>(mu.fibres.size());
  m.jaw_nodes = read_attachments(dir / f.jaw_attachments, static_cast<int>(n));
  m.hyoid_nodes = read_attachments(dir / f.hyoid_attachments, static_cast<int>(n));
  if (!f.surface.empty()) map_surface(m, f.surface, o);
  return m;
}

TriMesh tongue_surface(const TongueModel& model, const MatrixX3d& x) {
  TriMesh t = model.surface;
  for (int v = 0; v < t.num_vertices(); ++v) t.V.row(v) = x.row(model.surface_nodes[static_cast<size_t>(v)]);
  return t;
}

}  // namespace vtrecon
