#include <vtrecon/cavity/detect_boundary_sealed.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <vtrecon/error.hpp>

#include "boundary/boundary_common.hpp"
#include "boundary/boundary_gb_core.hpp"

namespace vtrecon {
namespace {

using detail::Segment2;
using detail::SegmentGrid;

struct Chord {
  Point2 a, b;
  int articulator_a = -1, articulator_b = -1;
  const char* source = "";
};

// Parameter along the route (segment index + fraction) where it first crosses chord [a, b], or nullopt.
std::optional<double> first_crossing(const std::vector<Point2>& route, const Point2& a, const Point2& b) {
  auto cross = [](const Point2& u, const Point2& v) { return u.x() * v.y() - u.y() * v.x(); };
  const Point2 e = b - a;
  for (size_t i = 0; i + 1 < route.size(); ++i) {
    const Point2 p = route[i], d = route[i + 1] - route[i];
    const double den = cross(d, e);
    if (std::abs(den) < 1e-15) continue;
    const Point2 w = a - p;
    const double t = cross(w, e) / den, u = cross(w, d) / den;
    if (t >= 0 && t <= 1 && u >= 0 && u <= 1) return double(i) + t;
  }
  return std::nullopt;
}

// Nearest wall point to p on the side opposite to direction `away` (half-plane (x - p).away <= 0), within `range`.
SegmentGrid::Nearest nearest_opposite(const SegmentGrid& grid, const Point2& p, const Point2& away, double range) {
  SegmentGrid::Nearest best;
  const Eigen::AlignedBox2d box(p - Point2(range, range), p + Point2(range, range));
  grid.for_each_in_box(box, [&](int s) {
    const Segment2& sg = grid.segments()[s];
    // Clip the segment to the half-plane, then take the closest point of the clipped part.
    const double fa = (sg.a - p).dot(away), fb = (sg.b - p).dot(away);
    if (fa > 0 && fb > 0) return;
    Point2 a = sg.a, b = sg.b;
    if (fa > 0) a = sg.a + (fa / (fa - fb)) * (sg.b - sg.a);
    if (fb > 0) b = sg.a + (fa / (fa - fb)) * (sg.b - sg.a);
    const Point2 q = detail::closest_on_segment(a, b, p);
    const double d = (q - p).norm();
    if (d < best.distance && d <= range) best = {d, s, q};
  });
  return best;
}

// The chords the seed sees across gaps: runs of bridged rays of a line-of-sight fan from the seed.
std::vector<Chord> view_chords(const EmbreeScene& scene, const PlaneSlice& slice, const Point2& seed,
                               const BoundaryWindow& window, const SealOptions& o) {
  LosOptions lo = o.view;
  lo.max_distance_mm = window.radius_mm;
  lo.max_bridge_angle_deg = 359.0;
  std::vector<Chord> out;
  try {
    const Section los = detect_boundary_los(scene, slice.plane, seed, lo);
    for (const GapBridge& g : los.diagnostics.bridges)
      out.push_back({g.a, g.b, g.articulator_a, g.articulator_b, "view"});
  } catch (const RunError&) {
    // The seed sees no boundary from here (inside tissue by LoS's test): no view chords, bottlenecks only.
  }
  return out;
}

// A neighbouring plane's seals in this plane, their ends put back on the nearest wall.
std::vector<Chord> hint_chords(const SegmentGrid& walls, const Plane& plane, const std::vector<SealHint>& hints,
                               double snap) {
  std::vector<Chord> out;
  for (const SealHint& h : hints) {
    const auto na = walls.nearest(plane.to_2d(h.a), snap);
    const auto nb = walls.nearest(plane.to_2d(h.b), snap);
    if (na.segment < 0 || nb.segment < 0) continue;
    if ((na.point - nb.point).norm() < 1e-6) continue;
    out.push_back({na.point, nb.point, walls.segments()[na.segment].articulator,
                   walls.segments()[nb.segment].articulator, "neighbour"});
  }
  return out;
}

// The closing chord of a route disk centred at `centre`: from its nearest wall point to the nearest one opposite.
std::optional<Chord> disk_chord(const SegmentGrid& walls, const Point2& centre, double max_bridge) {
  const auto n1 = walls.nearest(centre, max_bridge);
  if (n1.segment < 0 || n1.distance <= 1e-12) return std::nullopt;
  const Point2 away = (n1.point - centre) / n1.distance;
  const auto n2 = nearest_opposite(walls, centre, away, max_bridge);
  if (n2.segment < 0) return std::nullopt;
  return Chord{n1.point, n2.point, walls.segments()[n1.segment].articulator, walls.segments()[n2.segment].articulator,
               "neck"};
}

// The route's bottleneck: each disk between the seed's and the escaping one gives the passage's width there, the
// length of its closing chord (a disk's own radius is no measure: disks sit anywhere across a slit, so their radii
// vary by a third along a slit of constant width). Of the chords acceptable to `usable` (they must not cut the
// seed's own disk), the first one walking out from the seed that is within SealOptions::neck_tolerance of the
// narrowest: where the passage first narrows to its width. Where the tract is narrower than the gap it escapes by
// (a constricted pharynx beside a wide slit), the narrowest chord is the tract itself, next to the seed, and is not
// acceptable; the narrowest farther out is then the gap's mouth.
std::optional<Chord> bottleneck_chord(const SegmentGrid& walls, const Section& leaked, double max_bridge,
                                      double tolerance, const std::function<bool(const Chord&)>& usable) {
  const auto& path = leaked.diagnostics.leak_path;
  // The escaping disk itself touches the window, not a wall, and the seed's own disk cannot be sealed off from the
  // seed: look at the disks between them.
  if (path.size() < 3) return std::nullopt;
  std::vector<Chord> chords;
  double narrowest = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i + 1 < path.size(); ++i)
    if (const auto c = disk_chord(walls, path[i], max_bridge); c && usable(*c)) {
      chords.push_back(*c);
      narrowest = std::min(narrowest, (c->b - c->a).norm());
    }
  for (const Chord& c : chords)
    if ((c.b - c.a).norm() <= (1.0 + tolerance) * narrowest) return c;
  return std::nullopt;
}

void validate_seal_options(const SealOptions& o) {
  if (!(o.max_bridge_mm > 0) || !std::isfinite(o.max_bridge_mm) || o.max_seals < 0 || !(o.hint_snap_mm >= 0) ||
      !(o.neck_tolerance >= 0) || !(o.neck_preference >= 1))
    throw InputError(
        "seal: max_bridge_mm must be a positive number, max_seals >= 0, hint_snap_mm >= 0, "
        "neck_tolerance >= 0 and neck_preference >= 1");
}

// The seals placed so far, and the slice they are added to as virtual walls. Virtual walls carry an articulator
// index past every real one (label); their edges become kBridgeEdge at the end.
class SealedSlice {
 public:
  SealedSlice(const PlaneSlice& slice, const EmbreeScene& scene, const Point2& seed, double seed_keep,
              const SealCurveOptions& curve)
      : work_(slice), slice_(slice), seed_(seed), seed_keep_(seed_keep), curve_(curve) {
    label_ = scene.num_geometries();
    for (const SlicePolyline& c : slice.chains) label_ = std::max(label_, c.articulator + 1);
  }

  // A chord passing closer than seed_keep (2 * r_min_mm) to the seed would cut the seed's own disk: never a seal.
  bool near_seed(const Chord& c) const {
    return (detail::closest_on_segment(c.a, c.b, seed_) - seed_).norm() < seed_keep_;
  }
  // Adds chord c as a seal, its wall curved to the walls it joins.
  void add(const Chord& c) {
    SealCurve curve = curve_seal(slice_, c.a, c.b, seed_, seed_keep_, curve_);
    seals_.push_back(c);
    sagitta_.push_back(curve.sagitta);
    SlicePolyline wall;
    wall.points = std::move(curve.points);
    wall.closed = false;
    wall.articulator = label_;
    work_.chains.push_back(std::move(wall));
  }
  // Whether chord c was placed already (same ends).
  bool placed(const Chord& c) const {
    return std::any_of(seals_.begin(), seals_.end(),
                       [&](const Chord& s) { return (s.a - c.a).norm() < 1e-9 && (s.b - c.b).norm() < 1e-9; });
  }

  const PlaneSlice& work() const { return work_; }
  const std::vector<Chord>& seals() const { return seals_; }
  const std::vector<double>& sagitta() const { return sagitta_; }
  int label() const { return label_; }

 private:
  PlaneSlice work_;
  const PlaneSlice& slice_;
  const Point2 seed_;
  const double seed_keep_;
  const SealCurveOptions& curve_;
  int label_ = 0;
  std::vector<Chord> seals_;
  std::vector<double> sagitta_;
};

// The first candidate chord (neighbours' first, then view chords) the escape route crosses, walking out from the
// seed.
std::optional<Chord> first_crossed_chord(const std::vector<Point2>& route, const std::vector<Chord>& neighbour,
                                         const std::vector<Chord>& view, const SealedSlice& sealed,
                                         const SealOptions& o) {
  std::optional<Chord> pick;
  double first = std::numeric_limits<double>::infinity();
  for (const std::vector<Chord>* set : {&neighbour, &view})
    for (const Chord& c : *set) {
      if ((c.b - c.a).norm() > o.max_bridge_mm || sealed.near_seed(c)) continue;
      const auto t = first_crossing(route, c.a, c.b);
      if (t && *t < first) {
        first = *t;
        pick = c;
      }
    }
  return pick;
}

double chord_width(const Chord& c) { return (c.b - c.a).norm(); }

// The next seal for the leaking section sec: the first candidate chord the escape route crosses, or the route's
// bottleneck where it is narrower enough (by neck_preference) than a view chord and no farther from the seed, or
// the bottleneck alone when no candidate is crossed. None, with the reason in `why` (and a too-wide bottleneck's
// width and place in sec), when nothing narrower than max_bridge_mm closes the route.
std::optional<Chord> next_seal(Section& sec, const SealedSlice& sealed, const std::vector<Chord>& neighbour,
                               const std::vector<Chord>& view, const Point2& seed, const SealOptions& o,
                               std::string& why) {
  std::optional<Chord> pick = first_crossed_chord(sec.diagnostics.leak_path, neighbour, view, sealed, o);
  const SegmentGrid walls(detail::slice_segments(sealed.work()));
  const auto neck = bottleneck_chord(walls, sec, o.max_bridge_mm, o.neck_tolerance,
                                     [&](const Chord& c) { return !sealed.near_seed(c); });
  // A neighbour's seal is the virtual wall carried along the tract and stays. The neck replaces a view chord only
  // where it lies no farther from the seed (by their midpoints): a seal is never moved out beyond the opening the
  // seed sees, to a narrower place in the air beyond it (between the tongue's side and the teeth, into the
  // vestibule), which would take that air into the tract.
  auto reach = [&](const Chord& c) { return (0.5 * (c.a + c.b) - seed).norm(); };
  if (pick && neck && std::string(pick->source) == "view" &&
      o.neck_preference * chord_width(*neck) <= chord_width(*pick) && chord_width(*neck) <= o.max_bridge_mm &&
      reach(*neck) <= reach(*pick))
    pick = neck;
  if (!pick) {
    pick = neck;
    if (pick && (pick->b - pick->a).norm() > o.max_bridge_mm) {
      why = "the narrowest passage of the escape route is " + std::to_string((pick->b - pick->a).norm()) +
            " mm wide at " + detail::point_text(0.5 * (pick->a + pick->b)) +
            ", more than max_bridge_mm = " + std::to_string(o.max_bridge_mm);
      sec.diagnostics.leak_width = (pick->b - pick->a).norm();
      sec.diagnostics.leak_point = 0.5 * (pick->a + pick->b);
      pick.reset();
    }
  }
  if (!pick && why.empty())
    why = "no passage narrower than max_bridge_mm = " + std::to_string(o.max_bridge_mm) + " mm closes the escape route";
  return pick;
}

// Seals the leaking section sec one passage at a time, re-running GC after each, until it no longer leaks, the seal
// budget is spent or no seal closes the route. Returns why it stopped while still leaking (empty: the budget).
std::string seal_leaks(Section& sec, SealedSlice& sealed, const std::vector<Chord>& neighbour, const PlaneSlice& slice,
                       const Point2& seed, const EmbreeScene& scene, const GcOptions& gc, const SealOptions& o) {
  std::string why;
  std::vector<Chord> view;
  bool view_done = false;
  for (int it = 0; it < o.max_seals && sec.diagnostics.leaked; ++it) {
    if (!view_done) {
      view = view_chords(scene, slice, seed, gc.window, o);
      view_done = true;
    }
    const std::optional<Chord> pick = next_seal(sec, sealed, neighbour, view, seed, o, why);
    if (!pick) break;
    // The same chord again means the route slipped past its ends: it cannot close this leak.
    if (sealed.placed(*pick)) {
      why = "the region escapes past the ends of the seal at " + detail::point_text(0.5 * (pick->a + pick->b));
      break;
    }
    sealed.add(*pick);
    sec = detect_boundary_gc(sealed.work(), seed, gc, scene);
  }
  return why;
}

// The seals' edges as bridges, the seals listed in the diagnostics, and the message saying what sealing did.
void report_seals(Section& sec, const SealedSlice& sealed, const std::string& why) {
  const int seal_label = sealed.label();
  const std::vector<Chord>& seals = sealed.seals();
  detail::relabel_as_bridge(sec.polygons, seal_label);
  sec.diagnostics.bridges = detail::bridges_from_labels(sec.polygons);
  for (size_t k = 0; k < seals.size(); ++k) {
    const Chord& c = seals[k];
    GapBridge g;
    g.sagitta = sealed.sagitta()[k];
    g.a = c.a;
    g.b = c.b;
    g.articulator_a = c.articulator_a == seal_label ? -1 : c.articulator_a;
    g.articulator_b = c.articulator_b == seal_label ? -1 : c.articulator_b;
    g.width = (c.b - c.a).norm();
    g.kind = c.source;
    sec.diagnostics.seals.push_back(g);
  }
  if (sec.diagnostics.leaked) {
    sec.polygons.clear();
    sec.area = 0;
    sec.diagnostics.message = "GC with leak sealing: " + std::to_string(seals.size()) + " seal(s) placed, still " +
                              "leaking: " + (why.empty() ? "seal budget max_seals exhausted" : why) + " (" +
                              sec.diagnostics.message + ")";
  } else if (!seals.empty()) {
    sec.diagnostics.message += std::string(sec.diagnostics.message.empty() ? "" : "; ") + std::to_string(seals.size()) +
                               " seal(s) close passages wider than 2*r_min";
  }
}

}  // namespace

Section detect_boundary_sealed(const PlaneSlice& slice, const Point2& seed, const EmbreeScene& scene,
                               const GcOptions& gc, const SealOptions& o, const std::vector<SealHint>& hints,
                               bool impose_hints) {
  const auto t0 = std::chrono::steady_clock::now();
  validate_seal_options(o);
  std::optional<Section> unsealed;
  if (!impose_hints || !o.enabled || hints.empty()) {
    unsealed = detect_boundary_gc(slice, seed, gc, scene);
    if (!o.enabled || !unsealed->diagnostics.leaked) return *unsealed;
  }

  SealedSlice sealed(slice, scene, seed, 2.0 * gc.r_min_mm, o.curve);
  const SegmentGrid real_walls(detail::slice_segments(slice));
  const std::vector<Chord> neighbour = hint_chords(real_walls, slice.plane, hints, o.hint_snap_mm);
  if (impose_hints)
    for (const Chord& c : neighbour)
      if ((c.b - c.a).norm() <= o.max_bridge_mm && !sealed.near_seed(c)) sealed.add(c);
  Section sec =
      unsealed && sealed.seals().empty() ? std::move(*unsealed) : detect_boundary_gc(sealed.work(), seed, gc, scene);
  const std::string why = seal_leaks(sec, sealed, neighbour, slice, seed, scene, gc, o);
  report_seals(sec, sealed, why);
  sec.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sec;
}

}  // namespace vtrecon
