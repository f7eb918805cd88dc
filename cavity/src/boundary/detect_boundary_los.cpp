#include <vtrecon/cavity/detect_boundary_los.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include <vtrecon/error.hpp>
#include <vtrecon/geom/ray_fan.hpp>

#include "boundary/boundary_common.hpp"
#include "boundary/boundary_gb_core.hpp"

namespace vtrecon {
namespace {

using Clock = std::chrono::steady_clock;

void validate_los_input(const Plane& plane, const Point2& view, const LosOptions& opt) {
  detail::validate_point(view, "view point", "LoS");
  if (!plane.origin.allFinite() || !plane.u.allFinite() || !plane.v.allFinite() || !plane.normal.allFinite())
    throw InputError("LoS: the plane's origin and frame must be finite");
  if (opt.rays < 8) throw InputError("LoS: rays must be at least 8, got " + std::to_string(opt.rays));
  if (!(opt.max_distance_mm > 0.0) || !std::isfinite(opt.max_distance_mm))
    throw InputError("LoS: max_distance_mm must be a positive number, got " + std::to_string(opt.max_distance_mm));
  if (!(opt.jump_abs_mm > 0.0) || !(opt.jump_rel >= 0.0) || !(opt.max_bridge_angle_deg > 0.0) ||
      !(opt.max_gap_mm >= 0.0))
    throw InputError("LoS: jump_abs_mm and max_bridge_angle_deg must be positive, jump_rel and max_gap_mm >= 0");
}

// What every ray of the fan hit: its distance (infinity when it escaped), whether it escaped (bad), the geometry hit,
// and per geometry the number of rays that hit its inner side.
struct FanHits {
  std::vector<double> t;
  std::vector<char> bad;
  std::vector<int> geom;
  int hit_count = 0;
  std::vector<int> back;
};

FanHits cast_fan(const EmbreeScene& scene, const Plane& plane, const Point2& view, const std::vector<Point2>& dir2,
                 double max_distance) {
  const int n = static_cast<int>(dir2.size());
  const std::vector<Ray> rays = ray_fan(plane, view, dir2, max_distance);
  std::vector<RayHit> hits(n);
  scene.intersect(rays, hits);

  FanHits f;
  f.t.resize(n);
  f.bad.assign(n, 0);
  f.geom.assign(n, -1);
  f.back.assign(std::max(scene.num_geometries(), 1), 0);  // rays hitting each geometry's inner side
  for (int i = 0; i < n; ++i) {
    f.bad[i] = !hits[i].hit() || !(hits[i].t <= max_distance);
    f.t[i] = f.bad[i] ? std::numeric_limits<double>::infinity() : hits[i].t;
    f.geom[i] = hits[i].geometry;
    if (!f.bad[i]) {
      ++f.hit_count;
      if (hits[i].normal.dot(rays[i].direction) > 0 && f.geom[i] < static_cast<int>(f.back.size())) ++f.back[f.geom[i]];
    }
  }
  return f;
}

// Outward-oriented meshes: rays leaving an articulator hit its triangles from behind.
void reject_view_inside_articulator(const FanHits& f, const Point2& view, int n) {
  const auto inside = std::max_element(f.back.begin(), f.back.end());
  if (*inside >= 0.9 * n)
    throw RunError("LoS: the view point " + detail::point_text(view) + " lies inside articulator " +
                   std::to_string(inside - f.back.begin()) + " (" + std::to_string(*inside) + " of " +
                   std::to_string(n) + " rays hit its inner side); seed the plane from the previous section's " +
                   "centroid or the midline");
}

Section finish(Section& sec, Clock::time_point t0) {
  update_measures(sec);
  sec.diagnostics.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return sec;
}

double jump_threshold(const LosOptions& opt, double a, double b) {
  return std::max(opt.jump_abs_mm, opt.jump_rel * std::min(a, b));
}

// One pass over the runs of good rays: marks bad every maximal jump-free run lying farther than its neighbours on
// both sides (a neighbour may also be an escaped run). Returns whether a run was marked; false also when the good
// rays form one closed jump-free run.
bool drop_far_side_runs_once(const std::vector<double>& t, std::vector<char>& bad, const LosOptions& opt) {
  const int n = static_cast<int>(t.size());
  auto thr = [&](double a, double b) { return jump_threshold(opt, a, b); };
  // Runs start where the previous ray is bad or a jump lies between them.
  std::vector<int> starts;
  for (int i = 0; i < n; ++i) {
    const int p = (i + n - 1) % n;
    if (bad[i]) continue;
    if (bad[p] || std::abs(t[i] - t[p]) > thr(t[i], t[p])) starts.push_back(i);
  }
  if (starts.empty()) return false;  // one closed jump-free run
  bool changed = false;
  for (int s : starts) {
    int e = s;  // last ray of the run
    while (true) {
      const int nx = (e + 1) % n;
      if (bad[nx] || std::abs(t[nx] - t[e]) > thr(t[nx], t[e]) || nx == s) break;
      e = nx;
    }
    const int before = (s + n - 1) % n, after = (e + 1) % n;
    const bool left_far = !bad[before] && t[s] > t[before] + thr(t[s], t[before]);
    const bool right_far = !bad[after] && t[e] > t[after] + thr(t[e], t[after]);
    const bool left_ok = bad[before] || left_far, right_ok = bad[after] || right_far;
    if ((left_far || right_far) && left_ok && right_ok) {
      for (int k = s;; k = (k + 1) % n) {
        bad[k] = 1;
        if (k == e) break;
      }
      changed = true;
    }
  }
  return changed;
}

// Far side seen through a gap, repeated until stable, for gaps seen through gaps.
void drop_far_side_runs(const std::vector<double>& t, std::vector<char>& bad, const LosOptions& opt) {
  for (int pass = 0; pass < 16; ++pass)
    if (!drop_far_side_runs_once(t, bad, opt)) break;
}

// The boundary being built: one point per ray, whether it was bridged, and whether every point lies on its own ray
// (a bridge's midpoint fallback is the exception).
struct RayRing {
  std::vector<Point2> pts;
  std::vector<char> bridged;
  bool all_on_rays = true;
};

// Bridges every run of bad rays from the good rays on either side, starting after good ray good0. Returns false,
// with the leak recorded in sec, when a run is wider than max_bridge_angle_deg.
bool bridge_escaped_runs(RayRing& ring, const std::vector<char>& bad, int good0, const std::vector<Point2>& dir2,
                         const Point2& view, const LosOptions& opt, Section& sec) {
  const int n = static_cast<int>(bad.size());
  std::vector<Point2>& pts = ring.pts;
  const double dtheta = 360.0 / n;
  for (int k = 1; k <= n; ++k) {
    const int i = (good0 + k) % n;
    if (!bad[i]) continue;
    const int a = (i + n - 1) % n;  // good
    int b = i;
    int len = 0;
    while (bad[b]) {
      b = (b + 1) % n;
      ++len;
    }
    const Point2 A = pts[a], B = pts[b];
    const Point2 mid = 0.5 * (A + B);
    if (len * dtheta > opt.max_bridge_angle_deg) {
      sec.diagnostics.leaked = true;
      sec.diagnostics.leak_point = view + opt.max_distance_mm * dir2[(i + len / 2) % n];
      sec.diagnostics.message = "LoS: " + std::to_string(len) + " consecutive rays (" + std::to_string(len * dtheta) +
                                " deg) escape between " + detail::point_text(A) + " and " + detail::point_text(B) +
                                ": more than max_bridge_angle_deg = " + std::to_string(opt.max_bridge_angle_deg) +
                                ", the region is not closed";
      sec.polygons.clear();
      return false;
    }
    for (int m = 0, r = i; m < len; ++m, r = (r + 1) % n) {
      // view + s d = A + u (B - A)
      const Point2 d = dir2[r], e = B - A, w = A - view;
      const double den = d.x() * e.y() - d.y() * e.x();
      double s = std::numeric_limits<double>::quiet_NaN();
      if (std::abs(den) > 1e-15) s = (w.x() * e.y() - w.y() * e.x()) / den;
      pts[r] = (s > 0) ? Point2(view + s * d) : mid;
      if (!(s > 0)) ring.all_on_rays = false;
      ring.bridged[r] = 1;
    }
    sec.diagnostics.rays_bridged += len;
    k += len - 1;
  }
  return true;
}

// Where ray r crosses the line through A and B, as its distance s from the view point; false when it does not
// cross it in front of the view point.
bool chord_hit(const std::vector<Point2>& dir2, const Point2& view, int r, const Point2& A, const Point2& B,
               double& s) {
  const Point2 d = dir2[r], e = B - A, w = A - view;
  const double den = d.x() * e.y() - d.y() * e.x();
  if (std::abs(den) <= 1e-15) return false;
  s = (w.x() * e.y() - w.y() * e.x()) / den;
  return s > 0;
}

// The tables the slit search reads: path length prefix over two turns, and the sines bounding how far a chord
// from ray i to ray i + m can be.
struct SlitTables {
  std::vector<double> L;      // path length prefix over two turns
  std::vector<double> sin_m;  // 0 beyond 90 degrees: no bound there
  int M = 0;                  // longest slit searched, in rays
  double gap_bound = 0.0;
};

SlitTables slit_tables(const std::vector<Point2>& pts, const LosOptions& opt) {
  const int n = static_cast<int>(pts.size());
  SlitTables tab;
  tab.L.assign(2 * n + 1, 0.0);
  std::vector<double> edge(n);  // each edge once; the second turn reuses the same lengths
  for (int k = 0; k < n; ++k) edge[k] = (pts[k + 1 < n ? k + 1 : 0] - pts[k]).norm();
  for (int k = 0; k < 2 * n; ++k) tab.L[k + 1] = tab.L[k] + edge[k < n ? k : k - n];
  tab.M = std::max(4, n / 16);
  // Early exit of the search below, exact: a point at distance r on ray i is at least r * sin(delta) from ray j
  // (delta = the angle between them, <= 90 degrees), so once r * sin(m * 2 pi / n) exceeds max_gap no j = i + m
  // farther on can close a chord <= max_gap. Most of LoS's own time went into scanning those m.
  tab.sin_m.assign(tab.M + 1, 0.0);
  for (int m = 0; m <= tab.M; ++m) {
    const double delta = 2.0 * std::numbers::pi * m / n;
    tab.sin_m[m] = delta <= 0.5 * std::numbers::pi ? std::sin(delta) : 0.0;  // 0: no bound beyond 90 degrees
  }
  tab.gap_bound = opt.max_gap_mm * (1.0 + 1e-9) + 1e-12;
  return tab;
}

// The longest slit starting at ray i, as its length in rays, or -1. Only m from first_long on qualify (a slit's
// path is longer than the slit is wide).
int longest_slit_from(int i, int first_long, const RayRing& ring, const SlitTables& tab,
                      const std::vector<Point2>& dir2, const Point2& view, const LosOptions& opt) {
  const int n = static_cast<int>(ring.pts.size());
  const std::vector<Point2>& pts = ring.pts;
  int best = -1;
  const double g2 = opt.max_gap_mm * opt.max_gap_mm;
  const double ri = ring.all_on_rays ? (pts[i] - view).norm() : 0.0;
  for (int m = first_long - i; m <= tab.M; ++m) {
    if (ri * tab.sin_m[m] > tab.gap_bound) break;
    const int j = i + m < n ? i + m : i + m - n;
    const double path = tab.L[i + m] - tab.L[i];
    const double c2 = (pts[j] - pts[i]).squaredNorm();
    if (c2 > g2) continue;
    const double chord = std::sqrt(c2);
    if (path <= 2.0 * chord + opt.max_gap_mm) continue;
    bool behind = true;
    for (int k = 1; k < m && behind; ++k) {
      const int r = (i + k) % n;
      double s = 0;
      behind = chord_hit(dir2, view, r, pts[i], pts[j], s) && (pts[r] - view).norm() >= s - 1e-9;
    }
    if (behind) best = m;
  }
  return best;
}

// Replaces the rays strictly between i and i + len by their crossings with the chord.
void bridge_slit(int i, int len, RayRing& ring, const std::vector<Point2>& dir2, const Point2& view, Section& sec) {
  const int n = static_cast<int>(ring.pts.size());
  std::vector<Point2>& pts = ring.pts;
  const int j = (i + len) % n;
  for (int k = 1; k < len; ++k) {
    const int r = (i + k) % n;
    double s = 0;
    if (chord_hit(dir2, view, r, pts[i], pts[j], s)) pts[r] = view + s * dir2[r];
    if (!ring.bridged[r]) ++sec.diagnostics.rays_bridged;
    ring.bridged[r] = 1;
  }
}

// Narrow slits entered at grazing angles: the rays' distances grow smoothly into the slit, so no jump marks
// them. Between two boundary points closer than max_gap, a much longer path lying behind their chord is a slit.
void bridge_slits(RayRing& ring, const std::vector<Point2>& dir2, const Point2& view, const LosOptions& opt,
                  Section& sec) {
  const int n = static_cast<int>(ring.pts.size());
  const SlitTables tab = slit_tables(ring.pts, opt);
  // A slit's path is longer than the slit is wide: only m with L[i + m] - L[i] > max_gap qualify. The path grows
  // with m and L[i] with i, so the first such i + m never moves back: one pointer over the whole sweep.
  int first_long = 0;
  for (int i = 0; i < n;) {
    first_long = std::max(first_long, i + 2);
    while (first_long <= i + tab.M && tab.L[first_long] - tab.L[i] <= opt.max_gap_mm) ++first_long;
    const int best = longest_slit_from(i, first_long, ring, tab, dir2, view, opt);
    if (best < 0) {
      ++i;
      continue;
    }
    bridge_slit(i, best, ring, dir2, view, sec);
    i += best;
  }
}

// The ring as a polygon labelled by articulator (bridged edges kBridgeEdge), simplified.
SectionPolygon ring_polygon(const RayRing& ring, const std::vector<int>& geom) {
  const int n = static_cast<int>(ring.pts.size());
  SectionPolygon poly;
  poly.shape.outer = ring.pts;
  poly.shape.outer_labels.resize(n);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    poly.shape.outer_labels[i] = (ring.bridged[i] || ring.bridged[j]) ? kBridgeEdge : geom[i];
  }
  detail::simplify_ring(poly.shape.outer, poly.shape.outer_labels, 1e-9);
  return poly;
}

}  // namespace

Section detect_boundary_los(const EmbreeScene& scene, const Plane& plane, const Point2& view, const LosOptions& opt) {
  const auto t0 = Clock::now();
  validate_los_input(plane, view, opt);
  const int n = opt.rays;
  Section sec;
  sec.plane = plane;
  sec.seed = view;
  sec.diagnostics.method = "LoS";
  sec.diagnostics.rays_cast = n;

  const std::vector<Point2> dir2 = fan_directions(n);
  FanHits hits = cast_fan(scene, plane, view, dir2, opt.max_distance_mm);
  reject_view_inside_articulator(hits, view, n);
  if (hits.hit_count == 0) {
    sec.diagnostics.leaked = true;
    sec.diagnostics.leak_point = view + opt.max_distance_mm * dir2[0];
    sec.diagnostics.message =
        "LoS: no ray hits an articulator within max_distance = " + std::to_string(opt.max_distance_mm) +
        " mm: the plane cuts no articulator around the view point";
    return finish(sec, t0);
  }
  drop_far_side_runs(hits.t, hits.bad, opt);

  RayRing ring;
  ring.pts.resize(n);
  ring.bridged.assign(n, 0);
  for (int i = 0; i < n; ++i)
    if (!hits.bad[i]) ring.pts[i] = view + hits.t[i] * dir2[i];
  const auto good0 = std::find(hits.bad.begin(), hits.bad.end(), 0);
  if (good0 == hits.bad.end()) {
    sec.diagnostics.leaked = true;
    sec.diagnostics.leak_point = view + opt.max_distance_mm * dir2[0];
    sec.diagnostics.message = "LoS: every ray escaped (no jump-free boundary around the view point)";
    return finish(sec, t0);
  }
  if (!bridge_escaped_runs(ring, hits.bad, static_cast<int>(good0 - hits.bad.begin()), dir2, view, opt, sec))
    return finish(sec, t0);
  if (opt.max_gap_mm > 0.0) bridge_slits(ring, dir2, view, opt, sec);

  SectionPolygon poly = ring_polygon(ring, hits.geom);
  if (signed_area(poly.shape.outer) < 0) {
    // The view point is outside its own boundary (it sits in a concavity seen from behind): report, do not return.
    sec.diagnostics.leaked = true;
    sec.diagnostics.leak_point = view;
    sec.diagnostics.message = "LoS: the hit points do not wind around the view point; it is not inside the region";
    return finish(sec, t0);
  }
  sec.polygons.push_back(std::move(poly));
  update_measures(sec);
  sec.diagnostics.bridges = detail::bridges_from_labels(sec.polygons);
  return finish(sec, t0);
}

}  // namespace vtrecon
