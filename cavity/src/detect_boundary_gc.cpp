#include <vtrecon/cavity/detect_boundary_gc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <numbers>

#include <vtrecon/error.hpp>

#include "boundary_common.hpp"
#include "boundary_gb_core.hpp"

namespace vtrecon {
namespace {

using detail::Segment2;
using detail::SegmentGrid;

struct Disk {
  Point2 c;
  double r;
  int region;
  int parent;  // the disk whose border spawned it, -1 for a seed
};

// Uniform grid of disk ids over the window's bounding box, for "is this point inside some disk" queries.
class DiskIndex {
 public:
  DiskIndex(const Eigen::AlignedBox2d& box, double cell) : box_(box), cell_(cell) {
    nx_ = std::max(1, static_cast<int>(std::ceil(box.sizes().x() / cell)));
    ny_ = std::max(1, static_cast<int>(std::ceil(box.sizes().y() / cell)));
    cells_.resize(static_cast<size_t>(nx_) * ny_);
  }
  void add(int id, const Disk& d) {
    int i0, j0, i1, j1;
    range(d.c - Point2(d.r, d.r), d.c + Point2(d.r, d.r), i0, j0, i1, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) cells_[j * nx_ + i].push_back(id);
  }
  bool covered(const Point2& p, const std::vector<Disk>& disks) const {
    int i0, j0, i1, j1;
    range(p, p, i0, j0, i1, j1);
    for (int id : cells_[j0 * nx_ + i0]) {
      const Disk& d = disks[id];
      const double rr = d.r * (1.0 - 1e-9);
      if ((p - d.c).squaredNorm() < rr * rr) return true;
    }
    return false;
  }

 private:
  void range(const Point2& lo, const Point2& hi, int& i0, int& j0, int& i1, int& j1) const {
    auto ci = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - box_.min().x()) / cell_)), 0, nx_ - 1); };
    auto cj = [&](double y) { return std::clamp(static_cast<int>(std::floor((y - box_.min().y()) / cell_)), 0, ny_ - 1); };
    i0 = ci(lo.x());
    i1 = ci(hi.x());
    j0 = cj(lo.y());
    j1 = cj(hi.y());
  }
  Eigen::AlignedBox2d box_;
  double cell_;
  int nx_, ny_;
  std::vector<std::vector<int>> cells_;
};

struct Growth {
  bool leaked = false;
  Point2 leak_point = Point2::Zero();
};

// Marching squares on the signed distance to the union of disks (positive inside); rings have the inside on their
// left, so outer rings come out counter-clockwise and holes clockwise.
std::vector<Ring2> trace_union(const std::vector<Disk>& disks, const std::vector<char>& alive, double h) {
  Eigen::AlignedBox2d box;
  for (size_t k = 0; k < disks.size(); ++k)
    if (alive[disks[k].region]) {
      box.extend(disks[k].c - Point2(disks[k].r, disks[k].r));
      box.extend(disks[k].c + Point2(disks[k].r, disks[k].r));
    }
  if (box.isEmpty()) return {};
  const Point2 o = box.min() - Point2(2 * h, 2 * h);
  const int nx = static_cast<int>(std::ceil((box.sizes().x() + 4 * h) / h));
  const int ny = static_cast<int>(std::ceil((box.sizes().y() + 4 * h) / h));
  const int NX = nx + 1, NY = ny + 1;
  std::vector<double> f(static_cast<size_t>(NX) * NY, -1e300);
  for (const Disk& d : disks) {
    if (!alive[d.region]) continue;
    const double e = d.r + 2 * h;
    const int i0 = std::max(0, static_cast<int>(std::floor((d.c.x() - e - o.x()) / h)));
    const int i1 = std::min(nx, static_cast<int>(std::ceil((d.c.x() + e - o.x()) / h)));
    const int j0 = std::max(0, static_cast<int>(std::floor((d.c.y() - e - o.y()) / h)));
    const int j1 = std::min(ny, static_cast<int>(std::ceil((d.c.y() + e - o.y()) / h)));
    for (int j = j0; j <= j1; ++j) {
      const double dy = o.y() + j * h - d.c.y();
      double* row = &f[static_cast<size_t>(j) * NX];
      for (int i = i0; i <= i1; ++i) {
        const double dx = o.x() + i * h - d.c.x();
        const double v = d.r - std::sqrt(dx * dx + dy * dy);
        if (v > row[i]) row[i] = v;
      }
    }
  }
  auto node = [&](int i, int j) { return f[static_cast<size_t>(j) * NX + i]; };
  // Edge ids: 2 * node + 0 for the edge to the right neighbour, + 1 for the edge to the upper neighbour.
  auto hid = [&](int i, int j) { return 2 * (j * NX + i); };
  auto vid = [&](int i, int j) { return 2 * (j * NX + i) + 1; };
  std::vector<int> next(static_cast<size_t>(2) * NX * NY, -1);
  std::vector<int> starts;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double v[4] = {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)};
      const bool in[4] = {v[0] > 0, v[1] > 0, v[2] > 0, v[3] > 0};
      const int n_in = in[0] + in[1] + in[2] + in[3];
      if (n_in == 0 || n_in == 4) continue;
      const int eid[4] = {hid(i, j), vid(i + 1, j), hid(i, j + 1), vid(i, j)};
      const bool saddle = n_in == 2 && in[0] == in[2];
      const bool center_in = 0.25 * (std::max(v[0], -1.0) + std::max(v[1], -1.0) + std::max(v[2], -1.0) +
                                     std::max(v[3], -1.0)) > 0;
      for (int k = 0; k < 4; ++k) {
        if (!(in[k] && !in[(k + 1) % 4])) continue;  // exit edge: inside -> outside walking the cell CCW
        const int step = (!saddle || center_in) ? 1 : 3;
        for (int m = (k + step) % 4, t = 0; t < 3; m = (m + step) % 4, ++t)
          if (!in[m] && in[(m + 1) % 4]) {
            next[eid[k]] = eid[m];
            starts.push_back(eid[k]);
            break;
          }
      }
    }
  auto point_of = [&](int id) {
    const int nidx = id / 2;
    const int i = nidx % NX, j = nidx / NX;
    const int i2 = (id % 2) ? i : i + 1, j2 = (id % 2) ? j + 1 : j;
    const double f0 = node(i, j), f1 = node(i2, j2);
    const double t = f0 / (f0 - f1);
    const Point2 p0 = o + h * Point2(i, j), p1 = o + h * Point2(i2, j2);
    return Point2(p0 + t * (p1 - p0));
  };
  std::vector<Ring2> rings;
  for (int s : starts) {
    if (next[s] < 0) continue;
    Ring2 r;
    int id = s;
    while (id >= 0 && next[id] >= 0) {
      r.push_back(point_of(id));
      const int nx_id = next[id];
      next[id] = -1;
      id = nx_id;
    }
    if (r.size() >= 3) rings.push_back(std::move(r));
  }
  return rings;
}

}  // namespace

Section detect_boundary_gc(const PlaneSlice& slice, const Point2& seed, const GcOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  detail::validate_slice(slice, "GC");
  detail::validate_point(seed, "seed", "GC");
  detail::validate_window(opt.window, "GC");
  if (!(opt.r_min > 0.0) || !std::isfinite(opt.r_min))
    throw InputError("GC: r_min must be a positive number of mm, got " + std::to_string(opt.r_min));
  if (opt.samples_per_disk < 6)
    throw InputError("GC: samples_per_disk must be at least 6, got " + std::to_string(opt.samples_per_disk));
  if (!(opt.grid_step >= 0.0) || !(opt.snap_factor >= 0.0) || opt.max_disks < 1)
    throw InputError("GC: grid_step and snap_factor must be >= 0 and max_disks >= 1");
  const BoundaryWindow& win = opt.window;
  if (!detail::window_contains(win, seed))
    throw InputError("GC: the seed " + detail::point_text(seed) + " lies outside the window (centre " +
                     detail::point_text(win.center) + ", radius " + std::to_string(win.radius) + " mm)");
  if (const int a = detail::articulator_containing(slice, seed); a >= 0)
    throw RunError("GC: the seed " + detail::point_text(seed) + " lies inside articulator " + std::to_string(a) +
                   ", not in the air region; seed the plane from the previous section's centroid or the midline");

  Section sec;
  sec.plane = slice.plane;
  sec.seed = seed;
  sec.diagnostics.method = "GC";
  const SegmentGrid grid(detail::slice_segments(slice));
  const std::vector<Segment2>& segs = grid.segments();
  const double rmin = opt.r_min;

  const Eigen::AlignedBox2d wbox(win.center - Point2(win.radius, win.radius), win.center + Point2(win.radius, win.radius));
  std::vector<Disk> disks;
  DiskIndex index(wbox, std::max(rmin, 2.0 * win.radius / 256.0));
  const int K = opt.samples_per_disk;

  auto grow = [&](const Point2& p0, double r0, int region) {
    Growth g;
    std::deque<int> queue;
    int parent = -1;
    auto add = [&](const Point2& c, double r) {
      if (static_cast<int>(disks.size()) >= opt.max_disks)
        throw RunError("GC: more than max_disks = " + std::to_string(opt.max_disks) +
                       " disks in one plane; r_min = " + std::to_string(rmin) + " mm is too small for the window");
      if (detail::window_clearance(win, c) <= r) {
        // Where it leaked: the narrowest disk on the chain of parents from the seed, i.e. the passage it escaped by.
        g.leaked = true;
        g.leak_point = c;
        double narrowest = r;
        for (int k = parent; k >= 0; k = disks[k].parent)
          if (disks[k].r < narrowest) {
            narrowest = disks[k].r;
            g.leak_point = disks[k].c;
          }
        return false;
      }
      disks.push_back({c, r, region, parent});
      index.add(static_cast<int>(disks.size()) - 1, disks.back());
      queue.push_back(static_cast<int>(disks.size()) - 1);
      return true;
    };
    if (!add(p0, r0)) return g;
    while (!queue.empty()) {
      const Disk d = disks[queue.front()];
      const int id = queue.front();
      queue.pop_front();
      parent = id;
      const double phase = (id % 2) ? 0.5 : 0.0;  // staggered samples between neighbouring disks
      for (int k = 0; k < K; ++k) {
        const double a = 2.0 * std::numbers::pi * (k + phase) / K;
        Point2 b = d.c + d.r * Point2(std::cos(a), std::sin(a));
        if (index.covered(b, disks)) continue;
        const auto nn = grid.nearest(b);
        double rb = nn.distance;
        if (rb < rmin) {
          // Slide away from the nearest boundary point to free radius r_min: the disk still contains b, so it is
          // connected to its parent, and passages at least 2*r_min wide can be entered.
          if (nn.segment < 0 || rb <= 1e-12) continue;
          const Point2 b2 = nn.point + (b - nn.point) * (rmin * (1.0 + 1e-6) / rb);
          if (index.covered(b2, disks)) continue;
          const double rb2 = grid.nearest(b2).distance;
          if (rb2 < rmin) continue;
          b = b2;
          rb = rb2;
        }
        if (!add(b, rb)) return g;
      }
    }
    return g;
  };

  const auto nn_seed = grid.nearest(seed);
  if (nn_seed.distance < rmin)
    throw RunError("GC: no disk of radius r_min = " + std::to_string(rmin) + " mm fits at the seed " +
                   detail::point_text(seed) + ": its free radius is " + std::to_string(nn_seed.distance) +
                   " mm (nearest: articulator " + std::to_string(segs[nn_seed.segment].articulator) + ")");
  const Growth main = grow(seed, nn_seed.distance, 0);
  std::vector<char> alive{1};
  if (main.leaked) {
    sec.diagnostics.leaked = true;
    sec.diagnostics.leak_point = main.leak_point;
    sec.diagnostics.message =
        segs.empty() ? "GC: the plane cuts no articulator: the seed's disk reaches the window border"
                     : "GC: the region grown from the seed reaches the window border through a passage wider "
                       "than 2*r_min = " + std::to_string(2 * rmin) + " mm; its narrowest point is near " +
                           detail::point_text(main.leak_point);
    sec.diagnostics.disks = static_cast<int>(disks.size());
    sec.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return sec;
  }

  if (opt.find_enclosed && !segs.empty()) {
    // Lattice of candidate seeds; candidates inside a closed section (per-chain even-odd along each row) are skipped.
    Eigen::AlignedBox2d box;
    for (const Segment2& s : segs) {
      box.extend(s.a);
      box.extend(s.b);
    }
    box = box.intersection(wbox);
    const double step = std::max(2.0 * rmin, box.sizes().maxCoeff() / 128.0);
    int narts = 0;
    for (const SlicePolyline& ch : slice.chains) narts = std::max(narts, ch.articulator + 1);
    std::vector<char> parity(narts, 0);  // per articulator: even-odd over its chains
    for (double y = box.min().y() + 0.5 * step; y < box.max().y(); y += step) {
      std::vector<std::pair<double, int>> xs;
      grid.for_each_in_box(Eigen::AlignedBox2d(Point2(box.min().x() - 1, y), Point2(box.max().x() + 1, y)), [&](int s) {
        const Segment2& sg = segs[s];
        if (!slice.chains[sg.chain].closed) return;
        if ((sg.a.y() > y) == (sg.b.y() > y)) return;
        xs.push_back({sg.a.x() + (y - sg.a.y()) / (sg.b.y() - sg.a.y()) * (sg.b.x() - sg.a.x()), sg.articulator});
      });
      std::sort(xs.begin(), xs.end());
      std::fill(parity.begin(), parity.end(), 0);
      int inside = 0;
      size_t q = 0;
      for (double x = box.min().x() + 0.5 * step; x < box.max().x(); x += step) {
        for (; q < xs.size() && xs[q].first < x; ++q) {
          char& pc = parity[xs[q].second];
          pc ^= 1;
          inside += pc ? 1 : -1;
        }
        const Point2 p(x, y);
        if (inside > 0 || !detail::window_contains(win, p) || index.covered(p, disks)) continue;
        const double r = grid.nearest(p).distance;
        if (r < rmin) continue;
        const int region = static_cast<int>(alive.size());
        alive.push_back(1);
        if (grow(p, r, region).leaked) alive[region] = 0;  // outside air: its disks stay to mark it explored
      }
    }
  }

  int kept = 0;
  for (const Disk& d : disks) kept += alive[d.region] ? 1 : 0;
  sec.diagnostics.disks = kept;
  const double extent = std::max(wbox.sizes().maxCoeff(), 1e-6);
  double h = opt.grid_step;
  if (h <= 0.0) {
    Eigen::AlignedBox2d ub;
    for (const Disk& d : disks)
      if (alive[d.region]) {
        ub.extend(d.c - Point2(d.r, d.r));
        ub.extend(d.c + Point2(d.r, d.r));
      }
    h = std::max(rmin / 4.0, (ub.isEmpty() ? extent : ub.sizes().maxCoeff()) / 512.0);
  }
  std::vector<Ring2> rings = trace_union(disks, alive, h);

  // Snap every contour vertex onto its nearest boundary point; label edges by the boundary they run along.
  const double snap = opt.snap_factor * rmin;
  std::vector<std::vector<int>> labels(rings.size());
  auto along_boundary = [&](int s0, int s1, const Point2& p0, const Point2& p1) {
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
  };
  for (size_t k = 0; k < rings.size(); ++k) {
    Ring2& r = rings[k];
    std::vector<int> on(r.size(), -1);
    for (size_t i = 0; i < r.size(); ++i) {
      const auto nn = grid.nearest(r[i], snap);
      if (nn.segment >= 0) {
        r[i] = nn.point;
        on[i] = nn.segment;
      }
    }
    std::vector<int> l(r.size());
    for (size_t i = 0; i < r.size(); ++i) {
      const size_t j = (i + 1) % r.size();
      l[i] = (on[i] >= 0 && on[j] >= 0 && along_boundary(on[i], on[j], r[i], r[j])) ? segs[on[i]].articulator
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
    Ring2 r2;
    std::vector<int> l2;
    for (size_t i = 0; i < r.size(); ++i) {
      const size_t j = (i + 1) % r.size();
      std::vector<Pt> pts{{r[i], on[i]}, {r[j], on[j]}};
      std::vector<int> lab{l[i]};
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
        r2.push_back(pts[m].p);
        l2.push_back(lab[m]);
      }
    }
    r.swap(r2);
    labels[k] = std::move(l2);
    detail::simplify_ring(r, labels[k], 1e-7);
  }
  sec.polygons = detail::assemble_polygons(std::move(rings), std::move(labels));
  update_measures(sec);
  sec.diagnostics.bridges = detail::bridges_from_labels(sec.polygons);
  const int regions = static_cast<int>(std::count(alive.begin(), alive.end(), 1));
  if (regions > 1) sec.diagnostics.message = std::to_string(regions - 1) + " enclosed side region(s) found";
  sec.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sec;
}

}  // namespace vtrecon
