#pragma once
// Sections as JSON (sections.json of a reconstruction): plane, seed, polygons in 2D and 3D with per-edge labels,
// area, perimeter, centroid and diagnostics. Lengths in mm, areas in mm^2; the field names say so.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <vtrecon/cavity/section.hpp>

namespace vtrecon {

// `articulator_names[k]` names edge label k (labels kBridgeEdge/kWindowEdge are written as "bridge"/"window").
nlohmann::json to_json(const Section& section, const std::vector<std::string>& articulator_names);
// Reads what to_json wrote (2D polygons and labels; the 3D copies are ignored). Throws InputError naming `where`.
Section section_from_json(const nlohmann::json& j, const std::vector<std::string>& articulator_names,
                          const std::string& where);

}  // namespace vtrecon
