#include <vtrecon/cavity/refine_sections.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/self_intersections.hpp>

#include "boundary/boundary_common.hpp"
#include <vtrecon/geom/intersection_area.hpp>

#include "loft/loft_cgal2d.hpp"

namespace vtrecon {

namespace {

struct Outline {
  PolygonWithHoles2 shape;  // in the plane of the section it is compared with
  double area = 0.0;
  Eigen::AlignedBox2d box;
};

std::vector<Outline> outlines(const Section& s, const Plane& into) {
  std::vector<Outline> out;
  for (const SectionPolygon& p : s.polygons) {
    Outline o;
    auto map = [&](const Ring2& r) {
      Ring2 q;
      q.reserve(r.size());
      for (const Point2& x : r) q.push_back(into.to_2d(s.plane.to_3d(x)));
      return q;
    };
    o.shape.outer = map(p.shape.outer);
    for (const Ring2& h : p.shape.holes) o.shape.holes.push_back(map(h));
    o.area = area(o.shape);
    if (!(o.area > 0) || o.shape.outer.size() < 3) continue;
    for (const Point2& x : o.shape.outer) o.box.extend(x);
    out.push_back(std::move(o));
  }
  return out;
}

bool inside(const PolygonWithHoles2& p, const Point2& q) { return contains(p, q); }

// Consecutive sections of one tube overlap almost entirely: when each centroid lies inside the other polygon the
// smaller area stands in for the overlap (as in the branching loft), otherwise intersection_area decides.
double overlap(const Outline& a, const Outline& b) {
  if (inside(b.shape, centroid(a.shape)) && inside(a.shape, centroid(b.shape))) return std::min(a.area, b.area);
  return intersection_area(a.shape, b.shape);
}

// Largest distance from a vertex of `from` to the boundary of `to` (all rings).
double directed_distance(const PolygonWithHoles2& from, const PolygonWithHoles2& to) {
  std::vector<detail::Segment2> segs;
  auto add = [&](const Ring2& r) {
    for (size_t e = 0; e < r.size(); ++e)
      if ((r[(e + 1) % r.size()] - r[e]).squaredNorm() > 0) segs.push_back({r[e], r[(e + 1) % r.size()]});
  };
  add(to.outer);
  for (const Ring2& h : to.holes) add(h);
  if (segs.empty()) return 0.0;
  const detail::SegmentGrid grid(std::move(segs));
  double worst = 0.0;
  // Only a vertex farther than the worst so far can raise it: most are ruled out by the first wall point within it.
  auto scan = [&](const Ring2& r) {
    for (const Point2& p : r)
      if (!(worst > 0 && grid.any_within(p, worst))) worst = std::max(worst, grid.nearest(p).distance);
  };
  scan(from.outer);
  for (const Ring2& h : from.holes) scan(h);
  return worst;
}

struct SlabChange {
  bool topology = false;
  std::string what;   // "polygons 1 -> 3", "holes 0 -> 1 in polygon 0"
  double step = 0.0;  // largest contour distance between corresponding polygons, mm (without a topology change)
};

SlabChange compare(const Section& A, const Section& B, double frac, bool want_step) {
  SlabChange c;
  const std::vector<Outline> a = outlines(A, A.plane), b = outlines(B, A.plane);
  std::vector<int> deg_a(a.size(), 0), deg_b(b.size(), 0), partner_a(a.size(), -1);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) {
      if (!a[i].box.intersects(b[j].box)) continue;
      const double ov = overlap(a[i], b[j]);
      if (ov > 0 && ov > frac * std::min(a[i].area, b[j].area)) ++deg_a[i], ++deg_b[j], partner_a[i] = static_cast<int>(j);
    }
  const bool one_to_one = std::all_of(deg_a.begin(), deg_a.end(), [](int d) { return d == 1; }) &&
                          std::all_of(deg_b.begin(), deg_b.end(), [](int d) { return d == 1; });
  if (!one_to_one) {
    c.topology = true;
    c.what = "polygons " + std::to_string(a.size()) + " -> " + std::to_string(b.size());
    return c;
  }
  for (size_t i = 0; i < a.size(); ++i) {
    const Outline& pb = b[partner_a[i]];
    if (a[i].shape.holes.size() != pb.shape.holes.size()) {
      c.topology = true;
      c.what = "holes " + std::to_string(a[i].shape.holes.size()) + " -> " + std::to_string(pb.shape.holes.size());
      return c;
    }
    if (want_step)
      c.step = std::max({c.step, directed_distance(a[i].shape, pb.shape), directed_distance(pb.shape, a[i].shape)});
  }
  return c;
}

// A section crosses `other` when one of its contour points lies on the wrong side of that plane (`sign` +1: the
// section must lie behind `other`, -1: in front of it).
bool crosses(const Section& s, const Plane& other, double sign) {
  for (const SectionPolygon& p : s.polygons)
    for (const Point2& q : p.shape.outer)
      if (sign * other.signed_distance(s.plane.to_3d(q)) > 1e-9) return true;
  return false;
}

std::string mm(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  return buf;
}

struct Refiner {
  const DetectSectionFn& detect;
  const RefineSectionsOptions& o;
  RefineSectionsDiagnostics& diag;

  // Sections strictly between A and B, in order, that localise the change of the slab (A, B).
  void refine(const Section& A, const Section& B, const SlabChange& change, std::vector<Section>& out,
              double& lo, double& hi) {
    const double w = B.s - A.s;
    // 10 % slack: a 2.01 mm slab is localised in three bisections (0.251 mm), not four.
    if (w <= 1.1 * o.event_resolution_mm) {
      lo = std::min(lo, A.s), hi = std::max(hi, B.s);
      return;
    }
    if (diag.inserted_planes >= o.max_inserted_planes) {
      ++diag.unresolved;
      lo = std::min(lo, A.s), hi = std::max(hi, B.s);
      return;
    }
    const Plane mid_plane = interpolate_planes(A.plane, B.plane, 0.5);
    Section M = detect(mid_plane, A);
    M.plane = mid_plane;
    M.s = 0.5 * (A.s + B.s);
    M.index = -1;
    if (M.polygons.empty() || crosses(M, B.plane, 1.0) || crosses(M, A.plane, -1.0) || crosses(A, M.plane, 1.0) ||
        crosses(B, M.plane, -1.0)) {
      ++diag.failed_planes;
      ++diag.unresolved;
      lo = std::min(lo, A.s), hi = std::max(hi, B.s);
      return;
    }
    ++diag.inserted_planes;
    const bool steps = o.max_wall_slope > 0;
    const SlabChange left = compare(A, M, o.min_overlap_fraction, steps);
    const SlabChange right = compare(M, B, o.min_overlap_fraction, steps);
    // A step is followed into a half only while the change stays concentrated there: a straight wall of any slope
    // splits its change evenly between the halves and needs no further plane.
    auto wanted = [&](const SlabChange& half) {
      if (half.topology) return true;
      return steps && !change.topology && half.step > o.max_wall_slope * 0.5 * w && half.step > 0.75 * change.step;
    };
    if (wanted(left)) refine(A, M, left, out, lo, hi);
    out.push_back(M);
    if (wanted(right)) refine(M, B, right, out, lo, hi);
  }
};

}  // namespace

Plane interpolate_planes(const Plane& a, const Plane& b, double t) {
  Eigen::Matrix3d Ra, Rb;
  Ra << a.u, a.v, a.normal;
  Rb << b.u, b.v, b.normal;
  const Eigen::Quaterniond qa(Ra), qb(Rb);
  const Eigen::Matrix3d R = qa.slerp(t, qb).normalized().toRotationMatrix();
  Plane p;
  p.origin = (1 - t) * a.origin + t * b.origin;
  p.u = R.col(0);
  p.v = R.col(1);
  p.normal = R.col(2);
  return p;
}

RefineSectionsResult refine_sections(std::span<const Section> sections, const DetectSectionFn& detect,
                                     const RefineSectionsOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(o.event_resolution_mm > 0) || !std::isfinite(o.event_resolution_mm))
    throw InputError("refine_sections: event_resolution_mm = " + std::to_string(o.event_resolution_mm) +
                     " mm; expected a positive number");
  if (o.max_inserted_planes < 0)
    throw InputError("refine_sections: max_inserted_planes = " + std::to_string(o.max_inserted_planes) +
                     "; expected >= 0");
  if (!(o.min_overlap_fraction >= 0 && o.min_overlap_fraction < 1))
    throw InputError("refine_sections: min_overlap_fraction = " + std::to_string(o.min_overlap_fraction) +
                     "; expected a value in [0, 1)");
  if (!(o.max_wall_slope >= 0) || !std::isfinite(o.max_wall_slope))
    throw InputError("refine_sections: max_wall_slope = " + std::to_string(o.max_wall_slope) +
                     "; expected a finite value >= 0 (0: no step events)");
  if (!detect) throw InputError("refine_sections: no detect function; expected one that detects a plane's section");
  for (size_t i = 0; i + 1 < sections.size(); ++i)
    if (!(sections[i + 1].s > sections[i].s))
      throw InputError("refine_sections: sections " + std::to_string(i) + " and " + std::to_string(i + 1) +
                       " have s = " + mm(sections[i].s) + " and " + mm(sections[i + 1].s) +
                       " mm; expected s increasing along the sequence");
  RefineSectionsResult r;
  RefineSectionsDiagnostics& diag = r.diagnostics;
  Refiner refiner{detect, o, diag};
  const bool steps = o.max_wall_slope > 0;
  for (size_t i = 0; i < sections.size(); ++i) {
    r.sections.push_back(sections[i]);
    r.inserted.push_back(0);
    if (i + 1 == sections.size()) break;
    const Section& A = sections[i];
    const Section& B = sections[i + 1];
    if (A.polygons.empty() || B.polygons.empty()) continue;
    const SlabChange change = compare(A, B, o.min_overlap_fraction, steps);
    const bool step = !change.topology && steps && change.step > o.max_wall_slope * (B.s - A.s);
    if (!change.topology && !step) continue;
    ++(change.topology ? diag.topology_events : diag.step_events);
    std::vector<Section> added;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const int failed = diag.unresolved;
    refiner.refine(A, B, change, added, lo, hi);
    std::string where = "s " + mm(A.s) + "-" + mm(B.s) + " mm: " +
                        (change.topology ? change.what : "contour step of " + mm(change.step) + " mm") + ", ";
    if (diag.unresolved > failed) where += "not fully localised (" + std::to_string(diag.unresolved - failed) + " slabs left wider)";
    else if (std::isfinite(lo)) where += "localised in " + mm(lo) + "-" + mm(hi) + " mm";
    else where += "the change spreads over the slab";
    where += " with " + std::to_string(added.size()) + " inserted planes";
    diag.events.push_back(std::move(where));
    for (Section& s : added) {
      r.sections.push_back(std::move(s));
      r.inserted.push_back(1);
    }
  }
  diag.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

RefinedLoftResult loft_refined_sections(RefineSectionsResult& refined, const BranchingLoftOptions& options) {
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  BranchingLoftOptions bo = options;
  bo.certify = false;
  RefinedLoftResult out;
  for (int attempt = 0;; ++attempt) {
    auto t = Clock::now();
    out.loft = loft_branching(refined.sections, bo);
    out.loft_seconds += since(t);
    t = Clock::now();
    out.certification = check_surface(out.loft.mesh);
    out.certify_seconds += since(t);
    const bool any_inserted = std::find(refined.inserted.begin(), refined.inserted.end(), 1) != refined.inserted.end();
    if (out.certification.certified() || out.certification.check.self_intersections <= 0 || !any_inserted) break;
    // Inserted planes that carry a vertex of a self-intersecting face.
    t = Clock::now();
    const TriMesh& m = out.loft.mesh;
    std::vector<char> drop(refined.sections.size(), 0);
    if (attempt < 3) {
      for (const auto& [f, g] : find_self_intersections(m))
        for (int face : {f, g})
          for (int c = 0; c < 3; ++c) {
            const Eigen::Vector3d p = m.V.row(m.F(face, c)).transpose();
            for (size_t i = 0; i < refined.sections.size(); ++i)
              if (refined.inserted[i] && std::abs(refined.sections[i].plane.signed_distance(p)) <= 1e-9 * (1 + p.norm()))
                drop[i] = 1;
          }
    }
    const bool all = std::find(drop.begin(), drop.end(), 1) == drop.end();
    if (all)  // folds elsewhere, or attempts spent: no refinement
      for (size_t i = 0; i < drop.size(); ++i) drop[i] = refined.inserted[i];
    out.certify_seconds += since(t);
    std::vector<Section> kept;
    std::vector<char> kept_inserted;
    std::string where;
    for (size_t i = 0; i < refined.sections.size(); ++i) {
      if (drop[i]) {
        ++out.dropped_planes;
        where += (where.empty() ? "" : ", ") + mm(refined.sections[i].s);
        continue;
      }
      kept.push_back(std::move(refined.sections[i]));
      kept_inserted.push_back(refined.inserted[i]);
    }
    out.warnings.push_back("branching loft: " + std::to_string(out.certification.check.self_intersections) +
                           " self-intersecting face pairs" +
                           (all ? ", not only on inserted planes: every inserted plane dropped (s = "
                                : " on inserted planes: those planes dropped (s = ") +
                           where + " mm) and the loft repeated");
    refined.sections = std::move(kept);
    refined.inserted = std::move(kept_inserted);
  }
  return out;
}

nlohmann::json to_json(const RefineSectionsDiagnostics& d) {
  return {{"topology_events", d.topology_events}, {"step_events", d.step_events},
          {"inserted_planes", d.inserted_planes}, {"failed_planes", d.failed_planes},
          {"unresolved", d.unresolved},           {"events", d.events},
          {"seconds", d.seconds}};
}

}  // namespace vtrecon
