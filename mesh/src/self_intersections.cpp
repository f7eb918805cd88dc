// The only CGAL translation unit of mesh/ checks: exact predicates (Epick) on the face pairs whose bounding boxes
// overlap, found with a uniform grid.
#include <vtrecon/mesh/self_intersections.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>

namespace vtrecon {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_3;

struct Box {
  std::array<double, 3> lo, hi;
  int face;
};

// Calls test(a, b) once for every pair of boxes that overlap (closed boxes, touching counts). A surface's boxes are
// small and local, so a uniform grid of cells about the size of a typical box holds a handful per cell; a pair is
// tested only in the cell holding the low corner of the boxes' intersection, which both boxes reach, so exactly
// once. This replaced CGAL::box_self_intersection_d (the same pairs; check_mesh on the 33.7k-face reconstructed
// phantom went from 46 ms to 34.5 ms, 31 ms with the plane filter below), whose streaming segment tree suits few
// large boxes.
template <class Test>
void for_each_overlapping_pair(const std::vector<Box>& boxes, Test&& test) {
  const int n = static_cast<int>(boxes.size());
  if (n < 2) return;
  std::array<double, 3> lo = boxes[0].lo, hi = boxes[0].hi;
  std::vector<double> extent(n);
  for (int k = 0; k < n; ++k) {
    double e = 0.0;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], boxes[k].lo[a]);
      hi[a] = std::max(hi[a], boxes[k].hi[a]);
      e = std::max(e, boxes[k].hi[a] - boxes[k].lo[a]);
    }
    extent[k] = e;
  }
  // Cells the size of the median box extent (1x ran faster than 1.5x or 3x), coarsened until there are at most ~4 cells per box.
  std::nth_element(extent.begin(), extent.begin() + n / 2, extent.end());
  double cell = std::max(1.0 * extent[n / 2], 1e-300);
  std::array<long, 3> dim{};
  for (;;) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) {
      dim[a] = std::max(1L, static_cast<long>(std::ceil((hi[a] - lo[a]) / cell)));
      cells *= static_cast<double>(dim[a]);
    }
    if (cells <= 4.0 * n + 64) break;
    cell *= 1.5;
  }
  auto index = [&](int a, double x) {
    return std::clamp(static_cast<long>(std::floor((x - lo[a]) / cell)), 0L, dim[a] - 1);
  };
  auto cell_id = [&](long i, long j, long k) { return (k * dim[1] + j) * dim[0] + i; };
  const long ncell = dim[0] * dim[1] * dim[2];
  // Per box its range of cells. The cell of the low corner of two boxes' intersection is the per-axis max of their
  // low cells (index() is monotone), so the once-per-pair rule needs no floating-point work in the pair loop.
  std::vector<std::array<int, 6>> range(n);
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < 3; ++a) {
      range[b][a] = static_cast<int>(index(a, boxes[b].lo[a]));
      range[b][3 + a] = static_cast<int>(index(a, boxes[b].hi[a]));
    }
  std::vector<int> start(static_cast<size_t>(ncell) + 1, 0);
  auto each_cell = [&](int b, auto&& f) {
    const std::array<int, 6>& r = range[b];
    for (long k = r[2]; k <= r[5]; ++k)
      for (long j = r[1]; j <= r[4]; ++j)
        for (long i = r[0]; i <= r[3]; ++i) f(cell_id(i, j, k));
  };
  for (int b = 0; b < n; ++b) each_cell(b, [&](long c) { ++start[c + 1]; });
  for (long c = 0; c < ncell; ++c) start[c + 1] += start[c];
  std::vector<int> items(static_cast<size_t>(start[ncell]));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int b = 0; b < n; ++b) each_cell(b, [&](long c) { items[fill[c]++] = b; });
  }
  for (long k = 0; k < dim[2]; ++k)
    for (long j = 0; j < dim[1]; ++j)
      for (long i = 0; i < dim[0]; ++i) {
        const long c = cell_id(i, j, k);
        for (int p = start[c]; p < start[c + 1]; ++p) {
          const Box& x = boxes[items[p]];
          const std::array<int, 6>& rx = range[items[p]];
          for (int q = p + 1; q < start[c + 1]; ++q) {
            const std::array<int, 6>& ry = range[items[q]];
            if (std::max(rx[0], ry[0]) != i || std::max(rx[1], ry[1]) != j || std::max(rx[2], ry[2]) != k) continue;
            const Box& y = boxes[items[q]];
            if (x.lo[0] <= y.hi[0] && y.lo[0] <= x.hi[0] && x.lo[1] <= y.hi[1] && y.lo[1] <= x.hi[1] &&
                x.lo[2] <= y.hi[2] && y.lo[2] <= x.hi[2])
              test(x.face, y.face);
          }
        }
      }
}

// Contiguous copies: TriMesh's matrices are column-major, so a vertex's or a face's three numbers lie in three
// places in memory, and the pair tests read them at random.
struct Faces {
  std::vector<P> pts;
  std::vector<Eigen::Vector3d> xyz;
  std::vector<std::array<int, 3>> tri;
};

Faces contiguous_faces(const TriMesh& mesh) {
  const Eigen::Index nf = mesh.F.rows();
  Faces d;
  d.pts.resize(static_cast<size_t>(mesh.V.rows()));
  d.xyz.resize(static_cast<size_t>(mesh.V.rows()));
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    d.xyz[i] = mesh.V.row(i).transpose();
    d.pts[i] = P(d.xyz[i].x(), d.xyz[i].y(), d.xyz[i].z());
  }
  d.tri.resize(static_cast<size_t>(nf));
  for (Eigen::Index f = 0; f < nf; ++f) d.tri[f] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
  return d;
}

// The bounding box of every face that can intersect another: not skipped, not degenerate (repeated or collinear
// vertices).
std::vector<Box> face_boxes(const Faces& d, const std::vector<char>* skip) {
  const Eigen::Index nf = static_cast<Eigen::Index>(d.tri.size());
  std::vector<Box> boxes;
  boxes.reserve(static_cast<size_t>(nf));
  for (Eigen::Index f = 0; f < nf; ++f) {
    if (skip && (*skip)[f]) continue;
    const auto [a, b, c] = d.tri[f];
    if (a == b || b == c || a == c) continue;
    if (CGAL::collinear(d.pts[a], d.pts[b], d.pts[c])) continue;
    Box bx{{d.xyz[a].x(), d.xyz[a].y(), d.xyz[a].z()}, {d.xyz[a].x(), d.xyz[a].y(), d.xyz[a].z()}, static_cast<int>(f)};
    for (int v : {b, c})
      for (int k = 0; k < 3; ++k) {
        bx.lo[k] = std::min(bx.lo[k], d.xyz[v][k]);
        bx.hi[k] = std::max(bx.hi[k], d.xyz[v][k]);
      }
    boxes.push_back(bx);
  }
  return boxes;
}

// The exact test of one pair of faces whose boxes overlap, behind a double-precision filter. Per face its plane in
// double precision: most pairs whose boxes overlap are neighbours sharing a vertex, or faces side by side, and one
// face lies clearly on one side of the other's plane. side() returns +1 / -1 only when the sign of
// orientation(a, b, c, p) is certain (a forward error bound of the double evaluation, 15x above the worst case),
// else 0 and the exact predicate decides, so the pairs found are exactly those of the exact tests alone.
class PairTest {
 public:
  PairTest(const Faces& d, const std::vector<Box>& boxes) : d_(d), plane_(d.tri.size()) {
    for (const Box& bx : boxes) {
      const int f = bx.face;
      const Eigen::Vector3d& a = d.xyz[d.tri[f][0]];
      const Eigen::Vector3d e = d.xyz[d.tri[f][1]] - a, g = d.xyz[d.tri[f][2]] - a;
      plane_[f] = {a, e.cross(g), e.cwiseAbs().maxCoeff() * g.cwiseAbs().maxCoeff()};
    }
  }

  // Whether faces f and g intersect (other than in the vertices and edge they share).
  bool operator()(int f, int g) const {
    const std::array<int, 3>& hv = d_.tri[f];
    const std::array<int, 3>& gv = d_.tri[g];
    int shared = 0, si[3], sj[3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (hv[i] == gv[j]) {
          si[shared] = i;
          sj[shared] = j;
          ++shared;
        }
    if (shared == 3) return true;  // the same triangle twice
    if (shared == 2) return fold_onto(f, hv, gv, si, sj);
    if (shared == 1) return meet_at_vertex(f, g, hv, gv, si[0], sj[0]);
    return disjoint_meet(f, g, hv, gv);
  }

 private:
  struct FacePlane {
    Eigen::Vector3d a, n;
    double scale = 0;  // max |b - a| coordinate * max |c - a| coordinate
  };

  int side(int f, int v) const {
    const FacePlane& fp = plane_[f];
    const Eigen::Vector3d q = d_.xyz[v] - fp.a;
    const double s = fp.n.dot(q), bound = 1e-13 * fp.scale * q.cwiseAbs().maxCoeff();
    return s > bound ? 1 : s < -bound ? -1 : 0;
  }
  bool clear_of(int f, int v, int w) const {  // edge v-w strictly on one side of f's plane
    const int sv = side(f, v);
    return sv != 0 && side(f, w) == sv;
  }

  // A shared edge intersects only when the two faces fold onto each other (coplanar, same side).
  bool fold_onto(int f, const std::array<int, 3>& hv, const std::array<int, 3>& gv, const int si[3],
                 const int sj[3]) const {
    const int ho = 3 - si[0] - si[1], go = 3 - sj[0] - sj[1];
    if (side(f, gv[go]) != 0) return false;  // g's far vertex off f's plane: not coplanar
    const P &e0 = d_.pts[hv[si[0]]], &e1 = d_.pts[hv[si[1]]], &ph = d_.pts[hv[ho]], &pg = d_.pts[gv[go]];
    return CGAL::coplanar(e0, e1, ph, pg) && CGAL::coplanar_orientation(e0, e1, ph, pg) == CGAL::POSITIVE;
  }

  // A shared vertex: they intersect when the edge opposite it in one face meets the other face.
  bool meet_at_vertex(int f, int g, const std::array<int, 3>& hv, const std::array<int, 3>& gv, int i, int j) const {
    const bool s2_clear = clear_of(f, gv[(j + 1) % 3], gv[(j + 2) % 3]);
    const bool s1_clear = clear_of(g, hv[(i + 1) % 3], hv[(i + 2) % 3]);
    if (s1_clear && s2_clear) return false;
    const auto& pts = d_.pts;
    const K::Triangle_3 t1(pts[hv[0]], pts[hv[1]], pts[hv[2]]), t2(pts[gv[0]], pts[gv[1]], pts[gv[2]]);
    const K::Segment_3 s1(pts[hv[(i + 1) % 3]], pts[hv[(i + 2) % 3]]);
    const K::Segment_3 s2(pts[gv[(j + 1) % 3]], pts[gv[(j + 2) % 3]]);
    return (!s2_clear && CGAL::do_intersect(t1, s2)) || (!s1_clear && CGAL::do_intersect(t2, s1));
  }

  // Disjoint faces: one wholly on one side of the other's plane cannot meet it.
  bool disjoint_meet(int f, int g, const std::array<int, 3>& hv, const std::array<int, 3>& gv) const {
    const int sg = side(f, gv[0]);
    if (sg != 0 && side(f, gv[1]) == sg && side(f, gv[2]) == sg) return false;
    const int sh = side(g, hv[0]);
    if (sh != 0 && side(g, hv[1]) == sh && side(g, hv[2]) == sh) return false;
    const auto& pts = d_.pts;
    return CGAL::do_intersect(K::Triangle_3(pts[hv[0]], pts[hv[1]], pts[hv[2]]),
                              K::Triangle_3(pts[gv[0]], pts[gv[1]], pts[gv[2]]));
  }

  const Faces& d_;
  std::vector<FacePlane> plane_;
};

}  // namespace

std::vector<std::pair<int, int>> find_self_intersections(const TriMesh& mesh, const std::vector<char>* skip) {
  const Faces faces = contiguous_faces(mesh);
  const std::vector<Box> boxes = face_boxes(faces, skip);
  const PairTest intersect(faces, boxes);
  std::vector<std::pair<int, int>> out;
  for_each_overlapping_pair(boxes, [&](int f, int g) {
    if (intersect(f, g)) out.emplace_back(std::min(f, g), std::max(f, g));
  });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace vtrecon
