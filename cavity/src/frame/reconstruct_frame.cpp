#include <algorithm>
#include <cmath>
#include <string>
#include <vtrecon/cavity/find_stretches.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>
#include <vtrecon/cavity/validate_landmarks.hpp>
#include <vtrecon/error.hpp>

#include "frame/frame_steps.hpp"

// The frame driver: the grid, then the steps of frame_steps.hpp (per-plane detection with its retries, the checks
// along the tract, the stretches and their loft).
namespace vtrecon {
namespace {

using detail::FrameClock;
using detail::seconds_since;

// Cuts `a` mm off the start and `b` mm off the end of a polyline (by arc length).
std::vector<Eigen::Vector3d> trim_polyline(const std::vector<Eigen::Vector3d>& pts, double a, double b) {
  std::vector<double> s(pts.size(), 0.0);
  for (size_t i = 1; i < pts.size(); ++i) s[i] = s[i - 1] + (pts[i] - pts[i - 1]).norm();
  const double total = s.back();
  if (a + b >= total) return pts;
  auto at = [&](double t) {
    const size_t k = std::min<size_t>(std::upper_bound(s.begin(), s.end(), t) - s.begin(), pts.size() - 1);
    const size_t i = k == 0 ? 0 : k - 1;
    const double len = s[i + 1] - s[i];
    const double w = len > 0 ? (t - s[i]) / len : 0.0;
    return Eigen::Vector3d(pts[i] + w * (pts[i + 1] - pts[i]));
  };
  std::vector<Eigen::Vector3d> out{at(a)};
  for (size_t i = 0; i < pts.size(); ++i)
    if (s[i] > a && s[i] < total - b) out.push_back(pts[i]);
  out.push_back(at(total - b));
  return out;
}

// Planes along a midline at the spacing, or exactly o.planes of them evenly spaced.
SlicingGrid midline_planes(const std::vector<Eigen::Vector3d>& midline, const ReconstructOptions& o) {
  MidlinePlanesOptions po;
  po.spacing_mm = o.spacing_mm;
  if (o.planes < 2) return planes_along_midline(midline, po);
  double length = 0;
  for (size_t i = 1; i < midline.size(); ++i) length += (midline[i] - midline[i - 1]).norm();
  // Resampling keeps both ends; nudge the spacing until the count is the requested one (rounding at the end).
  for (double f : {1.0, 1.0 + 1e-7, 1.0 - 1e-7, 1.0 + 1e-4, 1.0 - 1e-4}) {
    po.spacing_mm = f * length / double(o.planes - 1);
    SlicingGrid g = planes_along_midline(midline, po);
    if (static_cast<int>(g.planes.size()) == o.planes) return g;
  }
  throw RunError("reconstruction: cannot place exactly " + std::to_string(o.planes) + " planes along the midline");
}

SlicingGrid build_grid(const Scene& scene, const EmbreeScene& bvh, const ReconstructOptions& o, FrameResult& r) {
  const Landmarks& lm = scene.landmarks;
  switch (o.grid) {
    case GridKind::semi_polar: {
      SemiPolarGridOptions so = o.semi_polar;
      so.spacing_mm = o.spacing_mm;
      SlicingGrid g = semi_polar_grid(lm, so);
      if (g.planes.size() >= 2) {
        g.planes.front().plane.origin += o.end_inset_mm * g.planes.front().plane.normal;
        g.planes.back().plane.origin -= o.end_inset_mm * g.planes.back().plane.normal;
      }
      return g;
    }
    case GridKind::auto_midline: {
      MidlineEstimateOptions mo = o.midline_estimate;
      mo.spacing_mm = std::max(o.spacing_mm, o.midline_spacing_mm);
      if (o.midline_from_sections && o.method == BoundaryMethod::gc)
        r.midline = estimate_midline(bvh, lm, mo, [&](const Plane& plane, const Eigen::Vector2d& seed) {
          return detail::sealed_section_centre(o, bvh, plane, seed);
        });
      else
        r.midline = estimate_midline(bvh, lm, mo);
      if (!r.midline->converged) r.warnings.push_back("midline estimate did not converge: " + r.midline->message);
      return midline_planes(trim_polyline(r.midline->midline, o.end_inset_mm, o.end_inset_mm), o);
    }
    case GridKind::midline:
    default: {
      if (lm.midline.size() < 2)
        throw InputError(scene.source.string() +
                         ": /reconstruction/grid is \"midline\" but /landmarks/midline is missing (expected a "
                         "polyline of at least 2 points from the glottis to the lips; or use grid \"auto_midline\")");
      return midline_planes(trim_polyline(lm.midline, o.end_inset_mm, o.end_inset_mm), o);
    }
  }
}

// The runs of planes to loft; a warning names the planes a leak left out.
std::vector<PlaneRun> runs_to_loft(FrameResult& r, const ReconstructOptions& o) {
  const size_t n = r.sections.size();
  const std::vector<PlaneRun> runs = find_stretches(r.sections, 2, o.max_skipped_planes);
  if (std::all_of(r.sections.begin(), r.sections.end(), [](const Section& s) { return s.polygons.empty(); }))
    throw RunError("reconstruction: no plane could be reconstructed (" + std::to_string(n) +
                   " planes; first reason: " + r.sections.front().diagnostics.message + ")");
  int covered = 0;
  std::string list;
  for (const PlaneRun& run : runs) {
    covered += run.size();
    list += (list.empty() ? "" : ", ") + std::to_string(run.first) + ".." + std::to_string(run.last);
  }
  if (covered < static_cast<int>(n))
    r.warnings.push_back("loft uses planes " + (list.empty() ? std::string("(none)") : list) + " of 0.." +
                         std::to_string(n - 1) + " (" + std::to_string(r.leaked_planes.size()) +
                         " planes leaked or failed)");
  return runs;
}

}  // namespace

EmbreeScene build_scene_bvh(const Scene& scene) {
  std::vector<MeshView> views;
  views.reserve(scene.articulators.size());
  for (const Articulator& a : scene.articulators)
    views.push_back({a.mesh.V.data(), a.mesh.num_vertices(), a.mesh.F.data(), a.mesh.num_faces()});
  return EmbreeScene(views);
}

FrameResult reconstruct_frame(const Scene& scene, const EmbreeScene& bvh, const ReconstructOptions& o,
                              const std::function<void(double)>& progress) {
  if (!(o.spacing_mm > 0) || !std::isfinite(o.spacing_mm))
    throw InputError("reconstruction: spacing_mm must be a positive number, got " + std::to_string(o.spacing_mm));
  if (!(o.window_radius_mm > 0) || !std::isfinite(o.window_radius_mm))
    throw InputError("reconstruction: window_radius_mm must be a positive number");
  if (scene.articulators.empty()) throw InputError(scene.source.string() + ": the scene has no articulators");
  validate_landmarks(scene, bvh);
  const auto t_total = FrameClock::now();
  FrameResult r;

  const auto t0 = FrameClock::now();
  o.deadline.check("building the slicing grid");
  r.grid = build_grid(scene, bvh, o, r);
  o.deadline.check("building the slicing grid");
  // Midline grids start end_inset_mm past the glottis: s is reported from the glottis.
  if (o.grid != GridKind::semi_polar)
    for (GridPlane& gp : r.grid.planes) gp.s += o.end_inset_mm;
  r.times.grid = seconds_since(t0);
  if (r.grid.planes.size() < 2) throw InputError("reconstruction: the slicing grid has fewer than 2 planes");

  const detail::FrameContext ctx{o, bvh, r};
  detail::detect_grid_planes(ctx, progress);
  detail::reexamine_area_jumps(ctx);
  detail::check_plane_crossings(ctx);
  // Every run of >= 2 consecutive reconstructed planes is lofted and certified on its own (a stretch): on real data
  // planes leak here and there, and a leak must cost only the planes that leaked. A lone plane between two leaks
  // cannot be lofted and is left out.
  detail::loft_stretches(ctx, runs_to_loft(r, o));
  if (progress) progress(1.0);
  r.times.total = seconds_since(t_total);
  return r;
}

}  // namespace vtrecon
