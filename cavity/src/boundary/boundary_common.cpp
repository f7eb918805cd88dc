#include "boundary/boundary_common.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <vtrecon/error.hpp>

namespace vtrecon::detail {

std::vector<Segment2> slice_segments(const PlaneSlice& slice) {
  std::vector<Segment2> segs;
  for (int c = 0; c < static_cast<int>(slice.chains.size()); ++c) {
    const SlicePolyline& ch = slice.chains[c];
    const int n = static_cast<int>(ch.points.size());
    const int m = ch.closed ? n : n - 1;
    for (int i = 0; i < m; ++i) {
      const Point2& a = ch.points[i];
      const Point2& b = ch.points[(i + 1) % n];
      if (a == b) continue;
      segs.push_back({a, b, ch.articulator, c, i});
    }
  }
  return segs;
}

SegmentGrid::SegmentGrid(std::vector<Segment2> segments) : segs_(std::move(segments)) {
  if (segs_.empty()) return;
  double total = 0.0;
  for (const Segment2& s : segs_) {
    bounds_.extend(s.a);
    bounds_.extend(s.b);
    total += (s.b - s.a).norm();
  }
  const Eigen::Vector2d ext = bounds_.sizes().cwiseMax(1e-9);
  // Cells about twice the mean segment length, but never more than ~4 cells per segment overall.
  const double mean = total / segs_.size();
  const double min_cell = std::sqrt(ext.x() * ext.y() / (4.0 * segs_.size()));
  cell_ = std::max({2.0 * mean, min_cell, 1e-6});
  nx_ = std::max(1, static_cast<int>(std::ceil(ext.x() / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(ext.y() / cell_)));
  std::vector<int> count(static_cast<size_t>(nx_) * ny_ + 1, 0);
  auto cells_of = [&](const Segment2& s, auto&& f) {
    Eigen::AlignedBox2d b;
    b.extend(s.a);
    b.extend(s.b);
    int i0, j0, i1, j1;
    cell_range(b, i0, j0, i1, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) f(j * nx_ + i);
  };
  for (const Segment2& s : segs_) cells_of(s, [&](int c) { ++count[c + 1]; });
  start_.assign(count.size(), 0);
  for (size_t c = 1; c < count.size(); ++c) start_[c] = start_[c - 1] + count[c];
  items_.resize(start_.back());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int k = 0; k < static_cast<int>(segs_.size()); ++k) cells_of(segs_[k], [&](int c) { items_[fill[c]++] = k; });
  stamp_.assign(segs_.size(), 0);
}

void SegmentGrid::cell_range(const Eigen::AlignedBox2d& box, int& i0, int& j0, int& i1, int& j1) const {
  auto ci = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - bounds_.min().x()) / cell_)), 0, nx_ - 1); };
  auto cj = [&](double y) { return std::clamp(static_cast<int>(std::floor((y - bounds_.min().y()) / cell_)), 0, ny_ - 1); };
  i0 = ci(box.min().x());
  i1 = ci(box.max().x());
  j0 = cj(box.min().y());
  j1 = cj(box.max().y());
}

void SegmentGrid::for_each_in_box(const Eigen::AlignedBox2d& box, const std::function<void(int)>& f) const {
  if (segs_.empty() || !box.intersects(bounds_)) return;
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    epoch_ = 1;
  }
  int i0, j0, i1, j1;
  cell_range(box, i0, j0, i1, j1);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const int c = j * nx_ + i;
      for (int k = start_[c]; k < start_[c + 1]; ++k) {
        const int s = items_[k];
        if (stamp_[s] == epoch_) continue;
        stamp_[s] = epoch_;
        f(s);
      }
    }
}

static std::string fmt_point(const Point2& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

void validate_point(const Point2& p, const std::string& what, const std::string& method) {
  if (!p.allFinite()) throw InputError(method + ": " + what + " must be finite, got " + fmt_point(p));
}

void validate_window(const BoundaryWindow& w, const std::string& method) {
  validate_point(w.center, "window.center", method);
  if (!(w.radius_mm > 0.0) || !std::isfinite(w.radius_mm))
    throw InputError(method + ": window.radius_mm must be a positive number, got " + std::to_string(w.radius_mm));
}

void validate_slice(const PlaneSlice& slice, const std::string& method) {
  for (size_t c = 0; c < slice.chains.size(); ++c) {
    const SlicePolyline& ch = slice.chains[c];
    if (ch.articulator < 0)
      throw InputError(method + ": chains[" + std::to_string(c) + "].articulator must be >= 0, got " +
                       std::to_string(ch.articulator));
    for (size_t i = 0; i < ch.points.size(); ++i)
      if (!ch.points[i].allFinite())
        throw InputError(method + ": chains[" + std::to_string(c) + "].points[" + std::to_string(i) +
                         "] is not finite");
  }
}

bool window_contains(const BoundaryWindow& w, const Point2& p) {
  const Point2 d = p - w.center;
  if (w.square) return std::abs(d.x()) < w.radius_mm && std::abs(d.y()) < w.radius_mm;
  return d.norm() < w.radius_mm;
}

double window_clearance(const BoundaryWindow& w, const Point2& p) {
  const Point2 d = p - w.center;
  if (w.square) return w.radius_mm - std::max(std::abs(d.x()), std::abs(d.y()));
  return w.radius_mm - d.norm();
}

Ring2 window_ring(const BoundaryWindow& w, int segments) {
  Ring2 r;
  if (w.square) {
    const double h = w.radius_mm;
    r = {w.center + Point2(-h, -h), w.center + Point2(h, -h), w.center + Point2(h, h), w.center + Point2(-h, h)};
    return r;
  }
  const int n = std::max(8, segments);
  const double R = w.radius_mm / std::cos(std::numbers::pi / n);  // circumscribed: the polygon contains the disk
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    r.push_back(w.center + R * Point2(std::cos(a), std::sin(a)));
  }
  return r;
}

bool inside_articulator(const PlaneSlice& slice, int articulator, const Point2& p) {
  bool in = false;
  for (const SlicePolyline& ch : slice.chains)
    if (ch.articulator == articulator && ch.closed && ch.points.size() >= 3 && contains(ch.points, p)) in = !in;
  return in;
}

int articulator_containing(const PlaneSlice& slice, const Point2& p) {
  std::vector<char> parity;
  for (const SlicePolyline& ch : slice.chains) {
    if (!ch.closed || ch.points.size() < 3 || !contains(ch.points, p)) continue;
    if (ch.articulator >= static_cast<int>(parity.size())) parity.resize(ch.articulator + 1, 0);
    parity[ch.articulator] ^= 1;
  }
  for (size_t a = 0; a < parity.size(); ++a)
    if (parity[a]) return static_cast<int>(a);
  return -1;
}

std::vector<SectionPolygon> assemble_polygons(std::vector<Ring2> rings, std::vector<std::vector<int>> labels) {
  std::vector<int> outers, holes;
  for (size_t i = 0; i < rings.size(); ++i) {
    simplify_ring(rings[i], labels[i], 1e-9);
    if (rings[i].size() < 3) continue;
    (signed_area(rings[i]) > 0 ? outers : holes).push_back(static_cast<int>(i));
  }
  std::vector<SectionPolygon> polys(outers.size());
  for (size_t k = 0; k < outers.size(); ++k) {
    polys[k].shape.outer = rings[outers[k]];
    polys[k].shape.outer_labels = labels[outers[k]];
  }
  for (int h : holes) {
    // A point just inside the hole (to the right of its first edge: holes are CW) decides its outer ring.
    const Ring2& r = rings[h];
    const Point2 e = r[1] - r[0];
    const Point2 probe = 0.5 * (r[0] + r[1]) + 1e-7 * Point2(e.y(), -e.x());
    int best = -1;
    double best_area = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < outers.size(); ++k) {
      const double a = signed_area(rings[outers[k]]);
      if ((outers.size() == 1 || contains(rings[outers[k]], probe)) && a < best_area) {
        best = static_cast<int>(k);
        best_area = a;
      }
    }
    if (best < 0) continue;
    polys[best].shape.holes.push_back(r);
    polys[best].shape.hole_labels.push_back(labels[h]);
  }
  for (SectionPolygon& p : polys) {
    p.area = area(p.shape);
    p.perimeter = perimeter(p.shape.outer);
    for (const Ring2& h : p.shape.holes) p.perimeter += perimeter(h);
    p.centroid = centroid(p.shape);
  }
  std::sort(polys.begin(), polys.end(), [](const SectionPolygon& a, const SectionPolygon& b) { return a.area > b.area; });
  return polys;
}

void simplify_ring(Ring2& ring, std::vector<int>& labels, double tolerance, std::vector<int>* payload) {
  if (labels.size() != ring.size()) labels.assign(ring.size(), kBridgeEdge);
  if (payload && payload->size() != ring.size()) payload->assign(ring.size(), -1);
  const int n0 = static_cast<int>(ring.size());
  if (n0 <= 3) return;
  // Passes that drop non-adjacent vertices, so every kept vertex is followed by at most one dropped one and the
  // merged edge simply takes the dropped vertex's outgoing label. A vertex's verdict depends only on itself, its
  // two neighbours and their labels, so after the first pass only the neighbours of dropped vertices are looked at
  // again (a straight run of m vertices takes log2(m) passes; LoS rings bridge runs of dozens of rays). The ring is
  // a linked list over the original indices; the order of evaluation within a pass is that of the full scan.
  std::vector<int> prev(n0), next(n0);
  for (int i = 0; i < n0; ++i) {
    prev[i] = (i + n0 - 1) % n0;
    next[i] = (i + 1) % n0;
  }
  std::vector<char> alive(n0, 1), drop(n0, 0), queued(n0, 0);
  std::vector<int> todo(n0), dropped;
  for (int i = 0; i < n0; ++i) todo[i] = i;
  int n = n0, first = 0, last = n0 - 1;  // the alive vertices with the lowest and highest index
  while (n > 3 && !todo.empty()) {
    dropped.clear();
    for (const int i : todo) {
      if (n - static_cast<int>(dropped.size()) <= 3) break;
      const int ip = prev[i], in = next[i];
      if (drop[ip] || (i == last && drop[first])) continue;
      const Point2 d1 = ring[i] - ring[ip], d2 = ring[in] - ring[i];
      const bool dup = d1.norm() <= tolerance;
      const Point2 chord = ring[in] - ring[ip];
      const double cl = chord.norm();
      const double cross = d1.x() * d2.y() - d1.y() * d2.x();
      const bool straight =
          labels[ip] == labels[i] && cl > 0 && std::abs(cross) / cl <= tolerance && d1.dot(d2) > 0;
      const bool spike = cl <= tolerance;  // p -> q -> p: a zero-width antenna left by snapping
      if (dup || straight || spike) {
        drop[i] = 1;
        dropped.push_back(i);
      }
    }
    if (dropped.empty()) break;
    todo.clear();
    for (const int i : dropped) {
      const int ip = prev[i], in = next[i];
      labels[ip] = labels[i];
      next[ip] = in;
      prev[in] = ip;
      alive[i] = 0;
      drop[i] = 0;
      --n;
      for (const int k : {ip, in})
        if (!queued[k]) {
          queued[k] = 1;
          todo.push_back(k);
        }
    }
    while (!alive[first]) ++first;
    while (!alive[last]) --last;
    std::sort(todo.begin(), todo.end());
    todo.erase(std::remove_if(todo.begin(), todo.end(), [&](int k) { return !alive[k]; }), todo.end());
    for (const int k : todo) queued[k] = 0;
    for (const int i : dropped) queued[i] = 0;
  }
  int w = 0;
  for (int i = 0; i < n0; ++i) {
    if (!alive[i]) continue;
    ring[w] = ring[i];
    labels[w] = labels[i];
    if (payload) (*payload)[w] = (*payload)[i];
    ++w;
  }
  ring.resize(w);
  labels.resize(w);
  if (payload) payload->resize(w);
}

namespace {
double point_segment_distance(const Point2& p, const Point2& a, const Point2& b) {
  return (closest_on_segment(a, b, p) - p).norm();
}
// Zero when the segments cross properly; otherwise the smallest endpoint-to-segment distance. Where rounding could
// flip an orientation sign, an endpoint lies within rounding distance of the other segment, so the endpoint
// distances already report the pair as conflicting for any tolerance above the rounding error.
double segment_distance(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  auto orient = [](const Point2& p, const Point2& q, const Point2& r) {
    return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
  };
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d), point_segment_distance(c, a, b),
                   point_segment_distance(d, a, b)});
}
}  // namespace

std::vector<RingConflict> ring_conflicts(const std::vector<Ring2>& rings, double tolerance) {
  std::vector<RingConflict> out;
  struct Edge {
    double x0, x1, y0, y1;
    int ring, index;
  };
  std::vector<Edge> edges;
  for (int r = 0; r < static_cast<int>(rings.size()); ++r) {
    const Ring2& ring = rings[r];
    const int n = static_cast<int>(ring.size());
    if (n < 3) {
      out.push_back({r, -1, r, -1});
      continue;
    }
    for (int i = 0; i < n; ++i) {
      const Point2& a = ring[i];
      const Point2& b = ring[(i + 1) % n];
      if ((b - a).norm() <= tolerance) out.push_back({r, i, r, i});
      edges.push_back({std::min(a.x(), b.x()) - tolerance, std::max(a.x(), b.x()) + tolerance,
                       std::min(a.y(), b.y()) - tolerance, std::max(a.y(), b.y()) + tolerance, r, i});
    }
  }
  // Sweep along x over the boxes (grown by the tolerance): only pairs whose boxes overlap are tested.
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.x0 < b.x0; });
  for (size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    const Ring2& re = rings[e.ring];
    const int ne = static_cast<int>(re.size());
    const Point2& a = re[e.index];
    const Point2& b = re[(e.index + 1) % ne];
    for (size_t j = i + 1; j < edges.size() && edges[j].x0 <= e.x1; ++j) {
      const Edge& f = edges[j];
      if (f.y0 > e.y1 || f.y1 < e.y0) continue;
      const Ring2& rf = rings[f.ring];
      const Point2& c = rf[f.index];
      const int nf = static_cast<int>(rf.size());
      const Point2& d = rf[(f.index + 1) % nf];
      double dist;
      if (e.ring == f.ring && (f.index == (e.index + 1) % ne || e.index == (f.index + 1) % ne)) {
        // Neighbours share a vertex; they conflict when one folds back onto the other (a spike).
        const bool e_first = f.index == (e.index + 1) % ne;
        const Point2& p = e_first ? a : c;  // the start of the first edge
        const Point2& q = e_first ? d : b;  // the end of the second edge
        dist = std::min(e_first ? point_segment_distance(p, c, d) : point_segment_distance(p, a, b),
                        e_first ? point_segment_distance(q, a, b) : point_segment_distance(q, c, d));
      } else {
        dist = segment_distance(a, b, c, d);
      }
      if (dist <= tolerance) out.push_back({e.ring, e.index, f.ring, f.index});
    }
  }
  for (int r = 0; r < static_cast<int>(rings.size()); ++r)
    if (rings[r].size() == 3 && std::abs(signed_area(rings[r])) <= tolerance * tolerance)
      out.push_back({r, 0, r, 1});
  return out;
}

void relabel_as_bridge(std::vector<SectionPolygon>& polygons, int label) {
  for (SectionPolygon& p : polygons) {
    for (int& l : p.shape.outer_labels)
      if (l == label) l = kBridgeEdge;
    for (auto& hl : p.shape.hole_labels)
      for (int& l : hl)
        if (l == label) l = kBridgeEdge;
  }
}

std::vector<GapBridge> bridges_from_labels(const std::vector<SectionPolygon>& polygons) {
  std::vector<GapBridge> out;
  auto scan = [&](const Ring2& r, const std::vector<int>& l) {
    const int n = static_cast<int>(r.size());
    if (n < 2 || static_cast<int>(l.size()) != n) return;
    int start = -1;
    for (int i = 0; i < n; ++i)
      if (l[i] != kBridgeEdge) {
        start = i;
        break;
      }
    if (start < 0) return;  // all bridge: no articulator boundary at all
    for (int k = 1; k <= n; ++k) {
      const int i = (start + k) % n;
      if (l[i] != kBridgeEdge) continue;
      int j = i;
      while (l[j % n] == kBridgeEdge) ++j;
      GapBridge g;
      g.a = r[i];
      g.b = r[j % n];
      g.articulator_a = l[(i + n - 1) % n];
      g.articulator_b = l[j % n];
      g.width = (g.b - g.a).norm();
      out.push_back(g);
      k += (j - i);
    }
  };
  for (const SectionPolygon& p : polygons) {
    scan(p.shape.outer, p.shape.outer_labels);
    for (size_t h = 0; h < p.shape.holes.size(); ++h) scan(p.shape.holes[h], p.shape.hole_labels[h]);
  }
  return out;
}

}  // namespace vtrecon::detail
