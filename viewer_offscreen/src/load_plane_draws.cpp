#include <vtrecon/viewer_offscreen/load_plane_draws.hpp>

#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include <vtrecon/error.hpp>
#include <vtrecon/geom/plane_from_point_normal.hpp>

namespace vtrecon {
namespace {

using nlohmann::json;

Eigen::Vector3d vec3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw InputError(where + ": expected an array of 3 numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

json parse_file(const std::filesystem::path& file, const std::string& who) {
  std::ifstream in(file);
  if (!in) throw InputError(who + ": cannot open the file");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(who + ": not valid JSON: " + e.what());
  }
}

// Sets `v` to scale x p[key] when the plane has that key (a number > 0).
void read_size(const json& p, const char* key, double scale, const std::string& where, double& v) {
  if (!p.contains(key)) return;
  if (!p[key].is_number() || !(p[key].get<double>() > 0))
    throw InputError(where + "/" + key + ": expected a number > 0");
  v = scale * p[key].get<double>();
}

PlaneDraw plane_draw(const json& p, const std::string& where, double default_half) {
  if (!p.is_object()) throw InputError(where + ": expected an object");
  const char* okey = p.contains("origin_mm") ? "origin_mm" : "origin";
  if (!p.contains(okey) || !p.contains("normal"))
    throw InputError(where + ": expected fields \"origin\" (or \"origin_mm\") and \"normal\"");
  const Eigen::Vector3d o = vec3(p[okey], where + "/" + okey), n = vec3(p["normal"], where + "/normal");
  if (n.norm() < 1e-12) throw InputError(where + "/normal: zero vector");
  std::optional<Eigen::Vector3d> u;
  if (p.contains("u")) u = vec3(p["u"], where + "/u");
  PlaneDraw d;
  d.plane = plane_from_point_normal(o, n, u);
  d.half_u = d.half_v = default_half;
  read_size(p, "half_u_mm", 1.0, where, d.half_u);
  read_size(p, "half_v_mm", 1.0, where, d.half_v);
  read_size(p, "semi_u_mm", 1.25, where, d.half_u);
  read_size(p, "semi_v_mm", 1.25, where, d.half_v);
  return d;
}

}  // namespace

std::vector<PlaneDraw> load_plane_draws(const std::filesystem::path& file, const PlaneFileOptions& options,
                                        const std::string& referrer) {
  const std::string who = (referrer.empty() ? "" : referrer + " ") + file.string();
  if (options.step < 1) throw InputError(who + ": plane step " + std::to_string(options.step) + "; expected >= 1");
  const json j = parse_file(file, who);
  std::string key;
  const json* arr = &j;
  if (j.is_object() && j.contains("planes")) {
    arr = &j["planes"];
    key = "/planes";
  } else if (j.is_object() && j.contains("area_function")) {
    arr = &j["area_function"];
    key = "/area_function";
  }
  if (!arr->is_array())
    throw InputError(who + ": expected an array of planes, {\"planes\": [...]} or a phantom ground_truth.json");
  std::vector<PlaneDraw> out;
  for (std::size_t i = 0; i < arr->size(); i += static_cast<std::size_t>(options.step))
    out.push_back(plane_draw((*arr)[i], who + " " + key + "/" + std::to_string(i), options.default_half_mm));
  return out;
}

}  // namespace vtrecon
