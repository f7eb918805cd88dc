#include <vtrecon/cavity/detect_boundary_gc.hpp>

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <deque>
#include <queue>
#include <numbers>
#include <string>

#include <vtrecon/error.hpp>

#include "boundary/boundary_common.hpp"
#include "boundary/boundary_gb_core.hpp"
#include "boundary/gc_snap_rings.hpp"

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

// Uniform grid over the window's bounding box for "is this point inside some disk" queries. A cell that lies wholly
// inside a disk is flagged full and answers at once; a disk is listed only in the cells its border crosses, so
// adding a disk costs its perimeter in cells, not its area (the first disks of a plane span thousands of cells).
// The lists are singly linked through one array: no allocation per cell.
class DiskIndex {
 public:
  DiskIndex(const Eigen::AlignedBox2d& box, double cell) : box_(box), cell_(cell) {
    nx_ = std::max(1, static_cast<int>(std::ceil(box.sizes().x() / cell)));
    ny_ = std::max(1, static_cast<int>(std::ceil(box.sizes().y() / cell)));
    head_.assign(static_cast<size_t>(nx_) * ny_, -1);
    full_.assign(static_cast<size_t>(nx_) * ny_, -1);
  }
  void add(int id, const Disk& d) {
    const double rr = shrunk(d.r);
    const double rr2 = rr * rr;
    // Cell corners carry the rounding of box_.min() + i * cell_ against the floor() in cell_of(): judge "wholly
    // inside" and "misses" with a margin, so either can only err towards listing the disk.
    const double margin = 1e-9 * (cell_ + std::abs(box_.min().x()) + std::abs(box_.min().y()) + d.r);
    int i0, j0, i1, j1;
    range(d.c - Point2(d.r, d.r), d.c + Point2(d.r, d.r), i0, j0, i1, j1);
    for (int j = j0; j <= j1; ++j) {
      const double y0 = box_.min().y() + j * cell_ - margin, y1 = box_.min().y() + (j + 1) * cell_ + margin;
      const double ny = std::max({y0 - d.c.y(), 0.0, d.c.y() - y1});
      const double fy = std::max(std::abs(y0 - d.c.y()), std::abs(y1 - d.c.y()));
      for (int i = i0; i <= i1; ++i) {
        const int c = j * nx_ + i;
        if (full_[c] >= 0) continue;
        const double x0 = box_.min().x() + i * cell_ - margin, x1 = box_.min().x() + (i + 1) * cell_ + margin;
        const double nxd = std::max({x0 - d.c.x(), 0.0, d.c.x() - x1});
        if (nxd * nxd + ny * ny >= rr2) continue;  // the closed cell misses the open disk
        const double fx = std::max(std::abs(x0 - d.c.x()), std::abs(x1 - d.c.x()));
        if (fx * fx + fy * fy < rr2) {
          full_[c] = id;  // every corner inside: the convex disk holds the whole cell
          continue;
        }
        next_.push_back(head_[c]);
        item_.push_back(id);
        head_[c] = static_cast<int>(item_.size()) - 1;
      }
    }
  }
  bool covered(const Point2& p, const std::vector<Disk>& disks) const { return covering(p, disks) >= 0; }
  // A disk that holds p (the one that filled its cell, else the newest listed one), or -1.
  int covering(const Point2& p, const std::vector<Disk>& disks) const {
    // Disks lie inside the window, so a point outside its box is in none of them.
    if (!box_.contains(p)) return -1;
    const int c = cell_of(p);
    if (full_[c] >= 0) return full_[c];
    for (int k = head_[c]; k >= 0; k = next_[k]) {
      const Disk& d = disks[item_[k]];
      const double rr = shrunk(d.r);
      if ((p - d.c).squaredNorm() < rr * rr) return item_[k];
    }
    return -1;
  }

 private:
  static double shrunk(double r) { return r * (1.0 - 1e-9); }
  int cell_of(const Point2& p) const {
    int i0, j0, i1, j1;
    range(p, p, i0, j0, i1, j1);
    return j0 * nx_ + i0;
  }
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
  std::vector<int> head_, next_, item_;  // per cell the newest listed disk; per listing the next one and the disk
  std::vector<int> full_;  // per cell: a disk that holds all of it, or -1
};

struct Growth {
  bool leaked = false;
  Point2 leak_point = Point2::Zero();
  std::vector<Point2> path;    // seed .. escaping disk
  std::vector<double> radius;  // their radii
  double narrowest = 0.0;
  int wrapped_chain = -1;  // >= 0: the escape was round the end of this open chain (GcOptions::open_chain_sides)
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
  // f is 1-Lipschitz (a max of distance functions), so a node above sqrt(2) * h has no neighbour in its cells on the
  // other side of zero: it never takes part in the interpolation or the saddle decision, and once a node is that
  // deep inside, later disks need not be evaluated there. Nodes that matter still get the exact max over all disks.
  const double deep = 1.5 * h;
  for (const Disk& d : disks) {
    if (!alive[d.region]) continue;
    const double e = d.r + 2 * h;
    const int j0 = std::max(0, static_cast<int>(std::floor((d.c.y() - e - o.y()) / h)));
    const int j1 = std::min(ny, static_cast<int>(std::ceil((d.c.y() + e - o.y()) / h)));
    for (int j = j0; j <= j1; ++j) {
      const double dy = o.y() + j * h - d.c.y();
      if (std::abs(dy) > e) continue;
      // Nodes of this row within distance e of the centre (the disk plus the 2h band the old box loop covered).
      const double half = std::sqrt(e * e - dy * dy);
      const int i0 = std::max(0, static_cast<int>(std::floor((d.c.x() - half - o.x()) / h)));
      const int i1 = std::min(nx, static_cast<int>(std::ceil((d.c.x() + half - o.x()) / h)));
      double* row = &f[static_cast<size_t>(j) * NX];
      for (int i = i0; i <= i1; ++i) {
        if (row[i] > deep) continue;
        const double reach = d.r - row[i];  // the disk raises the node iff its distance to c is below this
        if (reach <= 0) continue;
        const double dx = o.x() + i * h - d.c.x();
        const double q = dx * dx + dy * dy;
        if (q >= reach * reach) continue;
        const double v = d.r - std::sqrt(q);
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

namespace {
Section detect_gc(const PlaneSlice& slice, const Point2& seed, const GcOptions& opt, const EmbreeScene* scene,
                  const EmbreeScene* probe);
}

Section detect_boundary_gc(const PlaneSlice& slice, const Point2& seed, const GcOptions& opt) {
  return detect_gc(slice, seed, opt, nullptr, nullptr);
}

Section detect_boundary_gc(const PlaneSlice& slice, const Point2& seed, const GcOptions& opt,
                           const EmbreeScene& scene) {
  return detect_gc(slice, seed, opt, opt.clearance_3d ? &scene : nullptr, opt.enclosed_clearance_3d ? &scene : nullptr);
}

namespace {

// The overlap graph of the disks of `region` (local ids in `ids`): disks a and b are joined where a border sample of
// a lies inside b (the DiskIndex answers one disk per point, enough to keep the graph connected; a child always
// lies on its parent's border).
std::vector<std::vector<int>> overlap_graph(const std::vector<Disk>& disks, const DiskIndex& index,
                                            const std::vector<Point2>& directions, const std::vector<int>& ids) {
  std::vector<int> local(disks.size(), -1);
  for (size_t i = 0; i < ids.size(); ++i) local[ids[i]] = static_cast<int>(i);
  std::vector<std::vector<int>> adj(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) {
    const Disk& d = disks[ids[i]];
    for (const Point2& dir : directions) {
      const int other = index.covering(d.c + d.r * dir, disks);
      if (other < 0 || local[other] < 0 || local[other] == static_cast<int>(i)) continue;
      adj[i].push_back(local[other]);
      adj[local[other]].push_back(static_cast<int>(i));
    }
  }
  return adj;
}

// Pockets behind a neck (GcOptions::pocket_neck_ratio): the widest path from the seed's disk to every disk of
// `region`, as a maximum spanning tree (Prim) of the overlap graph whose edge weight is the smaller radius of the
// two disks. A tree edge of weight w cuts off the disks beyond it; when a disk there is wider than w / ratio and so
// is one on the seed's side, and the far side's widest disk is the smaller of the two, the far side is a pocket
// joined through a neck (the vestibule behind a slit in the teeth row): its disks move to the region `dead`.
// Returns the number of pockets dropped.
int drop_pockets(std::vector<Disk>& disks, const DiskIndex& index, const std::vector<Point2>& directions, int region,
                 int dead, double ratio) {
  std::vector<int> ids;
  for (int k = 0; k < static_cast<int>(disks.size()); ++k)
    if (disks[k].region == region) ids.push_back(k);
  const int n = static_cast<int>(ids.size());
  if (n < 3 || !(ratio > 0)) return 0;
  const std::vector<std::vector<int>> adj = overlap_graph(disks, index, directions, ids);
  std::vector<double> weight(n, -1.0);
  std::vector<char> done(n, 0);
  std::vector<std::vector<int>> children(n);
  std::priority_queue<std::pair<double, std::pair<int, int>>> heap;  // (weight, (node, tree parent))
  heap.push({std::numeric_limits<double>::infinity(), {0, -1}});     // ids[0]: the seed's disk, grown first
  while (!heap.empty()) {
    const auto [w, link] = heap.top();
    heap.pop();
    const int a = link.first;
    if (done[a]) continue;
    done[a] = 1;
    weight[a] = w;
    if (link.second >= 0) children[link.second].push_back(a);
    for (int b : adj[a])
      if (!done[b]) heap.push({std::min(disks[ids[a]].r, disks[ids[b]].r), {b, a}});
  }
  // The far side of each tree edge is the subtree below it; narrowest edges first, so a pocket is cut at its neck.
  std::vector<int> order;
  for (int a = 1; a < n; ++a)
    if (done[a]) order.push_back(a);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return weight[a] < weight[b]; });
  std::vector<char> dropped(n, 0);
  int pockets = 0;
  for (int a : order) {
    if (dropped[a]) continue;
    std::vector<int> sub{a};
    std::vector<char> in(n, 0);
    in[a] = 1;
    for (size_t q = 0; q < sub.size(); ++q)
      for (int c : children[sub[q]]) {
        in[c] = 1;
        sub.push_back(c);
      }
    double far = 0, near = 0;
    for (int k = 0; k < n; ++k) {
      if (dropped[k]) continue;
      double& side = in[k] ? far : near;
      side = std::max(side, disks[ids[k]].r);
    }
    const double w = weight[a];
    if (!(w < ratio * far && w < ratio * near && far < near)) continue;
    for (int k : sub) {
      dropped[k] = 1;
      disks[ids[k]].region = dead;
    }
    ++pockets;
  }
  return pockets;
}

// One GC run's state, shared by its steps: the plane's walls, the disks grown so far, and per region whether it
// is kept (alive), reached the window (outside), and which side of each open chain it touched.
class GcRun {
 public:
  GcRun(const PlaneSlice& slice_, const GcOptions& opt_, const EmbreeScene* scene_, const EmbreeScene* probe_)
      : slice(slice_),
        opt(opt_),
        scene(scene_),
        probe(probe_),
        grid(detail::slice_segments(slice_)),
        segs(grid.segments()),
        rmin(opt_.r_min_mm),
        win(opt_.window),
        wbox(win.center - Point2(win.radius_mm, win.radius_mm), win.center + Point2(win.radius_mm, win.radius_mm)),
        index(wbox, std::max(rmin, 2.0 * win.radius_mm / 256.0)),
        K(opt_.samples_per_disk),
        directions(2 * static_cast<size_t>(K)) {  // unit sample directions, phase 0 then phase 1/2
    for (int k = 0; k < 2 * K; ++k) {
      const double a = 2.0 * std::numbers::pi * ((k % K) + (k < K ? 0.0 : 0.5)) / K;
      directions[k] = Point2(std::cos(a), std::sin(a));
    }
  }

  // A disk centre in 3D: at least r_min_mm from every articulator surface (GcOptions::clearance_3d).
  bool free_in_3d(const Point2& c) const {
    return !scene || !(scene->closest_point(slice.plane.to_3d(c), rmin).distance < rmin);
  }
  // Which side of an open chain a disk touches (+1 left, -1 right, 0 at a vertex or a closed chain). An open chain
  // is a surface the data stops on (a cropped bone, a one-sided sheet): air lies on one side of it only, so a region
  // that touches both sides has gone round its end (or through a hole) into tissue or outside air.
  int open_side(const Point2& c, int seg) const {
    if (!opt.open_chain_sides || seg < 0) return 0;
    const Segment2& sg = segs[seg];
    if (slice.chains[sg.chain].closed) return 0;
    const Point2 e = sg.b - sg.a;
    const double t = (c - sg.a).dot(e) / e.squaredNorm();
    if (!(t > 1e-6 && t < 1.0 - 1e-6)) return 0;
    const double cr = e.x() * (c - sg.a).y() - e.y() * (c - sg.a).x();
    return cr > 0 ? 1 : (cr < 0 ? -1 : 0);
  }
  // Disk growth: breadth first from a disk at p0 of free radius r0, as region `region`, until the region is
  // enclosed or escapes to the window (the Growth says where and by which passage).
  Growth grow(const Point2& p0, double r0, int region);
  // Side regions: a lattice of candidate seeds outside every region and every closed section, each grown as a
  // region of its own; outside air stays as explored but not alive, and false air in oblique seams is dropped.
  void grow_enclosed_regions();
  // Side regions that are not the tract's: too far from the seed's region, or behind an open chain it lies against.
  void drop_outside_regions();
  // The border of the kept disks' union (marching squares at the options' grid step); counts the kept disks.
  std::vector<Ring2> trace(int& kept) const;

  const PlaneSlice& slice;
  const GcOptions& opt;
  const EmbreeScene* scene;
  const EmbreeScene* probe;
  const SegmentGrid grid;
  const std::vector<Segment2>& segs;
  const double rmin;
  const BoundaryWindow& win;
  const Eigen::AlignedBox2d wbox;
  std::vector<Disk> disks;
  DiskIndex index;
  const int K;
  std::vector<Point2> directions;
  std::vector<std::vector<signed char>> region_sides;  // per region, per chain: the side of an open chain touched
  std::vector<char> outside{0};  // per region: it reached the window (outside air)
  std::vector<char> alive{1};    // per region: kept
};

Growth GcRun::grow(const Point2& p0, double r0, int region) {
  Growth g;
  std::deque<int> queue;
  int parent = -1;
  if (static_cast<int>(region_sides.size()) <= region) region_sides.resize(region + 1);
  std::vector<signed char>& side_of_chain = region_sides[region];  // the side this region first touched
  side_of_chain.assign(slice.chains.size(), 0);
  auto escape = [&](const Point2& c, double r) {
    g.leaked = true;
    g.leak_point = c;
    double narrowest = r;
    g.path = {c};
    g.radius = {r};
    for (int k = parent; k >= 0; k = disks[k].parent) {
      g.path.push_back(disks[k].c);
      g.radius.push_back(disks[k].r);
      if (disks[k].r < narrowest) {
        narrowest = disks[k].r;
        g.leak_point = disks[k].c;
      }
    }
    std::reverse(g.path.begin(), g.path.end());
    std::reverse(g.radius.begin(), g.radius.end());
    g.narrowest = narrowest;
    return false;
  };
  auto add = [&](const Point2& c, double r, int seg) {
    if (!free_in_3d(c)) return true;  // inside a seam: no disk, but growth goes on elsewhere
    if (static_cast<int>(disks.size()) >= opt.max_disks)
      throw RunError("GC: more than max_disks = " + std::to_string(opt.max_disks) +
                     " disks in one plane; r_min = " + std::to_string(rmin) + " mm is too small for the window");
    if (const int side = open_side(c, seg); side != 0) {
      signed char& known = side_of_chain[segs[seg].chain];
      if (known == 0) known = static_cast<signed char>(side);
      else if (known != side) {
        g.wrapped_chain = segs[seg].chain;
        return escape(c, r);
      }
    }
    if (detail::window_clearance(win, c) <= r) {
      // Where it leaked: the narrowest disk on the chain of parents from the seed, i.e. the passage it escaped by.
      return escape(c, r);
    }
    disks.push_back({c, r, region, parent});
    index.add(static_cast<int>(disks.size()) - 1, disks.back());
    queue.push_back(static_cast<int>(disks.size()) - 1);
    return true;
  };
  if (!add(p0, r0, grid.nearest(p0).segment)) return g;
  while (!queue.empty()) {
    const Disk d = disks[queue.front()];
    const int id = queue.front();
    queue.pop_front();
    parent = id;
    const Point2* dirs = &directions[(id % 2) * K];  // staggered samples between neighbouring disks
    for (int k = 0; k < K; ++k) {
      Point2 b = d.c + d.r * dirs[k];
      if (const int other = index.covering(b, disks); other >= 0) {
        // Touching a region already found to reach the window: this one reaches it too, through that one.
        if (disks[other].region != region && outside[disks[other].region]) {
          escape(b, d.r);
          return g;
        }
        continue;
      }
      const auto nn = grid.nearest(b);
      double rb = nn.distance;
      int seg = nn.segment;
      if (rb < rmin) {
        // Slide away from the nearest boundary point to free radius r_min_mm: the disk still contains b, so it is
        // connected to its parent, and passages at least 2*r_min_mm wide can be entered.
        if (nn.segment < 0 || rb <= 1e-12) continue;
        const Point2 b2 = nn.point + (b - nn.point) * (rmin * (1.0 + 1e-6) / rb);
        if (index.covered(b2, disks)) continue;
        const auto nn2 = grid.nearest(b2);
        if (nn2.distance < rmin) continue;
        b = b2;
        rb = nn2.distance;
        seg = nn2.segment;
      }
      if (!add(b, rb, seg)) return g;
    }
  }
  return g;
}

void GcRun::grow_enclosed_regions() {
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
      outside.push_back(0);
      if (grow(p, r, region).leaked) {  // outside air: its disks stay to mark it explored
        alive[region] = 0;
        outside[region] = 1;
      }
      // A side cavity that is a seam the plane cuts obliquely (0.5 mm wide in 3D, several mm in the cut) is a
      // sliver of false air: every disk of it is at least twice as wide in the cut as its 3D clearance, and that
      // clearance is under r_min_mm. Dropped. A thin cavity the plane cuts square (an interdental space) is kept:
      // there the cut shows its true width.
      if (alive[region] && probe) {
        bool real = false;
        for (size_t k = disks.size(); k-- > 0 && disks[k].region == region && !real;) {
          const double d3 = probe->closest_point(slice.plane.to_3d(disks[k].c), rmin).distance;
          real = !(d3 < rmin) || disks[k].r <= 2.0 * d3;
        }
        if (!real) alive[region] = 0;
      }
    }
  }
}

void GcRun::drop_outside_regions() {
  // A side cavity opens beside the tract (piriform fossae behind the aryepiglottic folds, sublingual cavity under
  // the tongue tip): an enclosed region farther than enclosed_max_distance_mm from the seed's region is air between
  // the outer faces of articulators, outside the tract, and is dropped.
  std::vector<double> gap(alive.size(), std::numeric_limits<double>::infinity());
  for (const Disk& d : disks) {
    if (d.region == 0 || !alive[d.region]) continue;
    for (const Disk& m : disks)
      if (m.region == 0) gap[d.region] = std::min(gap[d.region], (d.c - m.c).norm() - d.r - m.r);
  }
  for (size_t k = 1; k < alive.size(); ++k)
    if (alive[k] && gap[k] > opt.enclosed_max_distance_mm) alive[k] = 0;
  // An enclosed region on the other side of an open chain the seed's region lies against is inside the tissue that
  // surface bounds (a cropped bone's interior behind the palate), however close: dropped.
  if (opt.open_chain_sides)
    for (size_t k = 1; k < alive.size() && k < region_sides.size(); ++k)
      for (size_t c = 0; alive[k] && c < region_sides[k].size(); ++c)
        if (region_sides[k][c] != 0 && region_sides[0][c] != 0 && region_sides[k][c] != region_sides[0][c])
          alive[k] = 0;
}

std::vector<Ring2> GcRun::trace(int& kept) const {
  kept = 0;
  for (const Disk& d : disks) kept += alive[d.region] ? 1 : 0;
  const double extent = std::max(wbox.sizes().maxCoeff(), 1e-6);
  double h = opt.grid_step_mm;
  if (h <= 0.0) {
    Eigen::AlignedBox2d ub;
    for (const Disk& d : disks)
      if (alive[d.region]) {
        ub.extend(d.c - Point2(d.r, d.r));
        ub.extend(d.c + Point2(d.r, d.r));
      }
    h = std::max(rmin / 4.0, (ub.isEmpty() ? extent : ub.sizes().maxCoeff()) / 512.0);
  }
  // A budget: an explicit grid_step_mm far below r_min_mm / 4 over a wide union asks for a huge grid.
  Eigen::AlignedBox2d ub;
  for (const Disk& d : disks)
    if (alive[d.region]) ub.extend(d.c - Point2(d.r, d.r)), ub.extend(d.c + Point2(d.r, d.r));
  const Point2 size = ub.isEmpty() ? Point2(extent, extent) : Point2(ub.sizes());
  const double cells = (size.x() / h + 1.0) * (size.y() / h + 1.0);
  if (!(cells <= static_cast<double>(opt.max_grid_cells)))
    throw RunError("GC: the contour grid would have " + std::to_string(static_cast<long long>(std::min(cells, 1e18))) +
                   " cells (" + std::to_string(size.x()) + " x " + std::to_string(size.y()) + " mm at grid_step " +
                   std::to_string(h) + " mm), more than max_grid_cells = " + std::to_string(opt.max_grid_cells));
  return trace_union(disks, alive, h);
}

// The section of a region that escaped: where, through how wide a passage, and why in words.
void describe_leak(Section& sec, const GcRun& run, const Growth& main) {
  const double rmin = run.rmin;
  sec.diagnostics.leaked = true;
  sec.diagnostics.leak_point = main.leak_point;
  sec.diagnostics.leak_path = main.path;
  sec.diagnostics.leak_path_radius = main.radius;
  sec.diagnostics.leak_width = 2.0 * main.narrowest;
  if (run.segs.empty())
    sec.diagnostics.message = "GC: the plane cuts no articulator: the seed's disk reaches the window border";
  else if (main.wrapped_chain >= 0)
    sec.diagnostics.message =
        "GC: the region grown from the seed reaches both sides of the open cut of articulator " +
        std::to_string(run.slice.chains[main.wrapped_chain].articulator) +
        " (it went round the end of a surface the data stops on) through a passage wider than 2*r_min = " +
        std::to_string(2 * rmin) + " mm; its narrowest point is near " + detail::point_text(main.leak_point);
  else
    sec.diagnostics.message = "GC: the region grown from the seed reaches the window border through a passage "
                              "wider than 2*r_min = " + std::to_string(2 * rmin) +
                              " mm; its narrowest point is near " + detail::point_text(main.leak_point);
}

Section detect_gc(const PlaneSlice& slice, const Point2& seed, const GcOptions& opt, const EmbreeScene* scene,
                  const EmbreeScene* probe) {
  const auto t0 = std::chrono::steady_clock::now();
  detail::validate_slice(slice, "GC");
  detail::validate_point(seed, "seed", "GC");
  detail::validate_window(opt.window, "GC");
  if (!(opt.r_min_mm > 0.0) || !std::isfinite(opt.r_min_mm))
    throw InputError("GC: r_min_mm must be a positive number, got " + std::to_string(opt.r_min_mm));
  if (opt.samples_per_disk < 6)
    throw InputError("GC: samples_per_disk must be at least 6, got " + std::to_string(opt.samples_per_disk));
  if (!(opt.grid_step_mm >= 0.0) || !(opt.snap_factor >= 0.0) || opt.max_disks < 1 || opt.max_grid_cells < 1)
    throw InputError("GC: grid_step_mm and snap_factor must be >= 0, max_disks and max_grid_cells >= 1");
  if (!(opt.pocket_neck_ratio >= 0.0 && opt.pocket_neck_ratio < 1.0))
    throw InputError("GC: pocket_neck_ratio must be in [0, 1), got " + std::to_string(opt.pocket_neck_ratio));
  const BoundaryWindow& win = opt.window;
  if (!detail::window_contains(win, seed))
    throw InputError("GC: the seed " + detail::point_text(seed) + " lies outside the window (centre " +
                     detail::point_text(win.center) + ", radius " + std::to_string(win.radius_mm) + " mm)");
  if (const int a = detail::articulator_containing(slice, seed); a >= 0)
    throw RunError("GC: the seed " + detail::point_text(seed) + " lies inside articulator " + std::to_string(a) +
                   ", not in the air region; seed the plane from the previous section's centroid or the midline");

  Section sec;
  sec.plane = slice.plane;
  sec.seed = seed;
  sec.diagnostics.method = "GC";
  GcRun run(slice, opt, scene, probe);
  const SegmentGrid& grid = run.grid;
  const std::vector<Segment2>& segs = run.segs;
  const double rmin = run.rmin;
  const auto nn_seed = grid.nearest(seed);
  if (nn_seed.distance < rmin)
    throw RunError("GC: no disk of radius r_min = " + std::to_string(rmin) + " mm fits at the seed " +
                   detail::point_text(seed) + ": its free radius is " + std::to_string(nn_seed.distance) +
                   " mm (nearest: articulator " + std::to_string(segs[nn_seed.segment].articulator) + ")");
  if (!run.free_in_3d(seed))
    throw RunError("GC: no disk of radius r_min = " + std::to_string(rmin) + " mm fits at the seed " +
                   detail::point_text(seed) + " in 3D: an articulator surface is closer than r_min (the seed lies "
                   "in a seam or slit)");
  const Growth main = run.grow(seed, nn_seed.distance, 0);
  if (main.leaked) {
    describe_leak(sec, run, main);
    sec.diagnostics.disks = static_cast<int>(run.disks.size());
    sec.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return sec;
  }
  int pockets = 0;
  if (opt.pocket_neck_ratio > 0) {
    const int dead = static_cast<int>(run.alive.size());
    run.alive.push_back(0);
    run.outside.push_back(0);
    pockets = drop_pockets(run.disks, run.index, run.directions, 0, dead, opt.pocket_neck_ratio);
  }
  if (opt.find_enclosed && !segs.empty()) {
    run.grow_enclosed_regions();
    run.drop_outside_regions();
  }
  int kept = 0;
  const std::vector<Ring2> rings = run.trace(kept);
  sec.diagnostics.disks = kept;
  // Snap every contour vertex onto its nearest boundary point; label edges by the boundary they run along.
  detail::SnappedRings snapped = detail::snap_rings_to_walls(rings, slice, grid, opt.snap_factor * rmin);
  std::vector<std::string> notes;
  if (snapped.unsnapped)
    notes.push_back(std::to_string(snapped.unsnapped) + " contour ring(s) kept unsnapped: snapping them onto the "
                    "boundary made edges cross");
  if (snapped.conflicts || snapped.misnested)
    notes.push_back("the contour is not simple even unsnapped (" + std::to_string(snapped.conflicts) +
                    " edge conflict(s), " + std::to_string(snapped.misnested) + " misnested ring(s))");
  std::vector<Ring2> final_rings = std::move(snapped.rings);
  std::vector<std::vector<int>> labels = std::move(snapped.labels);
  sec.polygons = detail::assemble_polygons(std::move(final_rings), std::move(labels));
  update_measures(sec);
  sec.diagnostics.bridges = detail::bridges_from_labels(sec.polygons);
  const int regions = static_cast<int>(std::count(run.alive.begin(), run.alive.end(), 1));
  if (regions > 1) notes.insert(notes.begin(), std::to_string(regions - 1) + " enclosed side region(s) found");
  if (pockets > 0) notes.insert(notes.begin(), std::to_string(pockets) + " pocket(s) behind a neck left out");
  for (size_t k = 0; k < notes.size(); ++k) sec.diagnostics.message += (k ? "; " : "") + notes[k];
  sec.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sec;
}

}  // namespace

}  // namespace vtrecon
