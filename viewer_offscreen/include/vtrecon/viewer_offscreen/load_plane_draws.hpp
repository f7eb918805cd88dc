#pragma once
// Planes to draw, read from a JSON plane file (what `vtrecon render --planes FILE` shows).
#include <filesystem>
#include <string>
#include <vector>
#include <vtrecon/viewer_offscreen/render_meshes.hpp>

namespace vtrecon {

struct PlaneFileOptions {
  // Keep every step-th plane of the file (1: all). Dense grids (a phantom's ground truth has one station per mm)
  // hide the scene behind them, so a picture usually wants fewer. Must be >= 1.
  int step = 1;
  // Half-size (mm) of the drawn rectangle along u and v when the plane gives none. 20 mm: the size of a vocal-tract
  // cross-section with a margin; callers that know the scene pass a fraction of its size instead.
  double default_half_mm = 20.0;
};

// The file holds {"planes": [...]}, a bare array [...], or a phantom's ground_truth.json (its "area_function"
// stations). Each plane is an object with "origin" (or "origin_mm") and "normal" (3 numbers each, mm; the normal of
// any non-zero length), optionally "u" (in-plane direction hint, see plane_from_point_normal), "half_u_mm" and
// "half_v_mm" (rectangle half-sizes, mm), or "semi_u_mm" and "semi_v_mm" (a section's semi-axes, drawn 1.25 times
// as large). InputError naming the file, the JSON path of the plane and the field, with what was expected, on a
// file that cannot be read, invalid JSON, a missing or malformed field, a zero normal or a size that is not > 0.
// `referrer` (e.g. "--planes") starts every message when not empty.
std::vector<PlaneDraw> load_plane_draws(const std::filesystem::path& file, const PlaneFileOptions& options = {},
                                        const std::string& referrer = "");

}  // namespace vtrecon
