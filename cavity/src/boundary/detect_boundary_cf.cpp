#include <vtrecon/cavity/detect_boundary_cf.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include <vtrecon/error.hpp>

#include "boundary/boundary_common.hpp"
#include "boundary/boundary_gb_core.hpp"

namespace vtrecon {
namespace {

using detail::Segment2;
using detail::SegmentGrid;
using detail::Solid;

double cross2(const Point2& a, const Point2& b) { return a.x() * b.y() - a.y() * b.x(); }

struct Crossing {
  Point2 p;
  int seg_a, seg_b;  // indices into the grid's segments (seg_a's articulator < seg_b's is not assumed)
  double t_a, t_b;
};

// Proper or touching intersection of two non-parallel segments.
bool intersect(const Segment2& s, const Segment2& r, double& t, double& u) {
  const Point2 d1 = s.b - s.a, d2 = r.b - r.a;
  const double den = cross2(d1, d2);
  if (std::abs(den) <= 1e-14 * d1.norm() * d2.norm()) return false;
  const Point2 w = r.a - s.a;
  t = cross2(w, d2) / den;
  u = cross2(w, d1) / den;
  return t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
}

// A rectangle from just inside one articulator to just inside the other, so their union blocks the passage.
Ring2 bridge_quad(const Point2& p, const Point2& q, double half_width, double overshoot) {
  const Point2 d = (q - p).normalized();
  const Point2 n(-d.y(), d.x());
  const Point2 a = p - overshoot * d, b = q + overshoot * d;
  return {a - half_width * n, b - half_width * n, b + half_width * n, a + half_width * n};
}

// A position on a closed chain: edge index and parameter along it.
struct ChainPos {
  int edge;
  double t;
  Point2 p;
};

// Vertices strictly between `from` and `to` walking a closed chain of n vertices forwards (+1) or backwards (-1).
std::vector<int> walk(const ChainPos& from, const ChainPos& to, int n, int dir) {
  std::vector<int> v;
  if (dir > 0) {
    if (from.edge == to.edge && to.t >= from.t) return v;
    for (int k = (from.edge + 1) % n;; k = (k + 1) % n) {
      v.push_back(k);
      if (k == to.edge || static_cast<int>(v.size()) > n) break;
    }
  } else {
    if (from.edge == to.edge && to.t <= from.t) return v;
    for (int k = from.edge;; k = (k + n - 1) % n) {
      v.push_back(k);
      if (k == (to.edge + 1) % n || static_cast<int>(v.size()) > n) break;
    }
  }
  return v;
}

double path_length(const Point2& a, const std::vector<int>& idx, const Ring2& pts, const Point2& b) {
  double l = 0.0;
  Point2 cur = a;
  for (int i : idx) {
    l += (pts[i] - cur).norm();
    cur = pts[i];
  }
  return l + (b - cur).norm();
}

void validate_cf_input(const PlaneSlice& slice, const Point2& seed, const CfOptions& opt) {
  detail::validate_slice(slice, "CF");
  detail::validate_point(seed, "seed", "CF");
  detail::validate_window(opt.window, "CF");
  if (!(opt.max_gap_mm > 0.0) || !std::isfinite(opt.max_gap_mm))
    throw InputError("CF: max_gap_mm must be a positive number, got " + std::to_string(opt.max_gap_mm));
  if (!(opt.bridge_half_width_mm > 0.0) || !(opt.sheet_half_thickness_mm > 0.0))
    throw InputError("CF: bridge_half_width_mm and sheet_half_thickness_mm must be positive");
}

// Open sheets become thin strips, one rectangle per segment (overlapping at the joints).
void add_sheet_strips(const PlaneSlice& slice, const std::vector<Segment2>& segs, const CfOptions& opt,
                      std::vector<Solid>& solids) {
  for (const Segment2& s : segs) {
    if (slice.chains[s.chain].closed) continue;
    const double h = opt.sheet_half_thickness_mm;
    solids.push_back({{bridge_quad(s.a, s.b, h, h)}, s.articulator});
  }
}

// Crossings between different articulators.
std::vector<Crossing> articulator_crossings(const SegmentGrid& grid) {
  const std::vector<Segment2>& segs = grid.segments();
  std::vector<Crossing> crossings;
  for (int i = 0; i < static_cast<int>(segs.size()); ++i) {
    Eigen::AlignedBox2d box;
    box.extend(segs[i].a);
    box.extend(segs[i].b);
    grid.for_each_in_box(box, [&](int j) {
      if (j <= i || segs[j].articulator == segs[i].articulator) return;
      double t, u;
      if (intersect(segs[i], segs[j], t, u)) crossings.push_back({segs[i].a + t * (segs[i].b - segs[i].a), i, j, t, u});
    });
  }
  return crossings;
}

// A closing candidate: vertex `vertex` of chain `chain` (articulator a) and its nearest point q on chain `chain_b`
// (articulator b), d apart.
struct Candidate {
  Point2 p, q;
  double d;
  int a, b, chain, vertex, chain_b;
};

// Near a crossing of the two boundaries, bridge only a narrow wedge (a tail), not an ordinary corner.
bool near_crossing_corner(const std::vector<Crossing>& crossings, const std::vector<Segment2>& segs, int art_a,
                          int art_b, const Point2& p, double distance) {
  for (const Crossing& x : crossings) {
    const int aa = segs[x.seg_a].articulator, ab = segs[x.seg_b].articulator;
    if (!((aa == art_a && ab == art_b) || (ab == art_a && aa == art_b))) continue;
    const double l = (x.p - p).norm();
    if (l > 0 && distance / l > 0.5) return true;
  }
  return false;
}

// Closing: every chain vertex within max_gap of another articulator, outside it and away from crossing corners.
std::vector<Candidate> closing_candidates(const PlaneSlice& slice, const SegmentGrid& grid,
                                          const std::vector<Crossing>& crossings, const CfOptions& opt) {
  const std::vector<Segment2>& segs = grid.segments();
  std::vector<Candidate> cands;
  for (int c = 0; c < static_cast<int>(slice.chains.size()); ++c) {
    const SlicePolyline& ch = slice.chains[c];
    for (int i = 0; i < static_cast<int>(ch.points.size()); ++i) {
      const Point2& p = ch.points[i];
      const auto nn =
          grid.nearest(p, opt.max_gap_mm, [&](const Segment2& s) { return s.articulator != ch.articulator; });
      if (nn.segment < 0 || nn.distance <= 1e-9) continue;
      const Segment2& sb = segs[nn.segment];
      if (detail::inside_articulator(slice, sb.articulator, p)) continue;  // an overlap, not a gap
      if (near_crossing_corner(crossings, segs, ch.articulator, sb.articulator, p, nn.distance)) continue;
      cands.push_back({p, nn.point, nn.distance, ch.articulator, sb.articulator, c, i, sb.chain});
    }
  }
  return cands;
}

// One bridge per run of consecutive candidate vertices (same chain, same facing chain), at the run's narrowest
// point (the throat, as in the thesis), or at every vertex of an exact plateau (parallel walls): any quad across
// a channel seals it, and the throat leaves the funnel in front of it to the region. Returns one bridge per run.
std::vector<GapBridge> add_closing_bridges(std::vector<Candidate> cands, const Point2& seed, const CfOptions& opt,
                                           std::vector<Solid>& solids) {
  const double overshoot = std::max(opt.bridge_half_width_mm, 2.0 * opt.sheet_half_thickness_mm);
  std::sort(cands.begin(), cands.end(), [](const Candidate& l, const Candidate& r) {
    return l.chain != r.chain ? l.chain < r.chain
                              : (l.chain_b != r.chain_b ? l.chain_b < r.chain_b : l.vertex < r.vertex);
  });
  std::vector<GapBridge> found;
  for (size_t i = 0; i < cands.size();) {
    size_t j = i;
    double dmin = cands[i].d;
    while (j + 1 < cands.size() && cands[j + 1].chain == cands[i].chain && cands[j + 1].chain_b == cands[i].chain_b &&
           cands[j + 1].vertex == cands[j].vertex + 1) {
      ++j;
      dmin = std::min(dmin, cands[j].d);
    }
    bool reported = false;
    for (size_t k = i; k <= j; ++k) {
      const Candidate& c = cands[k];
      if (c.d > dmin * (1.0 + 1e-9) + 1e-12) continue;
      const Ring2 quad = bridge_quad(c.p, c.q, opt.bridge_half_width_mm, overshoot);
      if (contains(quad, seed)) continue;
      solids.push_back({{quad}, kBridgeEdge});
      if (!reported) found.push_back({c.p, c.q, c.a, c.b, c.d});
      reported = true;
    }
    i = j + 1;
  }
  return found;
}

using CrossingPair = std::pair<ChainPos, ChainPos>;  // the same crossing on chain A and on chain B

// The crossings of every pair of closed chains, (chain A, chain B) -> positions on both.
std::map<std::pair<int, int>, std::vector<CrossingPair>> crossings_by_chain_pair(
    const PlaneSlice& slice, const std::vector<Segment2>& segs, const std::vector<Crossing>& crossings) {
  std::map<std::pair<int, int>, std::vector<CrossingPair>> by_pair;  // (chain A, chain B)
  for (const Crossing& x : crossings) {
    const Segment2& sa = segs[x.seg_a];
    const Segment2& sb = segs[x.seg_b];
    if (!slice.chains[sa.chain].closed || !slice.chains[sb.chain].closed) continue;
    by_pair[{sa.chain, sb.chain}].push_back({{sa.index, x.t_a, x.p}, {sb.index, x.t_b, x.p}});
  }
  return by_pair;
}

// Whether every vertex idx of pts lies within max_gap of articulator other_art.
bool thin_side(const SegmentGrid& grid, const std::vector<int>& idx, const Ring2& pts, int other_art, double max_gap) {
  for (int i : idx) {
    const auto nn = grid.nearest(pts[i], max_gap, [&](const Segment2& s) { return s.articulator == other_art; });
    if (nn.segment < 0) return false;
  }
  return true;
}

// The lenses between consecutive crossings of chains `key` that are thin on both sides and do not hold the seed,
// added to solids. Returns their number.
int fill_pair_lenses(const PlaneSlice& slice, const SegmentGrid& grid, const std::pair<int, int>& key,
                     std::vector<CrossingPair>& xs, const Point2& seed, const CfOptions& opt,
                     std::vector<Solid>& solids) {
  const Ring2& A = slice.chains[key.first].points;
  const Ring2& B = slice.chains[key.second].points;
  const int na = static_cast<int>(A.size()), nb = static_cast<int>(B.size());
  std::sort(xs.begin(), xs.end(), [](const auto& l, const auto& r) {
    return l.first.edge != r.first.edge ? l.first.edge < r.first.edge : l.first.t < r.first.t;
  });
  // Touching at a vertex is found on both incident edges: keep one.
  xs.erase(std::unique(xs.begin(), xs.end(),
                       [](const auto& l, const auto& r) { return (l.first.p - r.first.p).norm() < 1e-12; }),
           xs.end());
  if (xs.size() < 2) return 0;
  const int artA = slice.chains[key.first].articulator, artB = slice.chains[key.second].articulator;
  int fills = 0;
  for (size_t k = 0; k < xs.size(); ++k) {
    const auto& x1 = xs[k];
    const auto& x2 = xs[(k + 1) % xs.size()];
    if ((x1.first.p - x2.first.p).norm() < 1e-12) continue;
    const std::vector<int> pa = walk(x1.first, x2.first, na, +1);
    const std::vector<int> bf = walk(x2.second, x1.second, nb, +1);
    const std::vector<int> bb = walk(x2.second, x1.second, nb, -1);
    const std::vector<int>& pb =
        path_length(x2.first.p, bf, B, x1.first.p) <= path_length(x2.first.p, bb, B, x1.first.p) ? bf : bb;
    if (!thin_side(grid, pa, A, artB, opt.max_gap_mm) || !thin_side(grid, pb, B, artA, opt.max_gap_mm)) continue;
    Ring2 lens{x1.first.p};
    for (int i : pa) lens.push_back(A[i]);
    lens.push_back(x2.first.p);
    for (int i : pb) lens.push_back(B[i]);
    if (std::abs(signed_area(lens)) < 1e-12 || contains(lens, seed)) continue;
    solids.push_back({{lens}, detail::kFillLabel});
    ++fills;
  }
  return fills;
}

// Filling: lenses between consecutive crossings of two closed chains. Returns the number filled.
int fill_sliver_lenses(const PlaneSlice& slice, const SegmentGrid& grid, const std::vector<Crossing>& crossings,
                       const Point2& seed, const CfOptions& opt, std::vector<Solid>& solids) {
  int fills = 0;
  auto by_pair = crossings_by_chain_pair(slice, grid.segments(), crossings);
  for (auto& [key, xs] : by_pair) fills += fill_pair_lenses(slice, grid, key, xs, seed, opt, solids);
  return fills;
}

// Reports the bridges that bound the region (one per gap: the two sides' throats are merged).
void report_region_bridges(const std::vector<GapBridge>& found, const CfOptions& opt, Section& sec) {
  const std::vector<GapBridge> on_region = detail::bridges_from_labels(sec.polygons);
  for (const GapBridge& g : found) {
    const Point2 m = 0.5 * (g.a + g.b);
    bool near_region = false;
    for (const GapBridge& r : on_region) {
      const Point2 q = detail::closest_on_segment(r.a, r.b, m);
      // The region's bridge run runs along a side of this bridge's quad.
      if ((q - m).norm() <= 0.5 * g.width + 2.0 * opt.bridge_half_width_mm + 1e-9) near_region = true;
    }
    if (!near_region) continue;
    bool dup = false;
    for (GapBridge& e : sec.diagnostics.bridges)
      if ((0.5 * (e.a + e.b) - m).norm() < opt.max_gap_mm) {
        if (g.width < e.width) e = g;
        dup = true;
      }
    if (!dup) sec.diagnostics.bridges.push_back(g);
  }
}

}  // namespace

Section detect_boundary_cf(const PlaneSlice& slice, const Point2& seed, const CfOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  validate_cf_input(slice, seed, opt);
  const SegmentGrid grid(detail::slice_segments(slice));
  std::vector<Solid> solids = detail::articulator_solids(slice);
  int open = 0;
  for (const SlicePolyline& ch : slice.chains) open += ch.closed ? 0 : 1;
  add_sheet_strips(slice, grid.segments(), opt, solids);

  const std::vector<Crossing> crossings = articulator_crossings(grid);
  const std::vector<GapBridge> found =
      add_closing_bridges(closing_candidates(slice, grid, crossings, opt), seed, opt, solids);
  const int fills = opt.fill && !crossings.empty() ? fill_sliver_lenses(slice, grid, crossings, seed, opt, solids) : 0;

  std::string notes;
  if (open) notes = std::to_string(open) + " open chain(s) used as walls";
  if (fills) notes += (notes.empty() ? "" : "; ") + std::to_string(fills) + " sliver lens(es) filled";
  Section sec = detail::run_booleans(slice, seed, opt.window, opt.window_segments, solids, "CF", notes);
  report_region_bridges(found, opt, sec);
  sec.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sec;
}

}  // namespace vtrecon
