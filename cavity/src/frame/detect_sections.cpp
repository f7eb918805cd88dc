// reconstruct_frame's per-plane steps: seeding, detection with its retries, and the checks along the tract
// (frame_steps.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <vtrecon/cavity/drop_touching_polygons.hpp>
#include <vtrecon/cavity/tract_polygon.hpp>
#include <vtrecon/deadline.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/geom/point_segment.hpp>
#include <vtrecon/geom/slice_mesh.hpp>

#include "boundary/boundary_common.hpp"
#include "frame/frame_steps.hpp"

namespace vtrecon::detail {
namespace {

// True when p lies inside the material of some articulator: odd parity over that articulator's closed chains.
bool inside_material(const PlaneSlice& slice, const Point2& p) {
  std::vector<std::pair<int, int>> parity;  // (articulator, count)
  for (const SlicePolyline& c : slice.chains) {
    if (!c.closed || c.points.size() < 3) continue;
    if (!contains(c.points, p)) continue;
    auto it = std::find_if(parity.begin(), parity.end(), [&](auto& q) { return q.first == c.articulator; });
    if (it == parity.end())
      parity.push_back({c.articulator, 1});
    else
      ++it->second;
  }
  return std::any_of(parity.begin(), parity.end(), [](auto& q) { return q.second % 2 == 1; });
}

// Distance from p to the nearest cut segment of any articulator.
double clearance(const PlaneSlice& slice, const Point2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const SlicePolyline& c : slice.chains) {
    const size_t n = c.points.size();
    for (size_t i = 0; i + 1 < n + (c.closed ? 1 : 0); ++i) {
      const Point2& a = c.points[i];
      const Point2& b = c.points[(i + 1) % n];
      const Point2 ab = b - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, (a + t * ab - p).norm());
    }
  }
  return best;
}

// The first candidate that is not inside tissue; when all are (a grid line that cuts through the tongue, say), the
// nearest free point around the first candidate, searched on rings of growing radius, so the neighbour's region is
// still what seeds the plane.
std::optional<Point2> find_free_seed(const PlaneSlice& slice, const std::vector<Point2>& candidates,
                                     const ReconstructOptions& o) {
  // A candidate in a thin slit (clearance under seed_min_clearance_mm, e.g. where the tongue nearly touches the
  // palate) would grow the region along the slit: the freest point nearby is taken instead, so the plane is seeded
  // in the body of the lumen the neighbour's centroid points at.
  const double comfortable = std::max(2.0 * o.gc.r_min_mm, o.seed_min_clearance_mm);  // used when > 0
  // GC cannot place its first disk where the cut leaves less than r_min_mm around the seed (a slit between the larynx
  // and the pharynx wall, say): such a candidate is no seed at all, the next one is tried, then the rings.
  const double needed = o.method == BoundaryMethod::gc ? o.gc.r_min_mm : 0.0;
  for (const Point2& c : candidates) {
    if (inside_material(slice, c)) continue;
    const double cl = clearance(slice, c);
    if (!(cl > needed)) continue;
    if (o.seed_min_clearance_mm <= 0 || cl >= comfortable) return c;
    Point2 best = c;
    double best_clear = clearance(slice, c);
    const double step = std::max(0.25, 0.5 * o.gc.r_min_mm);
    for (double y = -o.seed_min_clearance_mm * 2; y <= o.seed_min_clearance_mm * 2; y += step)
      for (double x = -o.seed_min_clearance_mm * 2; x <= o.seed_min_clearance_mm * 2; x += step) {
        const Point2 p = c + Point2(x, y);
        const double cl = clearance(slice, p);
        if (cl > best_clear && !inside_material(slice, p)) {
          best = p;
          best_clear = cl;
        }
      }
    if (best_clear >= 2.0 * o.gc.r_min_mm) return best;
  }
  for (double rad = 0.5; rad <= o.seed_search_radius_mm; rad += 0.5) {
    const int steps = std::max(8, static_cast<int>(std::ceil(2 * M_PI * rad / 0.5)));
    for (int k = 0; k < steps; ++k) {
      const double a = 2 * M_PI * k / steps;
      const Point2 p = candidates.front() + rad * Point2(std::cos(a), std::sin(a));
      if (clearance(slice, p) >= 2.0 * o.gc.r_min_mm && !inside_material(slice, p)) return p;
    }
  }
  return std::nullopt;
}

Section detect(const ReconstructOptions& o, const EmbreeScene& bvh, const PlaneSlice& slice, const Point2& seed,
               const std::vector<SealHint>& hints, double window_radius, bool seal = true, bool impose = false) {
  const BoundaryWindow window{seed, window_radius, false};
  switch (o.method) {
    case BoundaryMethod::gb: {
      GbOptions g = o.gb;
      g.window = window;
      return detect_boundary_gb(slice, seed, g);
    }
    case BoundaryMethod::cf: {
      CfOptions c = o.cf;
      c.window = window;
      return detect_boundary_cf(slice, seed, c);
    }
    case BoundaryMethod::los: {
      LosOptions l = o.los;
      l.max_distance_mm = std::min(l.max_distance_mm, o.window_radius_mm);
      return detect_boundary_los(bvh, slice.plane, seed, l);
    }
    case BoundaryMethod::gc:
    default: {
      GcOptions g = o.gc;
      g.window = window;
      SealOptions so = o.seal;
      so.enabled = so.enabled && seal;
      return detect_boundary_sealed(slice, seed, bvh, g, so, hints, impose);
    }
  }
}

// The section grown from the first candidate seed that encloses a region. The neighbour's centroid comes first (the
// tract continues from it); when its region leaks (a neighbour that ran into a pocket beside the tract hands on a
// centroid outside the lumen), the midline point is tried. The first attempt's diagnostics are kept when all fail.
Section detect_from_seeds(const ReconstructOptions& o, const EmbreeScene& bvh, const PlaneSlice& slice,
                          const std::vector<Point2>& candidates, const std::vector<SealHint>& hints,
                          double window_radius, bool seal, bool impose = false) {
  std::vector<Point2> seeds;
  for (size_t k = 0; k < candidates.size(); ++k) {
    const std::optional<Point2> f =
        k == 0 ? find_free_seed(slice, candidates, o) : find_free_seed(slice, {candidates[k]}, o);
    if (!f) continue;
    if (std::none_of(seeds.begin(), seeds.end(), [&](const Point2& q) { return (q - *f).norm() <= o.gc.r_min_mm; }))
      seeds.push_back(*f);
  }
  if (seeds.empty()) seeds.push_back(candidates.back());
  Section first;
  for (size_t k = 0; k < seeds.size(); ++k) {
    Section s;
    try {
      s = detect(o, bvh, slice, seeds[k], hints, window_radius, seal, impose);
    } catch (const RunError& e) {
      s = Section{};
      s.diagnostics.method = boundary_method_name(o.method);
      s.diagnostics.message = e.what();
    }
    s.seed = seeds[k];
    if (!s.polygons.empty()) return s;
    if (k == 0) first = std::move(s);
  }
  return first;
}

// Distance from p to the closed ring `ring`.
double ring_distance(const std::vector<Point2>& ring, const Point2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < ring.size(); ++i)
    best = std::min(best, point_segment_distance(p, ring[i], ring[(i + 1) % ring.size()]));
  return best;
}

// True when a seal of `s` runs through the inside of the neighbour's main region (projected into s's plane) farther
// than `tolerance` from its border. A wall that continues from the neighbour lies along that region's border; a
// neighbour's seal that, projected onto a turned plane and snapped to its walls, cuts across the tract does not.
bool seal_cuts_section(const Section& s, const Section& neighbour, double tolerance) {
  const SectionPolygon* nm = tract_polygon(neighbour);
  if (!nm) return false;
  std::vector<Point2> ring;
  for (const Point2& q : nm->shape.outer) ring.push_back(s.plane.to_2d(neighbour.plane.to_3d(q)));
  for (const GapBridge& g : s.diagnostics.seals)
    for (int k = 1; k < 10; ++k) {
      const Point2 p = g.a + (0.1 * k) * (g.b - g.a);
      if (contains(ring, p) && ring_distance(ring, p) > tolerance) return true;
    }
  return false;
}

// The neighbour's main outline, projected into `slice`'s plane, added as virtual walls (articulator index `label`)
// where this plane has no wall of its own: pieces of the outline within `near` mm of a real cut are left out, so the
// region still reaches the real walls wherever they exist.
void add_outline_walls(PlaneSlice& slice, const Section& neighbour, double near, int label) {
  const SectionPolygon* nm = tract_polygon(neighbour);
  if (!nm) return;
  const PlaneSlice real = slice;
  std::vector<Point2> ring;
  for (const Point2& q : nm->shape.outer) ring.push_back(slice.plane.to_2d(neighbour.plane.to_3d(q)));
  const size_t n = ring.size();
  std::vector<char> keep(n);
  for (size_t k = 0; k < n; ++k) keep[k] = clearance(real, 0.5 * (ring[k] + ring[(k + 1) % n])) > near ? 1 : 0;
  // Runs of kept edges become open chains; start after a dropped edge so a run is not split at index 0.
  size_t start = 0;
  while (start < n && keep[start]) ++start;
  if (start == n) {
    SlicePolyline c;
    c.points = ring;
    c.closed = true;
    c.articulator = label;
    slice.chains.push_back(std::move(c));
    return;
  }
  SlicePolyline cur;
  for (size_t step = 1; step <= n; ++step) {
    const size_t k = (start + step) % n;
    if (keep[k]) {
      if (cur.points.empty()) cur.points.push_back(ring[k]);
      cur.points.push_back(ring[(k + 1) % n]);
    } else if (!cur.points.empty()) {
      cur.articulator = label;
      slice.chains.push_back(std::move(cur));
      cur = SlicePolyline{};
    }
  }
  if (!cur.points.empty()) {
    cur.articulator = label;
    slice.chains.push_back(std::move(cur));
  }
}

// i such that the sections of planes i and i + 1 cross: a point of one lies on the far side of the other's plane.
std::vector<int> crossing_pairs(const std::vector<Section>& sections) {
  auto crosses = [](const Section& s, const Plane& other, double sign) {
    for (const SectionPolygon& p : s.polygons)
      for (const Point2& q : p.shape.outer)
        if (sign * other.signed_distance(s.plane.to_3d(q)) > 1e-9) return true;
    return false;
  };
  std::vector<int> out;
  for (size_t i = 0; i + 1 < sections.size(); ++i) {
    const Section& a = sections[i];
    const Section& b = sections[i + 1];
    if (crosses(a, b.plane, 1.0) || crosses(b, a.plane, -1.0)) out.push_back(static_cast<int>(i));
  }
  return out;
}

// Planes that cross inside the sections (the tract bends more sharply than its sections are wide, so consecutive
// planes meet inside the cavity) are turned towards their neighbours: around each crossing pair, uncross_window
// planes on either side take the mean normal of the uncross_window planes on either side of them, and are detected
// again by `redetect`. Up to uncross_passes passes; a plane whose new section leaks keeps its old plane and section.
void uncross_planes(FrameResult& r, const ReconstructOptions& o,
                    const std::function<Section(size_t, const GridPlane&)>& redetect) {
  const int n = static_cast<int>(r.sections.size());
  const int w = o.uncross_window;
  for (int pass = 0; pass < o.uncross_passes && w > 0; ++pass) {
    const std::vector<int> crossing = crossing_pairs(r.sections);
    if (crossing.empty()) return;
    std::set<int> redo;
    for (int c : crossing)
      for (int k = std::max(0, c - w + 1); k <= std::min(n - 1, c + w); ++k) redo.insert(k);
    std::vector<Eigen::Vector3d> normals;
    for (int k : redo) {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (int j = std::max(0, k - w); j <= std::min(n - 1, k + w); ++j) m += r.grid.planes[j].plane.normal;
      normals.push_back(m.norm() > 1e-12 ? Eigen::Vector3d(m.normalized()) : r.grid.planes[k].plane.normal);
    }
    size_t q = 0;
    int turned = 0;
    for (int k : redo) {
      GridPlane gp = r.grid.planes[k];
      gp.plane = Plane::from_normal(gp.plane.origin, normals[q++], gp.plane.u);
      Section s = redetect(static_cast<size_t>(k), gp);
      if (s.polygons.empty() && !r.sections[k].polygons.empty()) continue;
      r.grid.planes[k] = gp;
      r.sections[k] = std::move(s);
      ++turned;
    }
    r.warnings.push_back(std::to_string(crossing.size()) +
                         " pairs of consecutive planes crossed inside the sections"
                         " (first: planes " +
                         std::to_string(crossing.front()) + " and " + std::to_string(crossing.front() + 1) + "); " +
                         std::to_string(turned) +
                         " planes turned towards their neighbours' mean normal and detected again (pass " +
                         std::to_string(pass + 1) + ")");
  }
}

// Coherence along the tract: a section that is enclosed but more than wall_continuation_ratio times larger than
// its sealed neighbour's (no more polygons, so no branch opened) has run past the neighbour's virtual wall into
// air beside the tract (the vestibule beyond the teeth, the space behind a missing pharynx wall). It is detected
// again with the neighbour's seals as walls from the start, and that section is kept when its area is closer to
// the neighbour's. Reported in warnings and reexamined_planes.
void continue_virtual_wall(const FrameContext& ctx, const NeighbourState& nb, size_t i, const GridPlane& gp,
                           Section& s) {
  const ReconstructOptions& o = ctx.options;
  FrameResult& r = ctx.result;
  const Section& prev = r.sections[i - 1];
  if (!(o.wall_continuation_ratio > 0) || s.polygons.empty() || prev.polygons.empty() ||
      prev.diagnostics.seals.empty() || s.polygons.size() > prev.polygons.size() ||
      !(s.area > o.wall_continuation_ratio * prev.area))
    return;
  PlaneSlice slice;
  Section again = process_plane(ctx, nb, s.plane, slice, o.window_radius_mm, true, true);
  if (again.polygons.empty() || seal_cuts_section(again, prev, o.seal.hint_snap_mm)) return;
  const double before = std::abs(std::log(s.area / prev.area)), after = std::abs(std::log(again.area / prev.area));
  if (!(after < before)) return;
  r.warnings.push_back("plane " + std::to_string(i) + " (s = " + std::to_string(gp.s) + " mm): area " +
                       std::to_string(s.area) + " mm^2 is more than " + std::to_string(o.wall_continuation_ratio) +
                       " times the previous plane's (" + std::to_string(prev.area) +
                       "); its seals imposed as walls: area " + std::to_string(again.area) + " mm^2");
  again.s = s.s;
  again.index = s.index;
  s = std::move(again);
  r.slices[i] = std::move(slice);
  r.reexamined_planes.push_back(static_cast<int>(i));
}

// A sealed plane closed by the previous section's outline instead, where it has no wall (outline_seals): kept when
// its area is closer to the previous section's, with no more polygons.
void outline_instead_of_seals(const FrameContext& ctx, const NeighbourState& nb, size_t i, Section& s) {
  const ReconstructOptions& o = ctx.options;
  FrameResult& r = ctx.result;
  const Section& prev = r.sections[i - 1];
  if (!o.outline_seals || s.polygons.empty() || s.diagnostics.seals.empty() || prev.polygons.empty()) return;
  PlaneSlice slice;
  Section again = process_plane(ctx, nb, s.plane, slice, o.window_radius_mm, true, false, &prev);
  if (again.polygons.empty() || again.polygons.size() > s.polygons.size()) return;
  const double before = std::abs(std::log(s.area / prev.area)), after = std::abs(std::log(again.area / prev.area));
  if (!(after < before)) return;
  again.s = s.s;
  s = std::move(again);
  r.slices[i] = std::move(slice);
  r.outline_sealed_planes.push_back(static_cast<int>(i));
}

// The shifted retries of a plane that leaked unsealed (a plane inside a slit): the first shift along its normal
// that encloses a region replaces the section. Fills r.slices[i] then; returns whether it did.
bool retry_shifted(const FrameContext& ctx, const NeighbourState& nb, size_t i, const GridPlane& gp, Section& s) {
  const ReconstructOptions& o = ctx.options;
  FrameResult& r = ctx.result;
  bool shifted = false;
  for (size_t k = 0; s.polygons.empty() && k < o.leak_retry_shifts.size(); ++k) {
    const double shift = o.leak_retry_shifts[k] * o.spacing_mm;
    Plane moved = gp.plane;
    moved.origin += shift * moved.normal;
    PlaneSlice moved_slice;
    Section retry = process_plane(ctx, nb, moved, moved_slice, o.window_radius_mm, false);
    if (!retry.polygons.empty()) {
      r.warnings.push_back("plane " + std::to_string(i) + " (s = " + std::to_string(gp.s) + " mm) leaked: " +
                           s.diagnostics.message + "; moved by " + std::to_string(shift) + " mm along its normal");
      retry.s = gp.s + shift;
      s = std::move(retry);
      r.slices[i] = std::move(moved_slice);
      shifted = true;
    }
  }
  return shifted;
}

// One plane: unsealed first, then the shifted retries (a plane inside a slit), and only then sealing on the plane
// itself: where walls exist a small shift closes the region without inventing any wall. Fills r.slices[i].
Section detect_plane(const FrameContext& ctx, const NeighbourState& nb, size_t i, const GridPlane& gp, bool& shifted) {
  const ReconstructOptions& o = ctx.options;
  FrameResult& r = ctx.result;
  o.deadline.check("boundary detection of plane " + std::to_string(i) + " of " + std::to_string(r.grid.planes.size()) +
                   " (s = " + std::to_string(gp.s) + " mm)");
  const bool retries = !o.leak_retry_shifts.empty();
  Section s = process_plane(ctx, nb, gp.plane, r.slices[i], o.window_radius_mm, !retries);
  s.s = gp.s;
  shifted = retry_shifted(ctx, nb, i, gp, s);
  if (s.polygons.empty() && retries && o.seal.enabled) {
    Section sealed = process_plane(ctx, nb, gp.plane, r.slices[i], o.window_radius_mm, true);
    sealed.s = gp.s;
    s = std::move(sealed);
  }
  // Last resort: a plane that sees no wall on part of the tract (inside a wide gap between structures, where
  // no seal has two wall ends to join) is closed by the previous section's outline where this plane has no wall.
  if (s.polygons.empty() && o.outline_fill && i > 0 && !r.sections[i - 1].polygons.empty()) {
    Section filled = process_plane(ctx, nb, gp.plane, r.slices[i], o.window_radius_mm, true, false, &r.sections[i - 1]);
    if (!filled.polygons.empty()) {
      r.warnings.push_back("plane " + std::to_string(i) + " (s = " + std::to_string(gp.s) +
                           " mm) leaked: " + s.diagnostics.message +
                           "; closed by the previous section's outline where it has no "
                           "wall (bridge)");
      filled.s = gp.s;
      s = std::move(filled);
      r.outline_filled_planes.push_back(static_cast<int>(i));
    }
  }
  if (i > 0) outline_instead_of_seals(ctx, nb, i, s);
  s.index = static_cast<int>(i);
  if (i > 0) continue_virtual_wall(ctx, nb, i, gp, s);
  return s;
}

// The re-examination of one section far larger than both neighbours, in a window shrunk to what the neighbours
// span around its seed (the warning says what was found).
void reexamine_plane(const FrameContext& ctx, size_t i) {
  const ReconstructOptions& o = ctx.options;
  FrameResult& r = ctx.result;
  o.deadline.check("area-jump re-examination of plane " + std::to_string(i));
  Section& b = r.sections[i];
  const Section& a = r.sections[i - 1];
  const Section& c = r.sections[i + 1];
  double extent = 0;
  for (const Section* nb : {&a, &c})
    for (const SectionPolygon& p : nb->polygons)
      for (const Point2& q : p.shape.outer)
        extent = std::max(extent, (b.plane.to_2d(nb->plane.to_3d(q)) - b.seed).norm());
  const double radius = std::min(o.window_radius_mm, o.area_jump_window_factor * extent);
  PlaneSlice slice;
  Section again = process_plane(ctx, neighbour_state(a), b.plane, slice, radius);
  std::string what = "plane " + std::to_string(i) + " (s = " + std::to_string(b.s) + " mm): area " +
                     std::to_string(b.area) + " mm^2 is more than " + std::to_string(o.area_jump_ratio) +
                     " times its neighbours' (" + std::to_string(a.area) + ", " + std::to_string(c.area) +
                     "); re-examined in a window of " + std::to_string(radius) + " mm: ";
  if (!again.polygons.empty() && again.area < b.area) {
    what += "area " + std::to_string(again.area) + " mm^2 with " + std::to_string(again.diagnostics.seals.size()) +
            " seal(s), kept";
    again.s = b.s;
    again.index = b.index;
    b = std::move(again);
    r.slices[i] = std::move(slice);
    r.reexamined_planes.push_back(static_cast<int>(i));
  } else {
    what += again.polygons.empty() ? "it leaks there (" + again.diagnostics.message + "), the first section kept"
                                   : "no smaller region, the first section kept";
  }
  r.warnings.push_back(what);
}

}  // namespace

NeighbourState neighbour_state(const Section& s, const NeighbourState& fallback) {
  NeighbourState nb;
  nb.centroid = fallback.centroid;
  if (const SectionPolygon* mp = s.polygons.empty() ? nullptr : tract_polygon(s))
    nb.centroid = s.plane.to_3d(mp->centroid);
  for (const GapBridge& g : s.diagnostics.seals) nb.seals.push_back({s.plane.to_3d(g.a), s.plane.to_3d(g.b)});
  return nb;
}

Section process_plane(const FrameContext& ctx, const NeighbourState& nb, const Plane& plane, PlaneSlice& slice,
                      double window_radius, bool seal, bool impose, const Section* outline_from) {
  const ReconstructOptions& o = ctx.options;
  FrameResult& r = ctx.result;
  // Every detection (retries, re-examinations, planes inserted by refinement) checks the frame's time limit.
  o.deadline.check("boundary detection (a plane retried or inserted)");
  auto t = FrameClock::now();
  slice = slice_scene(ctx.bvh, plane).slice;
  r.times.slicing += seconds_since(t);
  const size_t real_chains = slice.chains.size();
  if (outline_from) add_outline_walls(slice, *outline_from, o.seal.hint_snap_mm, ctx.bvh.num_geometries());
  std::vector<Point2> candidates;
  if (nb.centroid) candidates.push_back(plane.to_2d(*nb.centroid));
  candidates.push_back(Point2::Zero());
  t = FrameClock::now();
  Section s = detect_from_seeds(o, ctx.bvh, slice, candidates, nb.seals, window_radius, seal, impose);
  r.times.boundary += seconds_since(t);
  s.plane = plane;
  if (outline_from) {
    slice.chains.resize(real_chains);  // the virtual walls are not part of the cut
    relabel_as_bridge(s.polygons, ctx.bvh.num_geometries());
  }
  for (const DroppedPolygon& d : drop_touching_polygons(s, o.min_polygon_gap_mm)) {
    const Eigen::Vector3d c = plane.to_3d(d.centroid);
    r.warnings.push_back("side polygon of " + std::to_string(d.area) + " mm^2 at (" + std::to_string(c.x()) + ", " +
                         std::to_string(c.y()) + ", " + std::to_string(c.z()) + ") dropped: it lies " +
                         std::to_string(d.distance) + " mm from another polygon of its plane (< min_polygon_gap_mm)");
  }
  return s;
}

void detect_grid_planes(const FrameContext& ctx, const std::function<void(double)>& progress) {
  FrameResult& r = ctx.result;
  const size_t n = r.grid.planes.size();
  r.slices.resize(n);
  r.sections.resize(n);
  std::vector<char> shifted(n, 0);
  NeighbourState nb;
  for (size_t i = 0; i < n; ++i) {
    bool moved = false;
    r.sections[i] = detect_plane(ctx, nb, i, r.grid.planes[i], moved);
    shifted[i] = moved ? 1 : 0;
    nb = neighbour_state(r.sections[i], nb);
    if (progress) progress(0.9 * double(i + 1) / double(n));
  }
  uncross_planes(r, ctx.options, [&](size_t i, const GridPlane& gp) {
    const NeighbourState from = i > 0 ? neighbour_state(r.sections[i - 1]) : NeighbourState{};
    bool moved = false;
    Section s = detect_plane(ctx, from, i, gp, moved);
    shifted[i] = moved ? 1 : 0;
    return s;
  });
  for (size_t i = 0; i < n; ++i) {
    if (shifted[i]) r.shifted_planes.push_back(static_cast<int>(i));
    if (r.sections[i].polygons.empty()) r.leaked_planes.push_back(static_cast<int>(i));
  }
}

// A section far larger than both neighbours with the same number of polygons (no branch opening or closing to
// explain it) has run into air beside the tract that does not reach the window (a vestibule behind the teeth,
// the space between articulators' outer faces). It is detected again with the window shrunk to what the
// neighbours span around its seed, so that air now reaches the window and is sealed off at its passage; the new
// section is kept when it is enclosed and smaller, and the plane is named in a warning either way.
void reexamine_area_jumps(const FrameContext& ctx) {
  const ReconstructOptions& o = ctx.options;
  FrameResult& r = ctx.result;
  if (!(o.area_jump_ratio > 0)) return;
  for (size_t i = 1; i + 1 < r.sections.size(); ++i) {
    const Section& b = r.sections[i];
    const Section& a = r.sections[i - 1];
    const Section& c = r.sections[i + 1];
    if (b.polygons.empty() || a.polygons.empty() || c.polygons.empty()) continue;
    if (!(b.area > o.area_jump_ratio * std::max(a.area, c.area))) continue;
    if (b.polygons.size() != a.polygons.size() && b.polygons.size() != c.polygons.size()) continue;
    reexamine_plane(ctx, i);
  }
}

// Planes must not cross inside the cavity: every section lies behind the next plane and in front of the previous
// one. Checked on the detected sections themselves (check_grid only knows a radius around the midline).
void check_plane_crossings(const FrameContext& ctx) {
  FrameResult& r = ctx.result;
  double extent = 0;
  for (const Section& s : r.sections)
    for (const SectionPolygon& p : s.polygons)
      for (const Point2& q : p.shape.outer) extent = std::max(extent, q.norm());
  r.grid_check = check_grid(r.grid, std::max(extent, 1e-3));
  r.crossing_sections = crossing_pairs(r.sections);
  if (!r.crossing_sections.empty())
    r.warnings.push_back(std::to_string(r.crossing_sections.size()) +
                         " pairs of consecutive planes cross inside the detected sections (first: planes " +
                         std::to_string(r.crossing_sections.front()) + " and " +
                         std::to_string(r.crossing_sections.front() + 1) + "); the surface may self-intersect there");
}

// The centroid of the main polygon of the sealed GC section in `plane` seeded at `seed` (for the midline estimate:
// side regions are not grown, they do not move the centre of the tract).
std::optional<Eigen::Vector2d> sealed_section_centre(const ReconstructOptions& o, const EmbreeScene& bvh,
                                                     const Plane& plane, const Point2& seed0) {
  o.deadline.check("the midline estimate (a section on the current line)");
  const PlaneSlice slice = slice_scene(bvh, plane).slice;
  const std::optional<Point2> seed = find_free_seed(slice, {seed0}, o);
  if (!seed) return std::nullopt;
  ReconstructOptions c = o;
  c.gc.find_enclosed = false;
  // 3D clearances here even when the sections themselves are detected without them: the estimate must not slide
  // into a seam a plane cuts obliquely (on Badin without it the line cuts through the tongue: 140 mm instead of 176).
  c.gc.clearance_3d = true;
  try {
    const Section s = detect(c, bvh, slice, *seed, {}, o.window_radius_mm);
    if (const SectionPolygon* mp = tract_polygon(s)) return mp->centroid;
  } catch (const Error&) {
  }
  return std::nullopt;
}

}  // namespace vtrecon::detail
