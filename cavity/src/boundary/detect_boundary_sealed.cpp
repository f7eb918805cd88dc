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
  lo.max_distance = window.radius;
  lo.max_bridge_angle_deg = 359.0;
  std::vector<Chord> out;
  try {
    const Section los = detect_boundary_los(scene, slice.plane, seed, lo);
    for (const GapBridge& g : los.diagnostics.bridges) out.push_back({g.a, g.b, g.articulator_a, g.articulator_b, "view"});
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

}  // namespace

Section detect_boundary_sealed(const PlaneSlice& slice, const Point2& seed, const EmbreeScene& scene,
                               const GcOptions& gc, const SealOptions& o, const std::vector<SealHint>& hints,
                               bool impose_hints) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(o.max_bridge > 0) || !std::isfinite(o.max_bridge) || o.max_seals < 0 || !(o.hint_snap >= 0) ||
      !(o.neck_tolerance >= 0) || !(o.neck_preference >= 1))
    throw InputError("seal: max_bridge_mm must be a positive number, max_seals >= 0, hint_snap_mm >= 0, "
                     "neck_tolerance >= 0 and neck_preference >= 1");
  std::optional<Section> unsealed;
  if (!impose_hints || !o.enabled || hints.empty()) {
    unsealed = detect_boundary_gc(slice, seed, gc, scene);
    if (!o.enabled || !unsealed->diagnostics.leaked) return *unsealed;
  }

  // Virtual walls carry an articulator index past every real one; their edges become kBridgeEdge at the end.
  int seal_label = scene.num_geometries();
  for (const SlicePolyline& c : slice.chains) seal_label = std::max(seal_label, c.articulator + 1);
  PlaneSlice work = slice;
  std::vector<Chord> seals;
  std::vector<double> sagitta;
  std::vector<Chord> view;
  bool view_done = false;
  const SegmentGrid real_walls(detail::slice_segments(slice));
  const std::vector<Chord> neighbour = hint_chords(real_walls, slice.plane, hints, o.hint_snap);
  // A chord passing closer than 2 * r_min to the seed would cut the seed's own disk: never a seal.
  const double seed_keep = 2.0 * gc.r_min;
  auto near_seed = [&](const Chord& c) {
    return (detail::closest_on_segment(c.a, c.b, seed) - seed).norm() < seed_keep;
  };
  auto add_seal = [&](const Chord& c) {
    SealCurve curve = curve_seal(slice, c.a, c.b, seed, seed_keep, o.curve);
    seals.push_back(c);
    sagitta.push_back(curve.sagitta);
    SlicePolyline wall;
    wall.points = std::move(curve.points);
    wall.closed = false;
    wall.articulator = seal_label;
    work.chains.push_back(std::move(wall));
  };
  if (impose_hints)
    for (const Chord& c : neighbour)
      if ((c.b - c.a).norm() <= o.max_bridge && !near_seed(c)) add_seal(c);
  Section sec = unsealed && seals.empty() ? std::move(*unsealed) : detect_boundary_gc(work, seed, gc, scene);
  std::string why;
  for (int it = 0; it < o.max_seals && sec.diagnostics.leaked; ++it) {
    if (!view_done) {
      view = view_chords(scene, slice, seed, gc.window, o);
      view_done = true;
    }
    const std::vector<Point2>& route = sec.diagnostics.leak_path;
    // The first candidate chord the escape route crosses, walking out from the seed.
    std::optional<Chord> pick;
    double first = std::numeric_limits<double>::infinity();
    for (const std::vector<Chord>* set : {&neighbour, static_cast<const std::vector<Chord>*>(&view)})
      for (const Chord& c : *set) {
        if ((c.b - c.a).norm() > o.max_bridge || near_seed(c)) continue;
        const auto t = first_crossing(route, c.a, c.b);
        if (t && *t < first) {
          first = *t;
          pick = c;
        }
      }
    const SegmentGrid walls(detail::slice_segments(work));
    const auto neck =
        bottleneck_chord(walls, sec, o.max_bridge, o.neck_tolerance, [&](const Chord& c) { return !near_seed(c); });
    // A neighbour's seal is the virtual wall carried along the tract and stays. The neck replaces a view chord only
    // where it lies no farther from the seed (by their midpoints): a seal is never moved out beyond the opening the
    // seed sees, to a narrower place in the air beyond it (between the tongue's side and the teeth, into the
    // vestibule), which would take that air into the tract.
    auto reach = [&](const Chord& c) { return (0.5 * (c.a + c.b) - seed).norm(); };
    auto width = [](const Chord& c) { return (c.b - c.a).norm(); };
    if (pick && neck && std::string(pick->source) == "view" && o.neck_preference * width(*neck) <= width(*pick) &&
        width(*neck) <= o.max_bridge && reach(*neck) <= reach(*pick))
      pick = neck;
    if (!pick) {
      pick = neck;
      if (pick && (pick->b - pick->a).norm() > o.max_bridge) {
        why = "the narrowest passage of the escape route is " + std::to_string((pick->b - pick->a).norm()) +
              " mm wide at " + detail::point_text(0.5 * (pick->a + pick->b)) + ", more than max_bridge_mm = " +
              std::to_string(o.max_bridge);
        sec.diagnostics.leak_width = (pick->b - pick->a).norm();
        sec.diagnostics.leak_point = 0.5 * (pick->a + pick->b);
        pick.reset();
      }
    }
    if (!pick) {
      if (why.empty())
        why = "no passage narrower than max_bridge_mm = " + std::to_string(o.max_bridge) +
              " mm closes the escape route";
      break;
    }
    // The same chord again means the route slipped past its ends: it cannot close this leak.
    const bool repeat = std::any_of(seals.begin(), seals.end(), [&](const Chord& c) {
      return (c.a - pick->a).norm() < 1e-9 && (c.b - pick->b).norm() < 1e-9;
    });
    if (repeat) {
      why = "the region escapes past the ends of the seal at " + detail::point_text(0.5 * (pick->a + pick->b));
      break;
    }
    add_seal(*pick);
    sec = detect_boundary_gc(work, seed, gc, scene);
  }

  detail::relabel_as_bridge(sec.polygons, seal_label);
  sec.diagnostics.bridges = detail::bridges_from_labels(sec.polygons);
  for (size_t k = 0; k < seals.size(); ++k) {
    const Chord& c = seals[k];
    GapBridge g;
    g.sagitta = sagitta[k];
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
    sec.diagnostics.message += std::string(sec.diagnostics.message.empty() ? "" : "; ") +
                               std::to_string(seals.size()) + " seal(s) close passages wider than 2*r_min";
  }
  sec.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sec;
}

}  // namespace vtrecon
