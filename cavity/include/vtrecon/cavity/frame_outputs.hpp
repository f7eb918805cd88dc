#pragma once
// What every front end (the tool, the Python package, sweeps) reports for one reconstructed frame, computed in one
// place so that they agree bit for bit: the area-function table (area_function.csv) and the core of report.json.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <vtrecon/cavity/reconstruct_frame.hpp>

namespace vtrecon {

// One row per grid plane. area_mm2 is the tract's own section (the polygon holding the seed, else the largest): the
// 1D area function acoustics reads. Separate side cavities in the plane (piriform fossae, ...) are side branches,
// not tract area; total_area_mm2 adds them. A leaked plane keeps its row with areas 0 and leaked = true.
struct AreaFunctionRow {
  double s_mm = 0, area_mm2 = 0, total_area_mm2 = 0;
  int polygons = 0;
  double perimeter_mm = 0;  // of the main polygon (outer + holes)
  bool leaked = false;
};

std::vector<AreaFunctionRow> area_function_rows(const std::vector<Section>& sections);

// "s_mm,area_mm2,total_area_mm2,polygons,perimeter_mm,leaked" and one line per row, 10 significant digits.
std::string area_function_csv(const std::vector<AreaFunctionRow>& rows);

// The frame's part of report.json: units, options, planes, leaked_planes, leaks (with 3D points), grid, warnings,
// loft diagnostics, loft_error (when set), shifted_planes, surface certification (when lofted), midline_estimate
// (auto_midline grids), times_s (total includes times.bvh). The tool adds the scene, ground truth and file lists.
nlohmann::json frame_report_json(const FrameResult& result, const ReconstructOptions& options);

}  // namespace vtrecon
