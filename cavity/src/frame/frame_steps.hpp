#pragma once
// The steps of reconstruct_frame (private to cavity/): per-plane detection with its retries and checks
// (detect_sections.cpp), and lofting the runs of planes into certified stretches (loft_stretches.cpp). Each step
// reads the options and the scene and writes into the frame's result; what one plane hands on to the next (its
// centroid and seals) is passed explicitly as a NeighbourState, never kept between calls.
#include <chrono>
#include <functional>
#include <optional>
#include <vector>
#include <vtrecon/cavity/detect_boundary_sealed.hpp>
#include <vtrecon/cavity/find_stretches.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>

namespace vtrecon::detail {

using FrameClock = std::chrono::steady_clock;
inline double seconds_since(FrameClock::time_point t0) {
  return std::chrono::duration<double>(FrameClock::now() - t0).count();
}

// What reconstruct_frame's steps share: the inputs and the result being filled.
struct FrameContext {
  const ReconstructOptions& options;
  const EmbreeScene& bvh;
  FrameResult& result;
};

// What a plane is seeded from: the previous section's tract-polygon centroid (3D) and its seals (the virtual
// wall continues along the tract).
struct NeighbourState {
  std::optional<Eigen::Vector3d> centroid;
  std::vector<SealHint> seals;
};

// The state handed on by section `s`. A section without polygons hands on `fallback`'s centroid (the last one that
// had a lumen) and no seals.
NeighbourState neighbour_state(const Section& s, const NeighbourState& fallback = {});

// Slices `plane`, seeds it from the neighbour's centroid (when free there) or the midline point, and detects the
// boundary in a window of `window_radius`. `seal`: leak sealing allowed; `impose`: the neighbour's seals are walls
// from the start; `outline_from`: that section's outline is a wall where this plane has none.
Section process_plane(const FrameContext& ctx, const NeighbourState& nb, const Plane& plane, PlaneSlice& slice,
                      double window_radius, bool seal = true, bool impose = false,
                      const Section* outline_from = nullptr);

// The centroid of the main polygon of the sealed GC section in `plane` seeded near `seed` (the midline estimate's
// section centres), or nullopt.
std::optional<Eigen::Vector2d> sealed_section_centre(const ReconstructOptions& o, const EmbreeScene& bvh,
                                                     const Plane& plane, const Point2& seed);

// Detects every grid plane in order, each seeded from the one before, then re-detects planes that cross (the
// grid is moved there) and fills shifted_planes and leaked_planes.
void detect_grid_planes(const FrameContext& ctx, const std::function<void(double)>& progress);

// Re-examines sections far larger than both neighbours (air beside the tract that does not reach the window).
void reexamine_area_jumps(const FrameContext& ctx);

// Checks that planes do not cross inside the detected sections (grid_check, crossing_sections, a warning).
void check_plane_crossings(const FrameContext& ctx);

// Lofts and certifies every run of planes (a stretch each), with the retries and fallbacks of the options, and
// picks the longest as the frame's surface.
void loft_stretches(const FrameContext& ctx, const std::vector<PlaneRun>& runs);

}  // namespace vtrecon::detail
