#include "boundary/gc_snap_rings.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vtrecon::detail {
namespace {

// The state of one snapping: per traced ring, which raw vertices are snapped, the ring built from them, and
// whether it gave up snapping. Each step is a member; nothing outlives snap_rings_to_walls.
class RingSnapper {
 public:
  RingSnapper(const std::vector<Ring2>& rings, const PlaneSlice& slice, const SegmentGrid& grid, double snap);
  SnappedRings run();

 private:
  // Snapping a contour vertex onto its nearest boundary point can make edges cross (vertices near a slit snap to
  // alternate walls, a thin tissue spur pulls two stretches of contour onto one point, ...). `allow` says per raw
  // vertex whether it is snapped; a vertex is still labelled by the boundary within snap distance, so keeping it off
  // the wall does not turn its edges into bridges.
  struct Built {
    Ring2 ring;
    std::vector<int> labels, origin;  // origin: the raw contour vertex each vertex comes from
  };
  static constexpr int kPasses = 32;
  // Problems of the current rings: edge conflicts; when there are none, rings whose orientation no longer matches
  // their nesting (an outer must be CCW at even depth, a hole CW at odd depth) or that flipped against the trace.
  // Also spikes: vertices where the ring turns back at less than kSpikeDeg, a thin antenna or notch that snapping
  // pulled out of the contour; simple, but a loft between such sections folds its walls.
  static constexpr double kSpikeDeg = 15.0;

  // Whether the contour edge from p0 (nearest wall segment s0) to p1 (s1) runs along the boundary.
  bool along_boundary(int s0, int s1, const Point2& p0, const Point2& p1) const;
  // `snaps`: each raw vertex's nearest boundary point within snap distance, found once per ring (a ring is rebuilt
  // every time a vertex is unsnapped).
  Built build_ring(const Ring2& raw, const std::vector<SegmentGrid::Nearest>& snaps,
                   const std::vector<char>& allow) const;
  void give_up(int k);
  void find_problems(std::vector<detail::RingConflict>& conflicts, std::vector<int>& bad_rings,
                     std::vector<std::pair<int, int>>& spikes) const;
  // After the last pass: whatever is still in conflict takes its unsnapped contour. False when nothing changed.
  bool give_up_remaining(const std::vector<detail::RingConflict>& conflicts, const std::vector<int>& bad_rings);
  // One pass of unsnapping at the scope `pass` gives; false when the untangling is done. May move `pass` on.
  bool unsnap_pass(int& pass, const std::vector<detail::RingConflict>& conflicts, const std::vector<int>& bad_rings,
                   const std::vector<std::pair<int, int>>& spikes);

  const std::vector<Ring2>& rings;
  const PlaneSlice& slice;
  const SegmentGrid& grid;
  const std::vector<Segment2>& segs;
  const int nr;
  std::vector<std::vector<char>> allow;
  std::vector<Built> built;
  std::vector<char> fallback;
  std::vector<double> raw_sign;
  std::vector<std::vector<double>> disp;  // how far snapping moves each raw vertex (0: not snapped)
  std::vector<std::vector<SegmentGrid::Nearest>> snaps;
  double tol = 0.0;
};

bool RingSnapper::along_boundary(int s0, int s1, const Point2& p0, const Point2& p1) const {
  if (s0 == s1) return true;
  const Segment2& a = segs[s0];
  const Segment2& b = segs[s1];
  if (a.chain == b.chain) {
    // Connected along the chain by a path not much longer than the straight edge: the edge follows the wall.
    const SlicePolyline& ch = slice.chains[a.chain];
    const int n = static_cast<int>(ch.points.size());
    const int edges = ch.closed ? n : n - 1;
    const double limit = 1.5 * (p1 - p0).norm() + 1e-9;
    for (int dir : {1, -1}) {
      int e = a.index;
      Point2 cur = p0;
      double len = 0.0;
      for (int steps = 0; steps < 64; ++steps) {
        const int vtx = (dir > 0 ? e + 1 : e) % n;  // the vertex where edge e ends, walking in direction dir
        len += (ch.points[vtx] - cur).norm();
        cur = ch.points[vtx];
        int ne = e + dir;
        if (ch.closed)
          ne = (ne + edges) % edges;
        else if (ne < 0 || ne >= edges)
          break;
        e = ne;
        if (e == b.index) {
          // Neighbouring edges always: the contour wraps around a corner of the articulator.
          if (steps == 0 || len + (p1 - cur).norm() <= limit) return true;
          break;
        }
        if (len > limit) break;
      }
    }
    return false;
  }
  // Different chains: the edge follows the boundary only where the two touch (a contact of two articulators).
  auto dseg = [](const Segment2& s, const Segment2& r) {
    double m = std::min({(detail::closest_on_segment(s.a, s.b, r.a) - r.a).norm(),
                         (detail::closest_on_segment(s.a, s.b, r.b) - r.b).norm(),
                         (detail::closest_on_segment(r.a, r.b, s.a) - s.a).norm(),
                         (detail::closest_on_segment(r.a, r.b, s.b) - s.b).norm()});
    const Point2 d1 = s.b - s.a, d2 = r.b - r.a, w = r.a - s.a;
    const double den = d1.x() * d2.y() - d1.y() * d2.x();
    if (den != 0.0) {
      const double t = (w.x() * d2.y() - w.y() * d2.x()) / den, u = (w.x() * d1.y() - w.y() * d1.x()) / den;
      if (t >= 0 && t <= 1 && u >= 0 && u <= 1) m = 0.0;
    }
    return m;
  };
  return dseg(a, b) <= 1e-9 * std::max(1.0, p0.norm());
}

RingSnapper::Built RingSnapper::build_ring(const Ring2& raw, const std::vector<SegmentGrid::Nearest>& snaps,
                                           const std::vector<char>& allow) const {
  Ring2 r = raw;
  std::vector<int> on(r.size(), -1), near(r.size(), -1);
  for (size_t i = 0; i < r.size(); ++i) {
    const SegmentGrid::Nearest& nn = snaps[i];
    if (nn.segment < 0) continue;
    near[i] = nn.segment;
    if (allow[i]) {
      r[i] = nn.point;
      on[i] = nn.segment;
    }
  }
  std::vector<int> l(r.size());
  for (size_t i = 0; i < r.size(); ++i) {
    const size_t j = (i + 1) % r.size();
    l[i] = (near[i] >= 0 && near[j] >= 0 && along_boundary(near[i], near[j], r[i], r[j])) ? segs[near[i]].articulator
                                                                                          : kBridgeEdge;
  }
  // Shortest bridges: the contour leaves one wall at P and meets the other at Q somewhere on the rounded union
  // border; the gap is really spanned by the shortest segment from the end of one wall to the other wall. Replace
  // P -> Q by P -> Q' -> Q (Q' on P's chain nearest to Q) or P -> P' -> Q (P' on Q's chain nearest to P), twice so
  // both ends can move.
  struct Pt {
    Point2 p;
    int seg;
  };
  Built out;
  std::vector<Pt> pts;
  std::vector<int> lab;
  for (size_t i = 0; i < r.size(); ++i) {
    const size_t j = (i + 1) % r.size();
    pts.assign({{r[i], on[i]}, {r[j], on[j]}});
    lab.assign({l[i]});
    for (int pass = 0; pass < 2 && on[i] >= 0 && on[j] >= 0; ++pass) {
      const auto bk = std::find(lab.begin(), lab.end(), kBridgeEdge);
      if (bk == lab.end()) break;
      const size_t b = bk - lab.begin();
      const Pt P = pts[b], Q = pts[b + 1];
      const double w = (Q.p - P.p).norm();
      const int cp = segs[P.seg].chain, cq = segs[Q.seg].chain;
      const auto qa = grid.nearest(Q.p, w, [&](const Segment2& sg) { return sg.chain == cp; });
      const auto pb = grid.nearest(P.p, w, [&](const Segment2& sg) { return sg.chain == cq; });
      const bool ok_a = qa.segment >= 0 && qa.distance < w - 1e-9 && along_boundary(P.seg, qa.segment, P.p, qa.point);
      const bool ok_b = pb.segment >= 0 && pb.distance < w - 1e-9 && along_boundary(pb.segment, Q.seg, pb.point, Q.p);
      if (ok_a && (!ok_b || qa.distance <= pb.distance)) {
        pts.insert(pts.begin() + b + 1, {qa.point, qa.segment});
        lab[b] = segs[P.seg].articulator;
        lab.insert(lab.begin() + b + 1, kBridgeEdge);
      } else if (ok_b) {
        pts.insert(pts.begin() + b + 1, {pb.point, pb.segment});
        lab.insert(lab.begin() + b + 1, segs[Q.seg].articulator);
      } else {
        break;
      }
    }
    for (size_t m = 0; m + 1 < pts.size(); ++m) {
      out.ring.push_back(pts[m].p);
      out.labels.push_back(lab[m]);
      out.origin.push_back(static_cast<int>(i));  // inserted points vanish when vertex i is not snapped
    }
  }
  detail::simplify_ring(out.ring, out.labels, 1e-7, &out.origin);
  return out;
}

RingSnapper::RingSnapper(const std::vector<Ring2>& rings_, const PlaneSlice& slice_, const SegmentGrid& grid_,
                         double snap)
    : rings(rings_),
      slice(slice_),
      grid(grid_),
      segs(grid_.segments()),
      nr(static_cast<int>(rings_.size())),
      allow(nr),
      built(nr),
      fallback(nr, 0),
      raw_sign(nr),
      disp(nr),
      snaps(nr) {
  double coord = 1.0;
  for (int k = 0; k < nr; ++k) {
    allow[k].assign(rings[k].size(), 1);
    snaps[k].resize(rings[k].size());
    disp[k].assign(rings[k].size(), 0.0);
    for (size_t i = 0; i < rings[k].size(); ++i) {
      snaps[k][i] = grid.nearest(rings[k][i], snap);
      if (snaps[k][i].segment >= 0) disp[k][i] = std::max(snaps[k][i].distance, 1e-300);
    }
    built[k] = build_ring(rings[k], snaps[k], allow[k]);
    raw_sign[k] = signed_area(rings[k]) > 0 ? 1.0 : -1.0;
    for (const Point2& p : rings[k]) coord = std::max(coord, p.cwiseAbs().maxCoeff());
  }
  // Far above the rounding error of the coordinates, far below the grid step: no conflict at this tolerance means
  // simple, disjoint rings for exact predicates too.
  tol = std::max(1e-6, 1e-10 * coord);
}

void RingSnapper::give_up(int k) {
  fallback[k] = 1;
  std::fill(allow[k].begin(), allow[k].end(), 0);
}

void RingSnapper::find_problems(std::vector<detail::RingConflict>& conflicts, std::vector<int>& bad_rings,
                                std::vector<std::pair<int, int>>& spikes) const {
  std::vector<Ring2> cur;
  std::vector<int> id;
  for (int k = 0; k < nr; ++k)
    if (built[k].ring.size() >= 3) {  // a ring simplified below 3 vertices encloses nothing and is dropped
      cur.push_back(built[k].ring);
      id.push_back(k);
    }
  conflicts = detail::ring_conflicts(cur, tol);
  for (detail::RingConflict& c : conflicts) {
    c.ring_a = id[c.ring_a];
    c.ring_b = id[c.ring_b];
  }
  bad_rings.clear();
  spikes.clear();
  for (size_t a = 0; a < cur.size(); ++a) {
    const Ring2& r = cur[a];
    const int n = static_cast<int>(r.size());
    for (int v = 0; v < n; ++v) {
      const Point2 e1 = r[(v + n - 1) % n] - r[v], e2 = r[(v + 1) % n] - r[v];
      const double ang = std::atan2(std::abs(e1.x() * e2.y() - e1.y() * e2.x()), e1.dot(e2)) * 180.0 / std::numbers::pi;
      if (ang < kSpikeDeg) spikes.push_back({id[a], v});
    }
  }
  if (!conflicts.empty()) return;
  for (size_t a = 0; a < cur.size(); ++a) {
    int depth = 0;
    for (size_t b = 0; b < cur.size(); ++b)
      if (b != a && contains(cur[b], cur[a][0])) ++depth;
    const double sa = signed_area(cur[a]);
    if ((sa > 0) != (depth % 2 == 0) || sa * raw_sign[id[a]] <= 0) bad_rings.push_back(id[a]);
  }
}

bool RingSnapper::give_up_remaining(const std::vector<detail::RingConflict>& conflicts,
                                    const std::vector<int>& bad_rings) {
  // Whatever is still in conflict takes its unsnapped contour; once all are, stop (the trace is simple).
  bool changed = false;
  auto all_fallback = [&](int k) {
    if (!fallback[k]) {
      give_up(k);
      changed = true;
    }
  };
  for (const auto& c : conflicts) {
    all_fallback(c.ring_a);
    all_fallback(c.ring_b);
  }
  for (int k : bad_rings) all_fallback(k);
  if (!changed) return false;
  for (int k = 0; k < nr; ++k)
    if (fallback[k]) built[k] = build_ring(rings[k], snaps[k], allow[k]);
  return true;
}

bool RingSnapper::unsnap_pass(int& pass, const std::vector<detail::RingConflict>& conflicts,
                              const std::vector<int>& bad_rings, const std::vector<std::pair<int, int>>& spikes) {
  std::vector<char> dirty(nr, 0);
  // Per conflict, first only the one vertex of the two edges that snapping moved farthest (the usual culprit: a
  // vertex pulled onto a wall across a slit or spur); from pass kAllEnds on, every end of both edges; from pass
  // kRanges on, every raw vertex the edges stand for (a stretch merged into one straight edge along the wall).
  constexpr int kAllEnds = 16, kRanges = 24;
  auto candidates = [&](int k, int e, std::vector<std::pair<int, int>>& out) {
    const Built& bk = built[k];
    const int n = static_cast<int>(bk.ring.size());
    if (e < 0 || n < 3) return false;
    const int m = static_cast<int>(rings[k].size());
    const int o0 = bk.origin[e], o1 = bk.origin[(e + 1) % n];
    out.push_back({k, o0});
    out.push_back({k, o1});
    if (pass >= kRanges)
      for (int v = o0; v != o1; v = (v + 1) % m) out.push_back({k, v});
    return true;
  };
  auto unsnap = [&](int k, int v) {
    if (fallback[k] || !allow[k][v]) return false;
    allow[k][v] = 0;
    dirty[k] = 1;
    return true;
  };
  for (const auto& c : conflicts) {
    std::vector<std::pair<int, int>> cand;
    bool ok = candidates(c.ring_a, c.edge_a, cand);
    ok = candidates(c.ring_b, c.edge_b, cand) && ok;
    if (!ok) {
      for (int k : {c.ring_a, c.ring_b})
        if (!fallback[k]) {
          give_up(k);
          dirty[k] = 1;
        }
      continue;
    }
    if (pass >= kAllEnds) {
      for (const auto& [k, v] : cand) unsnap(k, v);
      continue;
    }
    int best = -1;
    for (size_t q = 0; q < cand.size(); ++q) {
      const auto [k, v] = cand[q];
      if (fallback[k] || !allow[k][v] || disp[k][v] <= 0.0) continue;
      if (best < 0 || disp[k][v] > disp[cand[best].first][cand[best].second]) best = static_cast<int>(q);
    }
    if (best >= 0) unsnap(cand[best].first, cand[best].second);
  }
  for (int k : bad_rings)
    if (!fallback[k]) {
      give_up(k);
      dirty[k] = 1;
    }
  // A spike: unsnap its tip, or when the tip is a raw vertex, the snapped neighbour that moved farthest.
  for (const auto& [k, v] : spikes) {
    if (fallback[k] || dirty[k]) continue;  // a ring changed this pass is looked at again next pass
    const Built& bk = built[k];
    const int n = static_cast<int>(bk.ring.size());
    const int tip = bk.origin[v];
    if (allow[k][tip] && disp[k][tip] > 0.0) {
      unsnap(k, tip);
      continue;
    }
    int best = -1;
    for (int o : {bk.origin[(v + n - 1) % n], bk.origin[(v + 1) % n]})
      if (allow[k][o] && disp[k][o] > 0.0 && (best < 0 || disp[k][o] > disp[k][best])) best = o;
    if (best >= 0) unsnap(k, best);
  }
  bool any = false;
  for (int k = 0; k < nr; ++k)
    if (dirty[k]) {
      built[k] = build_ring(rings[k], snaps[k], allow[k]);
      any = true;
    }
  // Nothing left to unsnap at this level where the conflicts are: escalate at once (remaining spikes stay).
  if (!any && conflicts.empty() && bad_rings.empty()) return false;
  if (!any) pass = pass < kAllEnds ? kAllEnds - 1 : pass < kRanges ? kRanges - 1 : kPasses - 1;
  return true;
}

SnappedRings RingSnapper::run() {
  std::vector<detail::RingConflict> conflicts;
  std::vector<int> bad_rings;
  std::vector<std::pair<int, int>> spikes;
  for (int pass = 0;; ++pass) {
    find_problems(conflicts, bad_rings, spikes);
    if (conflicts.empty() && bad_rings.empty() && spikes.empty()) break;
    if (pass >= kPasses) {
      if (conflicts.empty() && bad_rings.empty()) break;  // spikes alone never cost a ring its snapping
      if (!give_up_remaining(conflicts, bad_rings)) break;
      continue;
    }
    if (!unsnap_pass(pass, conflicts, bad_rings, spikes)) break;
  }
  SnappedRings out;
  out.unsnapped = static_cast<int>(std::count(fallback.begin(), fallback.end(), 1));
  out.conflicts = static_cast<int>(conflicts.size());
  out.misnested = static_cast<int>(bad_rings.size());
  for (Built& bk : built)
    if (bk.ring.size() >= 3) {
      out.rings.push_back(std::move(bk.ring));
      out.labels.push_back(std::move(bk.labels));
    }
  return out;
}

}  // namespace

SnappedRings snap_rings_to_walls(const std::vector<Ring2>& rings, const PlaneSlice& slice, const SegmentGrid& grid,
                                 double snap) {
  return RingSnapper(rings, slice, grid, snap).run();
}

}  // namespace vtrecon::detail
