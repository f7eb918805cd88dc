#pragma once
// The boolean stage shared by GB and CF (internal): validation of the seed against the window, the exact free
// component, and the translation of its outcome (region, leak, seed inside a solid) into a Section.
#include <string>
#include <vector>

#include <vtrecon/cavity/detect_boundary_gb.hpp>

#include "boundary/boundary_booleans.hpp"

namespace vtrecon::detail {

std::string point_text(const Point2& p);

// The closed chains grouped per articulator (even-odd over each articulator's chains).
std::vector<Solid> articulator_solids(const PlaneSlice& slice);

Section run_booleans(const PlaneSlice& slice, const Point2& seed, const BoundaryWindow& window, int window_segments,
                     const std::vector<Solid>& solids, const std::string& method, std::string notes);

}  // namespace vtrecon::detail
