#include <vtrecon/geom/slice_mesh.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vtrecon/error.hpp>

namespace vtrecon {

namespace {

// The signed distance exactly as EmbreeScene::triangles_near_plane evaluates it (same expression, same order), so a
// triangle the slicer considers crossed is never one the BVH query left out.
inline double side(const Eigen::Vector3d& n, double d, const double* p) {
  return n.x() * p[0] + n.y() * p[1] + n.z() * p[2] - d;
}

inline std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

struct Segment {
  std::uint64_t from, to;  // edge keys, oriented so the material is on the left
  int triangle;
};

struct EndRef {
  std::uint64_t key;
  int segment;
  bool is_start;
};

class GeometryCutter {
 public:
  GeometryCutter(const double* V, const int* F, const Plane& plane, int articulator)
      : V_(V), F_(F), plane_(plane), d_(plane.normal.dot(plane.origin)), articulator_(articulator) {}

  void add_triangle(int t) {
    const int* f = F_ + 3 * static_cast<size_t>(t);
    double s[3];
    bool pos[3];
    for (int k = 0; k < 3; ++k) {
      s[k] = side(plane_.normal, d_, V_ + 3 * static_cast<size_t>(f[k]));
      pos[k] = s[k] >= 0.0;  // 0 counts as positive: the symbolic perturbation of the header
    }
    const int npos = pos[0] + pos[1] + pos[2];
    if (npos == 0 || npos == 3) return;
    // The lone vertex k is the one on the side of which there is only one vertex.
    int k = 0;
    for (int i = 0; i < 3; ++i)
      if ((npos == 1) == pos[i]) k = i;
    const int a = f[k], b = f[(k + 1) % 3], c = f[(k + 2) % 3];
    const std::uint64_t leaving = edge_key(a, b), entering = edge_key(c, a);
    // Derived from t = normal x N for a counter-clockwise triangle: a positive lone vertex runs from its leaving
    // edge to its entering edge, a negative one the other way round.
    if (pos[k]) segments_.push_back({leaving, entering, t});
    else segments_.push_back({entering, leaving, t});
  }

  // Chains the segments; appends the polylines to `out`.
  void chain(std::vector<SlicePolyline>& out, SliceDiagnostics& diag, const SliceOptions& opt) {
    if (segments_.empty()) return;
    std::vector<EndRef> ends;
    ends.reserve(2 * segments_.size());
    for (int i = 0; i < static_cast<int>(segments_.size()); ++i) {
      ends.push_back({segments_[i].from, i, true});
      ends.push_back({segments_[i].to, i, false});
    }
    std::sort(ends.begin(), ends.end(), [](const EndRef& x, const EndRef& y) { return x.key < y.key; });
    // Group ends by key: group_of_[2*i + (start ? 0 : 1)] -> group index; group point computed once per key.
    std::vector<int> group_of(2 * segments_.size());
    std::vector<int> group_begin;
    std::vector<Eigen::Vector3d> group_point;
    for (size_t i = 0; i < ends.size(); ++i) {
      if (i == 0 || ends[i].key != ends[i - 1].key) {
        group_begin.push_back(static_cast<int>(i));
        group_point.push_back(edge_point(ends[i].key));
      }
      group_of[2 * ends[i].segment + (ends[i].is_start ? 0 : 1)] = static_cast<int>(group_begin.size()) - 1;
    }
    group_begin.push_back(static_cast<int>(ends.size()));
    for (size_t g = 0; g + 1 < group_begin.size(); ++g)
      if (group_begin[g + 1] - group_begin[g] > 2) ++diag.branch_points;

    std::vector<char> used(segments_.size(), 0);
    // Next unused segment at group g and the group at its other end. Prefers the segment whose orientation agrees
    // with the walk (starting at g when walking forwards, ending at g when walking backwards); takes the other kind
    // when the mesh is not consistently oriented there.
    auto next_at = [&](int g, bool want_start, int& seg, int& other) {
      int pick = -1;
      for (int i = group_begin[g]; i < group_begin[g + 1]; ++i) {
        if (used[ends[i].segment]) continue;
        if (ends[i].is_start == want_start) {
          pick = i;
          break;
        }
        if (pick < 0) pick = i;
      }
      if (pick < 0) return false;
      seg = ends[pick].segment;
      other = group_of[2 * seg + (ends[pick].is_start ? 1 : 0)];
      return true;
    };

    for (int s0 = 0; s0 < static_cast<int>(segments_.size()); ++s0) {
      if (used[s0]) continue;
      used[s0] = 1;
      std::vector<int> groups = {group_of[2 * s0], group_of[2 * s0 + 1]};
      bool closed = false;
      // Forward from the end of s0.
      for (;;) {
        const int g = groups.back();
        if (g == groups.front() && groups.size() > 2) {
          closed = true;
          break;
        }
        int seg, other;
        if (!next_at(g, true, seg, other)) break;
        used[seg] = 1;
        groups.push_back(other);
      }
      if (!closed) {
        // Backward from the start of s0: collect, then prepend.
        std::vector<int> back;
        int g = groups.front();
        for (;;) {
          int seg;
          if (!next_at(g, false, seg, g)) break;
          used[seg] = 1;
          back.push_back(g);
        }
        groups.insert(groups.begin(), back.rbegin(), back.rend());
      } else {
        groups.pop_back();
      }
      SlicePolyline pl;
      pl.closed = closed;
      pl.articulator = articulator_;
      const Eigen::Vector3d* prev = nullptr;
      for (int g : groups) {
        const Eigen::Vector3d& p = group_point[g];
        if (prev && p == *prev) continue;  // zero-length piece where the plane passes through a vertex
        pl.points.push_back(plane_.to_2d(p));
        prev = &p;
      }
      if (closed && pl.points.size() > 1 && group_point[groups.front()] == *prev) pl.points.pop_back();
      const int segs = closed ? static_cast<int>(pl.points.size()) : static_cast<int>(pl.points.size()) - 1;
      // A closed chain needs 3 distinct points to enclose anything: 2 means the plane only touches an edge.
      if ((closed && pl.points.size() < 3) || (!closed && pl.points.size() < 2) || segs < opt.min_segments) continue;
      out.push_back(std::move(pl));
    }
  }

  int triangles_with_segments() const { return static_cast<int>(segments_.size()); }

 private:
  Eigen::Vector3d vertex(int i) const {
    const double* p = V_ + 3 * static_cast<size_t>(i);
    return {p[0], p[1], p[2]};
  }
  // Intersection of edge (a, b) with the plane, evaluated from the negative end so both triangles sharing the edge
  // agree bit for bit; a vertex exactly on the plane is returned as is.
  Eigen::Vector3d edge_point(std::uint64_t key) const {
    int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    double sa = side(plane_.normal, d_, V_ + 3 * static_cast<size_t>(a));
    double sb = side(plane_.normal, d_, V_ + 3 * static_cast<size_t>(b));
    if (sa >= 0.0) {
      std::swap(a, b);
      std::swap(sa, sb);
    }
    if (sb == 0.0) return vertex(b);
    const double w = sa / (sa - sb);
    return vertex(a) + w * (vertex(b) - vertex(a));
  }

  const double* V_;
  const int* F_;
  const Plane& plane_;
  double d_;
  int articulator_;
  std::vector<Segment> segments_;
};

// Joins open chains of one articulator whose ends coincide (unwelded meshes).
void join_open_ends(std::vector<SlicePolyline>& chains, size_t first, double tol, SliceDiagnostics& diag) {
  if (tol <= 0.0) return;
  const double tol2 = tol * tol;
  bool changed = true;
  while (changed) {
    changed = false;
    for (size_t i = first; i < chains.size() && !changed; ++i) {
      SlicePolyline& a = chains[i];
      if (a.closed) continue;
      if (a.points.size() > 2 && (a.points.back() - a.points.front()).squaredNorm() <= tol2) {
        a.points.pop_back();
        a.closed = true;
        ++diag.joined_ends;
        changed = true;
        break;
      }
      for (size_t j = first; j < chains.size() && !changed; ++j) {
        if (j == i || chains[j].closed) continue;
        SlicePolyline& b = chains[j];
        const bool tail_head = (a.points.back() - b.points.front()).squaredNorm() <= tol2;
        const bool tail_tail = !tail_head && (a.points.back() - b.points.back()).squaredNorm() <= tol2;
        if (!tail_head && !tail_tail) continue;
        if (tail_tail) std::reverse(b.points.begin(), b.points.end());
        a.points.insert(a.points.end(), b.points.begin() + 1, b.points.end());
        chains.erase(chains.begin() + static_cast<long>(j));
        ++diag.joined_ends;
        changed = true;
      }
    }
  }
}

void check_plane(const Plane& plane) {
  const double nn = plane.normal.norm();
  if (!std::isfinite(nn) || std::abs(nn - 1.0) > 1e-6 || !std::isfinite(plane.origin.sum()))
    throw InputError("slice: the plane needs a finite origin and a unit normal (use Plane::from_normal)");
}

void finish(SliceResult& r, std::chrono::steady_clock::time_point t0) {
  for (const SlicePolyline& c : r.slice.chains) {
    (c.closed ? r.diagnostics.closed_chains : r.diagnostics.open_chains)++;
  }
  r.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

SliceResult slice_mesh(const MeshView& mesh, const Plane& plane, int articulator, const SliceOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  check_plane(plane);
  if (mesh.num_faces > 0 && (!mesh.faces || !mesh.vertices))
    throw InputError("slice_mesh: the mesh has faces but no vertex or face data");
  for (int i = 0; i < 3 * mesh.num_faces; ++i)
    if (mesh.faces[i] < 0 || mesh.faces[i] >= mesh.num_vertices)
      throw InputError("slice_mesh: face " + std::to_string(i / 3) + " refers to vertex " +
                       std::to_string(mesh.faces[i]) + ", expected 0.." + std::to_string(mesh.num_vertices - 1));
  SliceResult r;
  r.slice.plane = plane;
  GeometryCutter cut(mesh.vertices, mesh.faces, plane, articulator);
  for (int t = 0; t < mesh.num_faces; ++t) cut.add_triangle(t);
  r.diagnostics.triangles_tested = mesh.num_faces;
  r.diagnostics.segments = cut.triangles_with_segments();
  cut.chain(r.slice.chains, r.diagnostics, options);
  join_open_ends(r.slice.chains, 0, options.join_tolerance, r.diagnostics);
  finish(r, t0);
  return r;
}

SliceResult slice_scene(const EmbreeScene& scene, const Plane& plane, const SliceOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  check_plane(plane);
  SliceResult r;
  r.slice.plane = plane;
  const std::vector<EmbreeScene::TriangleRef> near = scene.triangles_near_plane(plane.normal, plane.normal.dot(plane.origin));
  r.diagnostics.triangles_tested = static_cast<int>(near.size());
  for (size_t i = 0; i < near.size();) {
    const int g = near[i].geometry;
    GeometryCutter cut(scene.vertices(g).data(), scene.faces(g).data(), plane, g);
    for (; i < near.size() && near[i].geometry == g; ++i) cut.add_triangle(near[i].primitive);
    r.diagnostics.segments += cut.triangles_with_segments();
    const size_t first = r.slice.chains.size();
    cut.chain(r.slice.chains, r.diagnostics, options);
    join_open_ends(r.slice.chains, first, options.join_tolerance, r.diagnostics);
  }
  finish(r, t0);
  return r;
}

}  // namespace vtrecon
