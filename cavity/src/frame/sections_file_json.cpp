#include <vtrecon/cavity/sections_file_json.hpp>

#include <vtrecon/cavity/section_json.hpp>

namespace vtrecon {

nlohmann::json sections_file_json(const std::vector<Section>& sections, const std::vector<std::string>& names) {
  nlohmann::json list = nlohmann::json::array();
  for (const Section& s : sections) list.push_back(to_json(s, names));
  return nlohmann::json{{"units", {{"length", "mm"}, {"area", "mm^2"}}}, {"articulators", names}, {"sections", list}};
}

}  // namespace vtrecon
