#pragma once
// The content of sections.json: every section of a reconstruction with its units and the articulator names its
// edge labels refer to (docs/outputs.md).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <vtrecon/cavity/section.hpp>

namespace vtrecon {

// {"units": {"length": "mm", "area": "mm^2"}, "articulators": names, "sections": [to_json(section, names), ...]}
nlohmann::json sections_file_json(const std::vector<Section>& sections, const std::vector<std::string>& names);

}  // namespace vtrecon
