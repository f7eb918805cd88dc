#include <vtrecon/cavity/load_ground_truth.hpp>

#include <fstream>
#include <nlohmann/json.hpp>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>

namespace vtrecon {

TriMesh load_ground_truth_cavity(const std::filesystem::path& gt, const std::string& referrer) {
  std::ifstream in(gt);
  if (!in) throw InputError(referrer + ": cannot read " + gt.string());
  nlohmann::json g;
  try {
    in >> g;
    LoadOptions lo;
    const std::string units = g.at("files").value("mesh_units", "mm");
    lo.units = units == "m" ? Units::m : units == "cm" ? Units::cm : Units::mm;
    return load_mesh(gt.parent_path() / g.at("files").at("cavity").get<std::string>(), lo);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(gt.string() + ": expected /files/cavity (the ground-truth cavity mesh): " + e.what());
  }
}

}  // namespace vtrecon
