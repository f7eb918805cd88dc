#include <vtrecon/mesh/weld.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

namespace vtrecon {

namespace {

struct KeyHash {
  size_t operator()(const std::array<std::int64_t, 3>& k) const {
    size_t h = 1469598103934665603ull;
    for (auto v : k) h = (h ^ static_cast<size_t>(v)) * 1099511628211ull + (h >> 29);
    return h;
  }
};

std::int64_t bits_of(double x) {
  if (x == 0.0) x = 0.0;  // -0 and +0 are the same position
  std::int64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// representative[i] = index (in input) of the vertex i is merged onto.
std::vector<int> exact_representatives(const MatrixX3d& V) {
  std::unordered_map<std::array<std::int64_t, 3>, int, KeyHash> first;
  first.reserve(static_cast<size_t>(V.rows()) * 2);
  std::vector<int> rep(V.rows());
  for (int i = 0; i < V.rows(); ++i) {
    auto [it, inserted] = first.try_emplace({bits_of(V(i, 0)), bits_of(V(i, 1)), bits_of(V(i, 2))}, i);
    rep[i] = it->second;
  }
  return rep;
}

std::vector<int> tolerant_representatives(const MatrixX3d& V, double tol) {
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, KeyHash> grid;
  std::vector<int> rep(V.rows());
  const double tol2 = tol * tol;
  auto cell = [&](int i) {
    return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor(V(i, 0) / tol)),
                                       static_cast<std::int64_t>(std::floor(V(i, 1) / tol)),
                                       static_cast<std::int64_t>(std::floor(V(i, 2) / tol))};
  };
  for (int i = 0; i < V.rows(); ++i) {
    const auto c = cell(i);
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int j : it->second)
            if ((V.row(i) - V.row(j)).squaredNorm() <= tol2) {
              found = j;
              break;
            }
        }
    if (found >= 0) {
      rep[i] = found;
    } else {
      rep[i] = i;
      grid[c].push_back(i);  // only representatives are searched: merging never chains
    }
  }
  return rep;
}

}  // namespace

WeldResult weld_vertices(const TriMesh& mesh, const WeldOptions& options) {
  const MatrixX3d& V = mesh.V;
  const std::vector<int> rep =
      options.tolerance_mm > 0 ? tolerant_representatives(V, options.tolerance_mm) : exact_representatives(V);
  WeldResult r;
  for (int i = 0; i < V.rows(); ++i)
    if (rep[i] != i) ++r.merged_vertices;

  std::vector<int> keep_face;
  keep_face.reserve(mesh.F.rows());
  for (int f = 0; f < mesh.F.rows(); ++f) {
    const int a = rep[mesh.F(f, 0)], b = rep[mesh.F(f, 1)], c = rep[mesh.F(f, 2)];
    if (options.remove_collapsed_faces && (a == b || b == c || a == c)) {
      ++r.collapsed_faces;
      continue;
    }
    keep_face.push_back(f);
  }

  // Surviving vertices keep their input order, so welding an already welded mesh changes nothing.
  std::vector<char> used(V.rows(), options.remove_unreferenced ? 0 : 1);
  for (int f : keep_face)
    for (int k = 0; k < 3; ++k) used[rep[mesh.F(f, k)]] = 1;
  std::vector<int> new_index(V.rows(), -1);
  int n = 0;
  for (int i = 0; i < V.rows(); ++i) {
    if (rep[i] != i) continue;
    if (used[i])
      new_index[i] = n++;
    else
      ++r.unreferenced_vertices;
  }

  r.mesh.name = mesh.name;
  r.mesh.V.resize(n, 3);
  for (int i = 0; i < V.rows(); ++i)
    if (rep[i] == i && new_index[i] >= 0) r.mesh.V.row(new_index[i]) = V.row(i);
  r.mesh.F.resize(static_cast<Eigen::Index>(keep_face.size()), 3);
  const bool labelled = mesh.labels.size() == mesh.F.rows() && mesh.F.rows() > 0;
  if (labelled) r.mesh.labels.resize(static_cast<Eigen::Index>(keep_face.size()));
  for (size_t k = 0; k < keep_face.size(); ++k) {
    const int f = keep_face[k];
    for (int c = 0; c < 3; ++c) r.mesh.F(static_cast<Eigen::Index>(k), c) = new_index[rep[mesh.F(f, c)]];
    if (labelled) r.mesh.labels(static_cast<Eigen::Index>(k)) = mesh.labels(f);
  }
  return r;
}

}  // namespace vtrecon
