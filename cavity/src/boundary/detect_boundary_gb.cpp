#include <vtrecon/cavity/detect_boundary_gb.hpp>

#include <chrono>
#include <sstream>

#include <vtrecon/error.hpp>

#include "boundary/boundary_booleans.hpp"
#include "boundary/boundary_common.hpp"
#include "boundary/boundary_gb_core.hpp"

namespace vtrecon {
namespace detail {

std::string point_text(const Point2& p) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

std::vector<Solid> articulator_solids(const PlaneSlice& slice) {
  std::vector<Solid> solids;
  std::vector<int> index_of;  // articulator -> solid
  for (const SlicePolyline& ch : slice.chains) {
    if (!ch.closed || ch.points.size() < 3) continue;
    if (ch.articulator >= static_cast<int>(index_of.size())) index_of.resize(ch.articulator + 1, -1);
    int& k = index_of[ch.articulator];
    if (k < 0) {
      k = static_cast<int>(solids.size());
      solids.push_back({{}, ch.articulator});
    }
    solids[k].rings.push_back(ch.points);
  }
  return solids;
}

Section run_booleans(const PlaneSlice& slice, const Point2& seed, const BoundaryWindow& window, int window_segments,
                     const std::vector<Solid>& solids, const std::string& method, std::string notes) {
  const auto t0 = std::chrono::steady_clock::now();
  Section sec;
  sec.plane = slice.plane;
  sec.seed = seed;
  sec.diagnostics.method = method;
  if (!window_contains(window, seed))
    throw InputError(method + ": the seed " + point_text(seed) + " lies outside the window (centre " +
                     point_text(window.center) + ", radius " + std::to_string(window.radius_mm) + " mm)");
  FreeComponent fc = free_component(solids, window_ring(window, window_segments), seed);
  if (fc.seed_on_edge)
    throw RunError(method + ": the seed " + point_text(seed) +
                   " lies exactly on an articulator boundary; move it into the air region");
  if (fc.seed_solid >= 0) {
    const int label = solids[fc.seed_solid].label;
    throw RunError(method + ": the seed " + point_text(seed) + " lies inside " +
                   (label >= 0 ? "articulator " + std::to_string(label) : std::string("a gap-bridging polygon")) +
                   ", not in the air region; seed the plane from the previous section's centroid or the midline");
  }
  if (fc.leaked) {
    sec.diagnostics.leaked = true;
    sec.diagnostics.leak_point = fc.leak_point;
    std::string m = method + ": the region around the seed reaches the window border near " +
                    point_text(fc.leak_point) + ", so it is not closed (a gap between articulators";
    m += solids.empty() ? "; the plane cuts no closed articulator section)" : ")";
    if (!notes.empty()) m += "; " + notes;
    sec.diagnostics.message = m;
  } else {
    sec.polygons = std::move(fc.polygons);
    sec.diagnostics.message = notes;
  }
  update_measures(sec);
  sec.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sec;
}

}  // namespace detail

Section detect_boundary_gb(const PlaneSlice& slice, const Point2& seed, const GbOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  detail::validate_slice(slice, "GB");
  detail::validate_point(seed, "seed", "GB");
  detail::validate_window(options.window, "GB");
  std::vector<detail::Solid> solids = detail::articulator_solids(slice);
  int open = 0;
  for (const SlicePolyline& ch : slice.chains) open += ch.closed ? 0 : 1;
  std::string notes;
  if (open) notes = std::to_string(open) + " open chain(s) ignored: GB closes regions with closed sections only";
  Section sec = detail::run_booleans(slice, seed, options.window, options.window_segments, solids, "GB", notes);
  sec.diagnostics.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sec;
}

}  // namespace vtrecon
