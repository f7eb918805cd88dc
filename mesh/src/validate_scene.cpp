#include <vtrecon/mesh/validate_scene.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/check.hpp>

namespace vtrecon {
namespace {

std::string who(const Articulator& a) { return "articulator '" + a.name + "' (" + a.file.string() + ")"; }

std::string num(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

Eigen::AlignedBox3d scene_box(const Scene& scene) {
  Eigen::AlignedBox3d box;
  for (const Articulator& a : scene.articulators)
    for (int i = 0; i < a.mesh.num_vertices(); ++i) box.extend(a.mesh.V.row(i).transpose());
  box.extend(scene.landmarks.glottis);
  box.extend(scene.landmarks.lips);
  return box;
}

void check_extent(const Scene& scene, const SceneValidationOptions& o, std::vector<std::string>& out) {
  const Eigen::AlignedBox3d box = scene_box(scene);
  const double extent = box.diagonal().norm();
  const double landmarks = (scene.landmarks.lips - scene.landmarks.glottis).norm();
  if (!std::isfinite(extent) || extent > o.max_extent_mm)
    out.push_back("the scene extends over " + num(extent) + " mm (articulators and landmarks), expected at most " +
                  num(o.max_extent_mm) + " mm: wrong units, or a point far from the head?");
  else if (extent < o.min_extent_mm)
    out.push_back("the scene extends over only " + num(extent) + " mm, expected at least " + num(o.min_extent_mm) +
                  " mm: are the meshes in metres or cm declared as mm (\"units\")?");
  if (landmarks > o.max_extent_mm)
    out.push_back("the landmarks glottis and lips are " + num(landmarks) + " mm apart, expected at most " +
                  num(o.max_extent_mm) + " mm");
}

// Faces with the same three vertices (any order): the first pair found.
void check_duplicate_faces(const Articulator& a, std::vector<std::string>& out) {
  std::unordered_map<std::uint64_t, std::vector<int>> seen;
  int duplicates = 0, first = -1, second = -1;
  const auto& F = a.mesh.F;
  for (int f = 0; f < F.rows(); ++f) {
    std::array<int, 3> v = {F(f, 0), F(f, 1), F(f, 2)};
    std::sort(v.begin(), v.end());
    const std::uint64_t key = (static_cast<std::uint64_t>(v[0]) * 0x9E3779B97F4A7C15ull) ^
                              (static_cast<std::uint64_t>(v[1]) << 21) ^ static_cast<std::uint64_t>(v[2]);
    auto& bucket = seen[key];
    bool dup = false;
    for (int g : bucket) {
      std::array<int, 3> w = {F(g, 0), F(g, 1), F(g, 2)};
      std::sort(w.begin(), w.end());
      if (w == v) {
        dup = true;
        if (first < 0) first = g, second = f;
        break;
      }
    }
    if (dup) ++duplicates;
    else bucket.push_back(f);
  }
  if (duplicates > 0)
    out.push_back(who(a) + ": " + std::to_string(duplicates) + " duplicate faces (face " + std::to_string(second) +
                  " repeats face " + std::to_string(first) + "), expected every face once");
}

// Edges shared by more than max_faces faces: the first one found (sorted edge keys, no hash map: 5M-face meshes).
void check_fans(const Articulator& a, int max_faces, std::vector<std::string>& out) {
  const auto& F = a.mesh.F;
  std::vector<std::uint64_t> keys;
  keys.reserve(static_cast<size_t>(F.rows()) * 3);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto u = static_cast<std::uint32_t>(std::min(F(f, k), F(f, (k + 1) % 3)));
      const auto v = static_cast<std::uint32_t>(std::max(F(f, k), F(f, (k + 1) % 3)));
      keys.push_back((static_cast<std::uint64_t>(u) << 32) | v);
    }
  std::sort(keys.begin(), keys.end());
  int fans = 0, worst = 0;
  std::uint64_t worst_key = 0;
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    const int n = static_cast<int>(j - i);
    if (n > max_faces) {
      ++fans;
      if (n > worst) worst = n, worst_key = keys[i];
    }
    i = j;
  }
  if (fans > 0)
    out.push_back(who(a) + ": " + std::to_string(fans) + " non-manifold fans (edge " +
                  std::to_string(worst_key >> 32) + "-" + std::to_string(worst_key & 0xffffffffu) + " is shared by " +
                  std::to_string(worst) + " faces), expected at most " + std::to_string(max_faces) +
                  " faces on an edge");
}

void check_articulator(const Articulator& a, const SceneValidationOptions& o, std::vector<std::string>& out) {
  CheckOptions co;
  co.self_intersections = o.max_self_intersection_fraction >= 0;
  const MeshCheck c = check_mesh(a.mesh, co);
  if (c.faces > 0 && c.degenerate_faces == c.faces) {
    out.push_back(who(a) + ": all " + std::to_string(c.faces) +
                  " faces are degenerate (zero area), expected a surface");
    return;
  }
  if (o.reject_duplicate_faces) check_duplicate_faces(a, out);
  if (o.max_faces_per_edge > 0) check_fans(a, o.max_faces_per_edge, out);
  if (o.max_self_intersection_fraction >= 0 && c.faces > 0 &&
      c.self_intersections > o.max_self_intersection_fraction * c.faces)
    out.push_back(who(a) + ": the surface intersects itself (" + std::to_string(c.self_intersections) +
                  " crossing face pairs in " + std::to_string(c.faces) + " faces), expected at most " +
                  num(100 * o.max_self_intersection_fraction) + "% of the faces crossing");
  if (o.reject_inverted && c.closed && c.manifold && c.oriented && c.volume < 0)
    out.push_back(who(a) + ": the faces point inwards (a closed surface enclosing " + num(c.volume) +
                  " mm^3), expected outward normals: reverse the face orientation");
}

// Generalised winding number of a closed mesh about p (1 inside, 0 outside), by the solid angles of its faces.
double winding_number(const TriMesh& m, const Eigen::Vector3d& p) {
  double sum = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)).transpose() - p, b = m.V.row(m.F(f, 1)).transpose() - p,
                          c = m.V.row(m.F(f, 2)).transpose() - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double det = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(det, den);
  }
  return sum / (4.0 * std::numbers::pi);
}

void check_landmarks_inside(const Scene& scene, std::vector<std::string>& out) {
  CheckOptions co;
  co.self_intersections = false;
  for (const Articulator& a : scene.articulators) {
    if (a.mesh.num_faces() == 0 || !check_mesh(a.mesh, co).closed) continue;
    if (std::abs(winding_number(a.mesh, scene.landmarks.glottis)) > 0.5 &&
        std::abs(winding_number(a.mesh, scene.landmarks.lips)) > 0.5)
      out.push_back(who(a) + " contains both landmarks (glottis and lips), expected them in the air of the tract");
  }
}

double distance_to_vertices(const TriMesh& m, const Eigen::Vector3d& p) {
  double best = INFINITY;
  for (int i = 0; i < m.num_vertices(); ++i) best = std::min(best, (m.V.row(i).transpose() - p).squaredNorm());
  return std::sqrt(best);
}

void check_swapped_landmarks(const Scene& scene, std::vector<std::string>& out) {
  const Articulator *larynx = nullptr, *lips = nullptr;
  for (const Articulator& a : scene.articulators) {
    if (a.role == Role::larynx && !larynx && a.mesh.num_vertices() > 0) larynx = &a;
    if (a.role == Role::lips && !lips && a.mesh.num_vertices() > 0) lips = &a;
  }
  if (!larynx || !lips) return;
  const Eigen::Vector3d& g = scene.landmarks.glottis;
  const Eigen::Vector3d& l = scene.landmarks.lips;
  if (distance_to_vertices(larynx->mesh, g) > distance_to_vertices(larynx->mesh, l) &&
      distance_to_vertices(lips->mesh, l) > distance_to_vertices(lips->mesh, g))
    out.push_back("the landmarks look swapped: /landmarks/glottis is nearer the lips articulator '" + lips->name +
                  "' and /landmarks/lips nearer the larynx '" + larynx->name + "', expected the reverse");
}

void check_identical(const Scene& scene, std::vector<std::string>& out) {
  const auto& arts = scene.articulators;
  for (size_t i = 0; i < arts.size(); ++i)
    for (size_t j = i + 1; j < arts.size(); ++j) {
      const TriMesh &a = arts[i].mesh, &b = arts[j].mesh;
      if (a.num_faces() > 0 && a.V.rows() == b.V.rows() && a.F.rows() == b.F.rows() && a.V == b.V && a.F == b.F)
        out.push_back("articulators '" + arts[i].name + "' and '" + arts[j].name +
                      "' are identical (same vertices and faces), expected distinct meshes");
    }
}

}  // namespace

std::vector<std::string> scene_problems(const Scene& scene, const SceneValidationOptions& options) {
  std::vector<std::string> out;
  check_extent(scene, options, out);
  for (const Articulator& a : scene.articulators) check_articulator(a, options, out);
  if (options.reject_identical_articulators) check_identical(scene, out);
  if (options.reject_landmarks_inside) check_landmarks_inside(scene, out);
  if (options.reject_swapped_landmarks) check_swapped_landmarks(scene, out);
  return out;
}

void validate_scene(const Scene& scene, const SceneValidationOptions& options) {
  const std::vector<std::string> problems = scene_problems(scene, options);
  if (problems.empty()) return;
  std::string msg = (scene.source.empty() ? std::string("scene") : scene.source.string()) + ": ";
  for (size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : "") + problems[i];
  throw InputError(msg);
}

}  // namespace vtrecon
