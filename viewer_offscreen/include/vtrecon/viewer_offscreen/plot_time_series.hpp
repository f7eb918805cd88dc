#pragma once
// Plots of a moving tract over time (cairo): the area function as a heat map (time across, distance from the
// glottis up, colour = area) and formant tracks (frequency against time, one line per formant).
#include <string>
#include <vector>

#include <vtrecon/viewer_offscreen/image.hpp>

namespace vtrecon {

// One column per frame: the frame's time and its area function (s increasing). A failed frame has empty s/area
// and is drawn as a grey column.
struct AreaOverTime {
  std::vector<double> time_s;
  std::vector<std::vector<double>> s_mm, area_mm2;
};

struct TimeSeriesPlotOptions {
  int width = 1000, height = 600;  // pixels
  std::string title;
};

// InputError for mismatched lengths, no frames or non-finite values.
Image plot_area_heat_map(const AreaOverTime& data, const TimeSeriesPlotOptions& options = {});

// tracks[k][i]: formant k+1 of frame i in Hz (NaN: none). InputError for mismatched lengths or no frames.
Image plot_formant_tracks(const std::vector<double>& time_s, const std::vector<std::vector<double>>& tracks,
                          const TimeSeriesPlotOptions& options = {});

}  // namespace vtrecon
