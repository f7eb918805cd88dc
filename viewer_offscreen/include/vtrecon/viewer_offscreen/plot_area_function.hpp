#pragma once
// The area function as a plot (cairo): cross-sectional area against distance from the glottis, with the ground
// truth as a second, dashed curve when there is one.
#include <span>
#include <string>
#include <vector>

#include <vtrecon/cavity/section.hpp>
#include <vtrecon/viewer_offscreen/image.hpp>

namespace vtrecon {

struct AreaCurve {
  std::vector<double> s_mm;      // distance along the midline from the glottis, increasing
  std::vector<double> area_mm2;  // same length
  std::string label;             // legend text
};

// s and area of each section, in order.
AreaCurve area_curve_from_sections(std::span<const Section> sections, const std::string& label = "reconstructed");

struct AreaPlotOptions {
  int width = 1000, height = 600;
  std::string title = "Area function";
  bool area_in_cm2 = true;  // y axis in cm^2 (the usual unit in speech science); s always in mm
};

// InputError for a curve whose arrays differ in length, hold non-finite values, or is empty.
Image plot_area_function(const AreaCurve& measured, const AreaCurve* reference = nullptr,
                         const AreaPlotOptions& options = {});

}  // namespace vtrecon
