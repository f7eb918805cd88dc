#include <vtrecon/cavity/compare_surfaces.hpp>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include <vtrecon/error.hpp>

namespace vtrecon {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

void validate(const TriMesh& m, const char* which) {
  const std::string w = std::string("compare: mesh ") + which + (m.name.empty() ? "" : " (" + m.name + ")");
  if (m.F.rows() == 0) throw InputError(w + ": no triangles; expected a triangle mesh");
  for (int i = 0; i < m.V.rows(); ++i)
    if (!m.V.row(i).allFinite()) throw InputError(w + ": vertex " + std::to_string(i) + " is not finite");
  if (m.F.minCoeff() < 0 || m.F.maxCoeff() >= m.V.rows())
    throw InputError(w + ": face index out of range [0, " + std::to_string(m.V.rows()) + ")");
}

SurfaceStats stats(const TriMesh& m) {
  SurfaceStats s;
  s.vertices = m.num_vertices();
  s.faces = m.num_faces();
  std::map<std::pair<int, int>, int> edges;
  for (int f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    s.area_mm2 += 0.5 * (b - a).cross(c - a).norm();
    s.volume_mm3 += a.dot(b.cross(c)) / 6.0;
    for (int k = 0; k < 3; ++k) {
      const int u = m.F(f, k), v = m.F(f, (k + 1) % 3);
      ++edges[{std::min(u, v), std::max(u, v)}];
    }
  }
  s.closed = !edges.empty() && std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; });
  return s;
}

std::vector<Triangle> triangles(const TriMesh& m) {
  std::vector<Triangle> t;
  t.reserve(m.F.rows());
  auto P = [&](int i) { return K::Point_3(m.V(i, 0), m.V(i, 1), m.V(i, 2)); };
  for (int f = 0; f < m.F.rows(); ++f) {
    Triangle tri(P(m.F(f, 0)), P(m.F(f, 1)), P(m.F(f, 2)));
    if (!tri.is_degenerate()) t.push_back(tri);
  }
  return t;
}

// Area-weighted samples: each triangle gets floor(area * density) points plus one with the fractional
// probability, uniform inside it; seeded, so repeated runs agree.
std::vector<K::Point_3> sample(const TriMesh& m, double area, const CompareOptions& o) {
  double density = o.samples_per_mm2;
  if (area > 0) density = std::clamp(density, o.min_samples / area, o.max_samples / area);
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<K::Point_3> pts;
  pts.reserve(static_cast<size_t>(area * density * 1.05) + 16);
  for (int f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const double expected = 0.5 * (b - a).cross(c - a).norm() * density;
    int n = static_cast<int>(expected);
    if (U(rng) < expected - n) ++n;
    for (int k = 0; k < n; ++k) {
      const double r1 = std::sqrt(U(rng)), r2 = U(rng);
      const Eigen::Vector3d p = (1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c;
      pts.emplace_back(p.x(), p.y(), p.z());
    }
  }
  return pts;
}

DistanceStats distances(const std::vector<K::Point_3>& pts, const Tree& tree, std::vector<double>& all) {
  DistanceStats s;
  s.samples = static_cast<int>(pts.size());
  if (pts.empty()) return s;
  std::vector<double> d(pts.size());
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    d[i] = std::sqrt(tree.squared_distance(pts[i]));
    sum += d[i];
    sum2 += d[i] * d[i];
    s.max = std::max(s.max, d[i]);
  }
  s.mean = sum / d.size();
  s.rms = std::sqrt(sum2 / d.size());
  all.insert(all.end(), d.begin(), d.end());
  const size_t k = static_cast<size_t>(std::ceil(0.95 * d.size())) - 1;
  std::nth_element(d.begin(), d.begin() + k, d.end());
  s.p95 = d[k];
  return s;
}

}  // namespace

SurfaceComparison compare_surfaces(const TriMesh& a, const TriMesh& b, const CompareOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(o.samples_per_mm2 > 0) || o.min_samples < 1 || o.max_samples < o.min_samples)
    throw InputError("compare: samples_per_mm2 must be > 0 and 1 <= min_samples <= max_samples");
  validate(a, "A");
  validate(b, "B");
  SurfaceComparison r;
  r.a = stats(a);
  r.b = stats(b);
  const std::vector<Triangle> ta = triangles(a), tb = triangles(b);
  if (ta.empty() || tb.empty()) throw InputError("compare: a mesh has only degenerate triangles");
  Tree tree_a(ta.begin(), ta.end()), tree_b(tb.begin(), tb.end());
  tree_a.accelerate_distance_queries();
  tree_b.accelerate_distance_queries();
  std::vector<double> all;
  r.a_to_b = distances(sample(a, r.a.area_mm2, o), tree_b, all);
  r.b_to_a = distances(sample(b, r.b.area_mm2, o), tree_a, all);
  if (!all.empty()) {
    double sum = 0;
    for (double d : all) sum += d;
    r.mean = sum / all.size();
    r.max = std::max(r.a_to_b.max, r.b_to_a.max);
    const size_t k = static_cast<size_t>(std::ceil(0.95 * all.size())) - 1;
    std::nth_element(all.begin(), all.begin() + k, all.end());
    r.p95 = all[k];
  }
  r.volume_error = r.b.volume_mm3 != 0 ? (r.a.volume_mm3 - r.b.volume_mm3) / r.b.volume_mm3 : 0.0;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

AreaFunctionError compare_area_functions(const AreaSamples& a, const AreaSamples& b) {
  for (const AreaSamples* f : {&a, &b}) {
    const char* which = f == &a ? "A" : "B";
    if (f->s_mm.size() < 2 || f->s_mm.size() != f->area_mm2.size())
      throw InputError(std::string("area function ") + which + ": " + std::to_string(f->s_mm.size()) +
                       " samples; expected at least 2 (s_mm, area_mm2) pairs");
    for (size_t i = 1; i < f->s_mm.size(); ++i)
      if (!(f->s_mm[i] > f->s_mm[i - 1]))
        throw InputError(std::string("area function ") + which + ": s_mm not increasing at row " +
                         std::to_string(i) + "; expected samples ordered from the glottis to the lips");
  }
  AreaFunctionError e;
  double sum = 0, sum2 = 0, rel = 0;
  for (size_t i = 0; i < a.s_mm.size(); ++i) {
    const double s = a.s_mm[i];
    if (s < b.s_mm.front() || s > b.s_mm.back()) continue;
    const size_t k = std::min<size_t>(
        std::upper_bound(b.s_mm.begin(), b.s_mm.end(), s) - b.s_mm.begin(), b.s_mm.size() - 1);
    const double f = (s - b.s_mm[k - 1]) / (b.s_mm[k] - b.s_mm[k - 1]);
    const double ref = (1 - f) * b.area_mm2[k - 1] + f * b.area_mm2[k];
    const double d = std::abs(a.area_mm2[i] - ref);
    sum += d;
    sum2 += d * d;
    e.max_abs_mm2 = std::max(e.max_abs_mm2, d);
    const double rr = ref > 0 ? d / ref : 0.0;
    rel += rr;
    e.max_rel = std::max(e.max_rel, rr);
    ++e.samples;
  }
  if (e.samples > 0) {
    e.mean_abs_mm2 = sum / e.samples;
    e.rms_mm2 = std::sqrt(sum2 / e.samples);
    e.mean_rel = rel / e.samples;
  }
  return e;
}

AreaSamples load_area_samples_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open area function CSV");
  std::string line;
  int col_s = -1, col_a = -1, lineno = 0;
  AreaSamples f;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) {
      c.erase(0, c.find_first_not_of(" \t\r"));
      c.erase(c.find_last_not_of(" \t\r") + 1);
      out.push_back(c);
    }
    return out;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = split(line);
    if (col_s < 0) {
      for (size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == "s_mm") col_s = static_cast<int>(i);
        if (cells[i] == "area_mm2") col_a = static_cast<int>(i);
      }
      if (col_s < 0 || col_a < 0)
        throw InputError(file.string() + ":" + std::to_string(lineno) +
                         ": header lacks columns \"s_mm\" and \"area_mm2\"; found \"" + line + "\"");
      continue;
    }
    const int need = std::max(col_s, col_a);
    if (static_cast<int>(cells.size()) <= need)
      throw InputError(file.string() + ":" + std::to_string(lineno) + ": " + std::to_string(cells.size()) +
                       " columns; expected at least " + std::to_string(need + 1));
    try {
      size_t used = 0;
      const double s = std::stod(cells[col_s], &used);
      if (used != cells[col_s].size()) throw std::invalid_argument("trailing");
      const double a = std::stod(cells[col_a], &used);
      if (used != cells[col_a].size()) throw std::invalid_argument("trailing");
      if (!std::isfinite(s) || !std::isfinite(a)) throw std::invalid_argument("non-finite");
      f.s_mm.push_back(s);
      f.area_mm2.push_back(a);
    } catch (const std::exception&) {
      throw InputError(file.string() + ":" + std::to_string(lineno) + ": \"" + line +
                       "\": expected finite numbers in columns s_mm and area_mm2");
    }
  }
  if (col_s < 0) throw InputError(file.string() + ": empty; expected a header with s_mm,area_mm2 and rows");
  return f;
}

nlohmann::json to_json(const SurfaceComparison& c) {
  auto dist = [](const DistanceStats& d) {
    return nlohmann::json{{"samples", d.samples}, {"mean_mm", d.mean}, {"rms_mm", d.rms}, {"p95_mm", d.p95},
                          {"max_mm", d.max}};
  };
  auto surf = [](const SurfaceStats& s) {
    return nlohmann::json{{"vertices", s.vertices}, {"faces", s.faces},  {"area_mm2", s.area_mm2},
                          {"volume_mm3", s.volume_mm3}, {"closed", s.closed}};
  };
  nlohmann::json j{{"a", surf(c.a)},
                   {"b", surf(c.b)},
                   {"a_to_b", dist(c.a_to_b)},
                   {"b_to_a", dist(c.b_to_a)},
                   {"mean_mm", c.mean},
                   {"p95_mm", c.p95},
                   {"max_mm", c.max},
                   {"volume_error", c.volume_error},
                   {"seconds", c.seconds}};
  if (c.area_function) {
    const AreaFunctionError& e = *c.area_function;
    j["area_function"] = {{"samples", e.samples},         {"mean_abs_mm2", e.mean_abs_mm2},
                          {"rms_mm2", e.rms_mm2},         {"max_abs_mm2", e.max_abs_mm2},
                          {"mean_rel", e.mean_rel},       {"max_rel", e.max_rel}};
  }
  return j;
}

}  // namespace vtrecon
