#include <vtrecon/mesh/sequence_io.hpp>

#include <Eigen/LU>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <vtrecon/error.hpp>
#include <vtrecon/mesh/io.hpp>
#include <vtrecon/mesh/scene_io.hpp>
#include <vtrecon/mesh/write_file_atomic.hpp>

namespace vtrecon {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Check {
  fs::path file;
  [[noreturn]] void fail(const std::string& path, const json& found, const std::string& expected) const {
    std::string s = found.dump();
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    throw InputError(file.string() + ": " + path + ": found " + found.type_name() + " " + s + ", expected " +
                     expected);
  }
  void keys(const json& j, const std::string& path, const std::set<std::string>& allowed) const {
    if (!j.is_object()) fail(path, j, "an object");
    for (const auto& [k, v] : j.items())
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(path + "/" + k, json(k), "one of the keys " + list);
      }
  }
  fs::path path_at(const json& j, const std::string& path) const {
    if (!j.is_string() || j.get<std::string>().empty()) fail(path, j, "a non-empty file path");
    const fs::path p = j.get<std::string>();
    return p.is_absolute() ? p : (file.parent_path() / p).lexically_normal();
  }
  Eigen::Matrix4d transform_at(const json& j, const std::string& path) const {
    Eigen::Matrix4d T;
    if (!j.is_array() || j.size() != 4) fail(path, j, "a 4x4 array of rows (rigid transform, mm)");
    for (int r = 0; r < 4; ++r) {
      if (!j[r].is_array() || j[r].size() != 4) fail(path + "/" + std::to_string(r), j[r], "a row of 4 numbers");
      for (int c = 0; c < 4; ++c) {
        const json& x = j[r][c];
        if (!x.is_number() || !std::isfinite(x.get<double>()))
          fail(path + "/" + std::to_string(r) + "/" + std::to_string(c), x, "a finite number");
        T(r, c) = x.get<double>();
      }
    }
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9 ||
        (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() <= 0)
      fail(path, j, "a rigid transform (orthonormal rotation with det +1, last row [0, 0, 0, 1])");
    return T;
  }
};

json read_json(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file.string() + ": no such file (expected a sequence JSON)");
  std::ifstream in(file, std::ios::binary);
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
}

SequenceFrameSpec read_frame(const Check& c, const json& f, const std::string& p, bool has_base) {
  c.keys(f, p, {"time_s", "scene", "meshes", "transforms"});
  SequenceFrameSpec s;
  if (!f.contains("time_s") || !f["time_s"].is_number() || !std::isfinite(f["time_s"].get<double>()))
    c.fail(p + "/time_s", f.value("time_s", json()), "the frame's time in seconds (a finite number, required)");
  s.time_s = f["time_s"].get<double>();
  if (f.contains("scene")) s.scene = c.path_at(f["scene"], p + "/scene");
  if (!f.contains("scene") && !has_base)
    c.fail(p, f, "a \"scene\" file, or a top-level \"base_scene\" the frame modifies");
  for (const char* key : {"meshes", "transforms"}) {
    if (!f.contains(key)) continue;
    if (f.contains("scene")) c.fail(p + "/" + key, f[key], "no \"" + std::string(key) + "\" beside \"scene\"");
    if (!f[key].is_object()) c.fail(p + "/" + key, f[key], "an object keyed by articulator name");
  }
  if (f.contains("meshes"))
    for (const auto& [name, v] : f["meshes"].items()) s.meshes[name] = c.path_at(v, p + "/meshes/" + name);
  if (f.contains("transforms"))
    for (const auto& [name, v] : f["transforms"].items())
      s.transforms[name] = c.transform_at(v, p + "/transforms/" + name);
  return s;
}

json transform_json(const Eigen::Matrix4d& T) {
  json t = json::array();
  for (int r = 0; r < 4; ++r) t.push_back(json::array({T(r, 0), T(r, 1), T(r, 2), T(r, 3)}));
  return t;
}

std::string relative_to(const fs::path& p, const fs::path& dir) {
  const fs::path abs = fs::absolute(p).lexically_normal();
  const fs::path rel = abs.lexically_relative(fs::absolute(dir).lexically_normal());
  return (rel.empty() ? abs : rel).generic_string();
}

// Weld tolerance of each articulator of a scene file (not kept in Scene): replacement meshes are welded alike.
std::map<std::string, double> weld_tolerances(const fs::path& scene_file) {
  std::map<std::string, double> w;
  const json j = read_json(scene_file);
  if (j.contains("articulators") && j["articulators"].is_array())
    for (const json& a : j["articulators"])
      if (a.is_object() && a.contains("name") && a["name"].is_string())
        w[a["name"].get<std::string>()] = a.value("weld_tolerance_mm", 0.0);
  return w;
}

void apply_overrides(Scene& scene, const SequenceDescription& seq, const SequenceFrameSpec& f, int k) {
  const std::map<std::string, double> weld =
      f.meshes.empty() && f.transforms.empty() ? std::map<std::string, double>{} : weld_tolerances(seq.base_scene);
  std::set<std::string> used;
  for (Articulator& a : scene.articulators) {
    const auto m = f.meshes.find(a.name);
    const auto t = f.transforms.find(a.name);
    if (m == f.meshes.end() && t == f.transforms.end()) continue;
    used.insert(a.name);
    if (m != f.meshes.end()) a.file = m->second;
    if (t != f.transforms.end()) a.transform = t->second;
    LoadOptions lo;
    lo.units = a.units;
    lo.transform = a.transform;
    lo.weld_tolerance_mm = weld.count(a.name) ? weld.at(a.name) : 0.0;
    try {
      a.mesh = load_mesh(a.file, lo);
    } catch (const InputError& e) {
      throw InputError(seq.source.string() + ": /frames/" + std::to_string(k) + " (articulator \"" + a.name +
                       "\"): " + e.what());
    }
    a.mesh.name = a.name;
  }
  auto missing = [&](const std::string& name, const char* key) {
    if (!used.count(name))
      throw InputError(seq.source.string() + ": /frames/" + std::to_string(k) + "/" + key + "/" + name +
                       ": found an articulator name the base scene " + seq.base_scene.string() +
                       " does not have, expected one of its articulators");
  };
  for (const auto& [name, p] : f.meshes) missing(name, "meshes");
  for (const auto& [name, T] : f.transforms) missing(name, "transforms");
}

}  // namespace

SequenceDescription read_sequence(const fs::path& json_file) {
  const json root = read_json(json_file);
  const Check c{json_file};
  c.keys(root, "", {"$schema", "version", "name", "description", "base_scene", "reconstruction", "frames"});
  if (root.contains("version") && root["version"] != 1) c.fail("/version", root["version"], "1");
  SequenceDescription s;
  s.source = json_file;
  if (root.contains("name")) {
    if (!root["name"].is_string()) c.fail("/name", root["name"], "a string");
    s.name = root["name"].get<std::string>();
  }
  if (root.contains("base_scene")) s.base_scene = c.path_at(root["base_scene"], "/base_scene");
  if (root.contains("reconstruction")) {
    if (!root["reconstruction"].is_object()) c.fail("/reconstruction", root["reconstruction"], "an object");
    s.reconstruction = root["reconstruction"];
  }
  if (!root.contains("frames") || !root["frames"].is_array() || root["frames"].empty())
    c.fail("/frames", root.value("frames", json()), "a non-empty array of frames (required)");
  const json& frames = root["frames"];
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string p = "/frames/" + std::to_string(i);
    s.frames.push_back(read_frame(c, frames[i], p, !s.base_scene.empty()));
    if (i > 0 && !(s.frames[i].time_s > s.frames[i - 1].time_s))
      c.fail(p + "/time_s", frames[i]["time_s"],
             "a time later than the previous frame's " + std::to_string(s.frames[i - 1].time_s) + " s");
  }
  return s;
}

Scene load_sequence_frame(const SequenceDescription& seq, int k) {
  if (k < 0 || k >= static_cast<int>(seq.frames.size()))
    throw InputError(seq.source.string() + ": frame " + std::to_string(k) + " requested, the sequence has " +
                     std::to_string(seq.frames.size()) + " frames");
  const SequenceFrameSpec& f = seq.frames[static_cast<size_t>(k)];
  Scene scene;
  try {
    scene = load_scene(f.scene.empty() ? seq.base_scene : f.scene);
  } catch (const InputError& e) {
    throw InputError(seq.source.string() + ": /frames/" + std::to_string(k) + ": " + e.what());
  }
  apply_overrides(scene, seq, f, k);
  if (!seq.reconstruction.empty()) scene.reconstruction.merge_patch(seq.reconstruction);
  return scene;
}

void save_sequence(const SequenceDescription& seq, const fs::path& json_file) {
  const fs::path dir = json_file.parent_path().empty() ? fs::path(".") : json_file.parent_path();
  json root = {{"version", 1}};
  if (!seq.name.empty()) root["name"] = seq.name;
  if (!seq.base_scene.empty()) root["base_scene"] = relative_to(seq.base_scene, dir);
  if (!seq.reconstruction.empty()) root["reconstruction"] = seq.reconstruction;
  json frames = json::array();
  for (const SequenceFrameSpec& f : seq.frames) {
    json j = {{"time_s", f.time_s}};
    if (!f.scene.empty()) j["scene"] = relative_to(f.scene, dir);
    for (const auto& [name, p] : f.meshes) j["meshes"][name] = relative_to(p, dir);
    for (const auto& [name, T] : f.transforms) j["transforms"][name] = transform_json(T);
    frames.push_back(j);
  }
  root["frames"] = frames;
  const std::string text = root.dump(2) + "\n";
  write_file_atomic(json_file, [&](std::ostream& out) { out << text; });
}

}  // namespace vtrecon
