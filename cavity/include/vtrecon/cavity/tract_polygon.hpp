#pragma once
// Which polygon of a section is the tract's own: the rule behind the 1D area function (area_function.csv) and the
// seeding of the next plane.
#include <vtrecon/cavity/section.hpp>

namespace vtrecon {

// The polygon holding the section's seed (the first such), else the largest; nullptr when the section has none
// (a leaked plane). Separate side cavities in the plane (piriform fossae, ...) are side branches, not tract area.
const SectionPolygon* tract_polygon(const Section& section);

}  // namespace vtrecon
