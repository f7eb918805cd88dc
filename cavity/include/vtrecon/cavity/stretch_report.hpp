#pragma once
// The report.json record of one stretch of a reconstruction (FrameResult::stretches), and of its comparison with a
// reference surface. Key names are part of the report.json contract (docs/outputs.md).
#include <cstddef>
#include <nlohmann/json.hpp>

#include <vtrecon/cavity/find_stretches.hpp>
#include <vtrecon/cavity/reconstruct_frame.hpp>

namespace vtrecon {

// index, first_plane, last_plane, planes, s_begin_mm, s_end_mm (mm), longest, certified; loft_error when the loft
// failed; trimmed_from {first_plane, last_plane, problem} when the run was shortened to pass certification;
// surface (the certification report) when it was certified or tried. The caller adds the file it wrote and the
// comparisons with the truth ("vs_truth": to_json(StretchComparison), "volume": compare_stretch_volume.hpp).
nlohmann::json stretch_report_json(const Stretch& stretch, std::size_t index, bool longest);

// reference_faces_in_range, stretch_to_reference and reference_to_stretch, each distance as
// {samples, mean_mm, rms_mm, p95_mm, max_mm}.
nlohmann::json to_json(const StretchComparison& comparison);

}  // namespace vtrecon
