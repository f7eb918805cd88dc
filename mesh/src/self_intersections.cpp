// The only CGAL translation unit of mesh/ checks: exact predicates (Epick) + box intersection.
#include <vtrecon/mesh/self_intersections.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>

namespace vtrecon {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_3;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int, CGAL::Box_intersection_d::ID_EXPLICIT>;
}  // namespace

std::vector<std::pair<int, int>> find_self_intersections(const TriMesh& mesh, const std::vector<char>* skip) {
  const Eigen::Index nf = mesh.F.rows();
  std::vector<P> pts(static_cast<size_t>(mesh.V.rows()));
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) pts[i] = P(mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));

  std::vector<Box> boxes;
  boxes.reserve(static_cast<size_t>(nf));
  for (Eigen::Index f = 0; f < nf; ++f) {
    if (skip && (*skip)[f]) continue;
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    if (a == b || b == c || a == c) continue;
    if (CGAL::collinear(pts[a], pts[b], pts[c])) continue;
    boxes.emplace_back(pts[a].bbox() + pts[b].bbox() + pts[c].bbox(), static_cast<int>(f));
  }

  std::vector<std::pair<int, int>> out;
  auto test = [&](const Box& bx, const Box& by) {
    const int f = bx.info(), g = by.info();
    const int hv[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    const int gv[3] = {mesh.F(g, 0), mesh.F(g, 1), mesh.F(g, 2)};
    int shared = 0, si[3], sj[3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (hv[i] == gv[j]) {
          si[shared] = i;
          sj[shared] = j;
          ++shared;
        }
    bool hit = false;
    if (shared == 3) {
      hit = true;  // the same triangle twice
    } else if (shared == 2) {
      // A shared edge intersects only when the two faces fold onto each other (coplanar, same side).
      const int ho = 3 - si[0] - si[1], go = 3 - sj[0] - sj[1];
      const P &e0 = pts[hv[si[0]]], &e1 = pts[hv[si[1]]], &ph = pts[hv[ho]], &pg = pts[gv[go]];
      hit = CGAL::coplanar(e0, e1, ph, pg) && CGAL::coplanar_orientation(e0, e1, ph, pg) == CGAL::POSITIVE;
    } else if (shared == 1) {
      // A shared vertex: they intersect when the edge opposite it in one face meets the other face.
      const int i = si[0], j = sj[0];
      const K::Triangle_3 t1(pts[hv[0]], pts[hv[1]], pts[hv[2]]), t2(pts[gv[0]], pts[gv[1]], pts[gv[2]]);
      const K::Segment_3 s1(pts[hv[(i + 1) % 3]], pts[hv[(i + 2) % 3]]);
      const K::Segment_3 s2(pts[gv[(j + 1) % 3]], pts[gv[(j + 2) % 3]]);
      hit = CGAL::do_intersect(t1, s2) || CGAL::do_intersect(t2, s1);
    } else {
      hit = CGAL::do_intersect(K::Triangle_3(pts[hv[0]], pts[hv[1]], pts[hv[2]]),
                               K::Triangle_3(pts[gv[0]], pts[gv[1]], pts[gv[2]]));
    }
    if (hit) out.emplace_back(std::min(f, g), std::max(f, g));
  };
  // Below `cutoff` boxes the streaming algorithm scans pairs directly instead of recursing. The default (10) suits
  // few large boxes; a cavity's thousands of small, local triangle boxes run fastest around 1000 (check_mesh on the
  // 33.7k-face reconstructed phantom: 63 ms at 10, 46 ms at 1000, 63 ms at 5000). The pairs found are the same.
  constexpr std::ptrdiff_t cutoff = 1000;
  CGAL::box_self_intersection_d<CGAL::Sequential_tag>(boxes.begin(), boxes.end(), test, cutoff);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace vtrecon
