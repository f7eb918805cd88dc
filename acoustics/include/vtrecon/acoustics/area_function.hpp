#pragma once
// The area function of a tract: uniform tube segments from the glottis (index 0) to the lips, SI units.
#include <filesystem>
#include <string>
#include <vector>

#include <vtrecon/cavity/section.hpp>

namespace vtrecon::acoustics {

// SI (m, m^2), by the acoustics module's convention; the phantom's area function in mm is biomech's AreaFunctionMm.
struct AreaFunction {
  std::vector<double> length;     // m, one per segment, > 0
  std::vector<double> area;       // m^2, one per segment, > 0
  std::vector<double> perimeter;  // m, one per segment, or empty: a circular cross-section is assumed
  std::string source;             // where it came from (file name), for messages and reports
  int dropped_sections = 0;       // reconstruction rows flagged leaked = 1 and left out

  int size() const { return static_cast<int>(area.size()); }
  double total_length() const;    // m
  double volume() const;          // m^3
  // Perimeter of segment k: the stored one, else that of a circle of the same area.
  double perimeter_of(int k) const;
};

// Throws InputError (naming `source`, the row and the value) unless the function has at least two segments,
// finite positive lengths and areas, and perimeters (if given) that are finite, positive and one per segment.
void validate(const AreaFunction& af);

// Reads an area-function CSV. Two headers are recognised:
//  * `x_cm_from_glottis,area_cm2` (../shared/reference/areafunctions): each row is a segment whose centre is x;
//    segment boundaries are the midpoints between consecutive centres, the outer ones mirrored, so that uniform
//    tables (x = (k-0.5)dx) give segments of exactly dx starting at the glottis;
//  * columns `s_mm`, `area_mm2`, optionally `perimeter_mm` and `leaked`, others ignored (a reconstruction's
//    area_function.csv): each row samples the area at one slicing plane at distance s from the glottis; rows with
//    leaked != 0 (no area measured) are left out; see sections_to_area_function for the conversion.
// Throws InputError for an unreadable file, an unknown header, malformed numbers, non-increasing positions,
// areas <= 0 or not finite, fewer than two rows.
AreaFunction read_area_function_csv(const std::filesystem::path& file);

// Sections sampled at planes (s strictly increasing, mm; area mm^2; perimeter mm or empty) to tube segments:
// segment k is the cell of section k along the midline, from the midpoint with its predecessor to the midpoint
// with its successor, the first and last cells ending at the first and last plane (the inlet and outlet).
// The tract length is s_last - s_first and the volume is the trapezoid-rule volume of the sampled areas.
AreaFunction sections_to_area_function(const std::vector<double>& s_mm, const std::vector<double>& area_mm2,
                                       const std::vector<double>& perimeter_mm = {},
                                       const std::string& source = "sections");
// The same from the reconstruction's sections (Section::s, Section::area, summed polygon perimeters).
AreaFunction sections_to_area_function(const std::vector<Section>& sections);

// Resamples to n segments of equal length; each new area is the mean of the old piecewise-constant area over the
// new segment, so the volume and the length are preserved exactly. Perimeters are averaged the same way.
AreaFunction resample_area_function(const AreaFunction& af, int n);

// A uniform tube (tests, documentation): n >= 2 segments, total length (m), area (m^2).
AreaFunction uniform_tube(double length, double area, int n = 10);

}  // namespace vtrecon::acoustics
