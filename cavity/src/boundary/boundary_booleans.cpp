// Exact free-region extraction for GB and CF: one CGAL arrangement (exact kernel) of every solid edge and the window,
// faces classified by even-odd membership per solid, then the face component holding the seed traced into rings.
// An arrangement rather than Polygon_set_2 because slicing output is not guaranteed simple (self-touching chains,
// shared edges between articulators), and the arrangement keeps, for every edge, which solids it came from: that
// gives the per-edge articulator labels without any tolerance.
#include "boundary/boundary_booleans.hpp"

#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arr_walk_along_line_point_location.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <deque>

#include "boundary/boundary_common.hpp"

namespace vtrecon::detail {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using SegTraits = CGAL::Arr_segment_traits_2<K>;
using Traits = CGAL::Arr_consolidated_curve_data_traits_2<SegTraits, int>;
// vertex data unused; halfedge data = visited flag while tracing; face data = face index
using Dcel = CGAL::Arr_extended_dcel<Traits, int, int, int>;
using Arr = CGAL::Arrangement_2<Traits, Dcel>;

void toggle(std::vector<int>& set, int s) {
  auto it = std::find(set.begin(), set.end(), s);
  if (it == set.end())
    set.push_back(s);
  else
    set.erase(it);
}

template <class F>
void for_each_boundary_halfedge(Arr::Face_handle f, F&& fn) {
  if (!f->is_unbounded()) {
    auto c = f->outer_ccb(), e = c;
    do fn(Arr::Halfedge_handle(c));
    while (++c != e);
  }
  for (auto ic = f->inner_ccbs_begin(); ic != f->inner_ccbs_end(); ++ic) {
    auto c = *ic, e = c;
    do fn(Arr::Halfedge_handle(c));
    while (++c != e);
  }
}

Point2 to_eigen(const K::Point_2& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

// The edges of ring r as curves carrying solid index id (zero-length edges skipped, rings under 3 vertices ignored).
void add_ring_curves(std::vector<Traits::Curve_2>& curves, const Ring2& r, int id) {
  const size_t n = r.size();
  if (n < 3) return;
  for (size_t i = 0; i < n; ++i) {
    const Point2& a = r[i];
    const Point2& b = r[(i + 1) % n];
    if (a == b) continue;
    curves.emplace_back(SegTraits::Curve_2(K::Point_2(a.x(), a.y()), K::Point_2(b.x(), b.y())), id);
  }
}

// Every solid's edges (data: the solid's index) and the window's (data: solids.size()).
std::vector<Traits::Curve_2> arrangement_curves(const std::vector<Solid>& solids, const Ring2& window) {
  const int W = static_cast<int>(solids.size());  // solid index of the window
  std::vector<Traits::Curve_2> curves;
  for (int s = 0; s < W; ++s)
    for (const Ring2& r : solids[s].rings) add_ring_curves(curves, r, s);
  add_ring_curves(curves, window, W);
  return curves;
}

// Per face of the arrangement (indexed by its data): the solids it lies inside, and whether it is free (inside the
// window W and nothing else).
struct FaceMembership {
  std::vector<Arr::Face_handle> faces;
  std::vector<std::vector<int>> inside;
  std::vector<char> free_face;
};

// Membership of every face, propagated from the unbounded face (inside nothing) across edges: crossing an edge
// toggles membership in each solid the edge belongs to. Numbers the faces (their data) on the way.
FaceMembership face_membership(Arr& arr, int W) {
  FaceMembership m;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    f->set_data(static_cast<int>(m.faces.size()));
    m.faces.push_back(f);
  }
  m.inside.resize(m.faces.size());
  std::vector<char> seen(m.faces.size(), 0);
  m.free_face.assign(m.faces.size(), 0);
  std::deque<Arr::Face_handle> queue;
  Arr::Face_handle ub = arr.unbounded_face();
  seen[ub->data()] = 1;
  queue.push_back(ub);
  while (!queue.empty()) {
    Arr::Face_handle f = queue.front();
    queue.pop_front();
    const int fi = f->data();
    m.free_face[fi] = m.inside[fi].size() == 1 && m.inside[fi][0] == W;
    for_each_boundary_halfedge(f, [&](Arr::Halfedge_handle h) {
      Arr::Face_handle g = h->twin()->face();
      const int gi = g->data();
      if (seen[gi]) return;
      seen[gi] = 1;
      m.inside[gi] = m.inside[fi];
      for (auto d = h->curve().data().begin(); d != h->curve().data().end(); ++d) toggle(m.inside[gi], *d);
      queue.push_back(g);
    });
  }
  return m;
}

// The free faces connected to seed_face across edges, as a flag per face.
std::vector<char> seed_component(const FaceMembership& m, int seed_face) {
  std::vector<char> comp(m.faces.size(), 0);
  std::deque<Arr::Face_handle> queue;
  comp[seed_face] = 1;
  queue.push_back(m.faces[seed_face]);
  while (!queue.empty()) {
    Arr::Face_handle f = queue.front();
    queue.pop_front();
    for_each_boundary_halfedge(f, [&](Arr::Halfedge_handle h) {
      const int gi = h->twin()->face()->data();
      if (comp[gi] || !m.free_face[gi]) return;
      comp[gi] = 1;
      queue.push_back(m.faces[gi]);
    });
  }
  return comp;
}

bool is_boundary(const std::vector<char>& comp, Arr::Halfedge_handle h) {
  return comp[h->face()->data()] && !comp[h->twin()->face()->data()];
}

// The label of an edge: the last articulator solid it came from, else kBridgeEdge; on_window when it lies on the
// window W.
int edge_label(const std::vector<Solid>& solids, int W, Arr::Halfedge_handle h, bool& on_window) {
  int label = kBridgeEdge;
  on_window = false;
  for (auto d = h->curve().data().begin(); d != h->curve().data().end(); ++d) {
    if (*d == W) {
      on_window = true;
      continue;
    }
    if (solids[*d].label >= 0) label = solids[*d].label;
  }
  return label;
}

// The component's boundary rings with their edge labels. A boundary edge on the window is a leak: `out` gets
// leaked and the window edge midpoint nearest to the seed.
struct TracedRings {
  std::vector<Ring2> rings;
  std::vector<std::vector<int>> labels;
};

TracedRings trace_component_boundary(Arr& arr, const std::vector<char>& comp, const std::vector<Solid>& solids,
                                     const Point2& seed, FreeComponent& out) {
  const int W = static_cast<int>(solids.size());
  TracedRings traced;
  double best_leak = std::numeric_limits<double>::infinity();
  for (auto h = arr.halfedges_begin(); h != arr.halfedges_end(); ++h) h->set_data(0);
  for (auto h0 = arr.halfedges_begin(); h0 != arr.halfedges_end(); ++h0) {
    Arr::Halfedge_handle h = h0;
    if (h->data() || !is_boundary(comp, h)) continue;
    Ring2 ring;
    std::vector<int> lab;
    Arr::Halfedge_handle cur = h;
    do {
      cur->set_data(1);
      bool on_window = false;
      const int l = edge_label(solids, W, cur, on_window);
      const Point2 a = to_eigen(cur->source()->point());
      if (on_window) {
        out.leaked = true;
        const Point2 m = 0.5 * (a + to_eigen(cur->target()->point()));
        const double d = (m - seed).norm();
        if (d < best_leak) {
          best_leak = d;
          out.leak_point = m;
        }
      }
      ring.push_back(a);
      lab.push_back(l);
      // Next boundary halfedge leaving cur's target with the component on its left: rotate around the vertex
      // through interior edges of the component.
      Arr::Halfedge_handle nxt = cur->next();
      while (!is_boundary(comp, nxt)) nxt = nxt->twin()->next();
      cur = nxt;
    } while (cur != h);
    traced.rings.push_back(std::move(ring));
    traced.labels.push_back(std::move(lab));
  }
  return traced;
}

}  // namespace

FreeComponent free_component(const std::vector<Solid>& solids, const Ring2& window, const Point2& seed) {
  const int W = static_cast<int>(solids.size());  // solid index of the window
  const std::vector<Traits::Curve_2> curves = arrangement_curves(solids, window);
  Arr arr;
  CGAL::insert(arr, curves.begin(), curves.end());
  const FaceMembership membership = face_membership(arr, W);

  FreeComponent out;
  CGAL::Arr_walk_along_line_point_location<Arr> pl(arr);
  auto located = pl.locate(K::Point_2(seed.x(), seed.y()));
  const Arr::Face_const_handle* fh = boost::get<Arr::Face_const_handle>(&located);
  if (!fh) {
    out.seed_on_edge = true;
    return out;
  }
  const int seed_face = (*fh)->data();
  if (!membership.free_face[seed_face]) {
    for (int s : membership.inside[seed_face])
      if (s != W) {
        out.seed_solid = s;
        break;
      }
    if (out.seed_solid < 0) out.leaked = true;  // outside the window: caller validated, cannot happen
    return out;
  }

  const std::vector<char> comp = seed_component(membership, seed_face);
  TracedRings traced = trace_component_boundary(arr, comp, solids, seed, out);
  if (out.leaked) return out;
  out.polygons = assemble_polygons(std::move(traced.rings), std::move(traced.labels));
  return out;
}

}  // namespace vtrecon::detail
