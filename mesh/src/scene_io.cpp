#include <vtrecon/mesh/scene_io.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <vtrecon/mesh/write_file_atomic.hpp>
#include <vtrecon/error.hpp>
#include <vtrecon/mesh/fem_io.hpp>
#include <vtrecon/mesh/io.hpp>

namespace vtrecon {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kRoleList =
    "tongue, mandible, maxilla, hard_palate, velum, pharynx, larynx, epiglottis, lips, face, cheeks, teeth, hyoid, "
    "other";

// Validation context: every message names the scene file and the JSON path of the offending value.
class Validator {
 public:
  explicit Validator(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& found, const std::string& expected) const {
    throw InputError(file_.string() + ": " + (path.empty() ? "/" : path) + ": found " + found + ", expected " +
                     expected);
  }

  static std::string show(const json& j) {
    std::string s = j.dump();
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return std::string(j.type_name()) + " " + s;
  }

  void require_object(const json& j, const std::string& path, const std::set<std::string>& allowed) const {
    if (!j.is_object()) fail(path, show(j), "an object");
    for (const auto& [key, value] : j.items())
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(path + "/" + key, "unknown key \"" + key + "\"", "one of " + list);
      }
  }

  std::string string_at(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, show(j), "a string");
    return j.get<std::string>();
  }

  double number_at(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, show(j), "a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, show(j), "a finite number");
    return v;
  }

  Eigen::Vector3d point_at(const json& j, const std::string& path, double scale) const {
    if (!j.is_array() || j.size() != 3) fail(path, show(j), "an array of 3 numbers [x, y, z]");
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = number_at(j[k], path + "/" + std::to_string(k)) * scale;
    return p;
  }

  Units units_at(const json& j, const std::string& path) const {
    const std::string u = string_at(j, path);
    if (u == "mm") return Units::mm;
    if (u == "cm") return Units::cm;
    if (u == "m") return Units::m;
    fail(path, "\"" + u + "\"", "one of mm, cm, m");
  }

  Eigen::Matrix4d transform_at(const json& j, const std::string& path) const {
    const char* shape = "a 4x4 array of rows [[r00, r01, r02, tx], ..., [0, 0, 0, 1]]";
    if (!j.is_array() || j.size() != 4) fail(path, show(j), shape);
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r) {
      const std::string rp = path + "/" + std::to_string(r);
      if (!j[r].is_array() || j[r].size() != 4) fail(rp, show(j[r]), "a row of 4 numbers");
      for (int c = 0; c < 4; ++c) T(r, c) = number_at(j[r][c], rp + "/" + std::to_string(c));
    }
    if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
      fail(path + "/3", show(j[3]), "[0, 0, 0, 1] (a rigid transform)");
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (err > 1e-6 || R.determinant() <= 0) {
      std::ostringstream s;
      s << "a rotation part with R^T R - I off by " << err << " and det " << R.determinant();
      fail(path, s.str(), "a rigid transform (orthonormal rotation, det +1, translation in mm)");
    }
    return T;
  }

  const fs::path& file() const { return file_; }

 private:
  fs::path file_;
};

// JSON allows an object to repeat a key and nlohmann keeps the last value: a scene edited by hand would then
// silently lose the first. The parser callback tracks the keys of every open object and rejects a repeat, naming
// its JSON path.
class DuplicateKeys {
 public:
  explicit DuplicateKeys(const fs::path& file) : file_(file) {}
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    switch (event) {
      case E::object_start: frames_.push_back({true, {}, {}, 0}); break;
      case E::array_start: frames_.push_back({false, {}, {}, 0}); break;
      case E::object_end:
      case E::array_end:
        if (!frames_.empty()) frames_.pop_back();
        next_element();
        break;
      case E::key: {
        const std::string key = parsed.get<std::string>();
        if (!frames_.empty() && !frames_.back().keys.insert(key).second)
          throw InputError(file_.string() + ": " + path() + "/" + key + ": found the key \"" + key +
                           "\" a second time in the same object, expected each key once");
        if (!frames_.empty()) frames_.back().key = key;
        break;
      }
      case E::value: next_element(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;
    size_t index;
  };
  void next_element() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) p += "/" + (f.object ? f.key : std::to_string(f.index));
    if (!frames_.empty() && frames_.back().object) p.resize(p.size() - frames_.back().key.size() - 1);
    return p;
  }
  fs::path file_;
  std::vector<Frame> frames_;
};

// The scene file's JSON; InputError naming the line and column of a syntax error, or a repeated key.
json read_scene_json(const fs::path& json_file) {
  std::error_code ec;
  if (!fs::exists(json_file, ec)) throw InputError(json_file.string() + ": no such file");
  if (fs::is_directory(json_file, ec)) throw InputError(json_file.string() + ": is a directory, expected a scene file");
  std::ifstream in(json_file, std::ios::binary);
  if (!in) throw InputError(json_file.string() + ": cannot open for reading");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  try {
    return json::parse(text, DuplicateKeys(json_file));
  } catch (const json::parse_error& e) {
    // Line and column are what an editor shows; the library's byte offset is not.
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    const auto p = what.find("parse error");
    throw InputError(json_file.string() + ": not valid JSON at line " + std::to_string(line) + ", column " +
                     std::to_string(col) + ": " + (p == std::string::npos ? what : what.substr(p)));
  } catch (const json::exception& e) {
    // Numbers beyond double range (1e400) are out_of_range, not parse errors.
    throw InputError(json_file.string() + ": not valid JSON: " + e.what());
  }
}

// The top-level keys, version, name and description.
void check_scene_header(const Validator& v, const json& root) {
  v.require_object(root, "",
                   {"$schema", "version", "name", "description", "articulators", "landmarks", "reconstruction"});
  if (root.contains("version")) {
    const json& ver = root["version"];
    if (!ver.is_number_integer() || ver.get<long long>() != 1) v.fail("/version", Validator::show(ver), "1");
  }
  if (root.contains("name")) v.string_at(root["name"], "/name");
  if (root.contains("description")) v.string_at(root["description"], "/description");
}

// Articulator `a` at JSON path `p`, its file relative to `base`; its mesh loaded when load_meshes. `names` maps each
// name used so far to the path of its first use (names are unique).
Articulator parse_articulator(const Validator& v, const json& a, const std::string& p, const fs::path& base,
                              bool load_meshes, std::map<std::string, std::string>& names) {
  v.require_object(a, p, {"name", "role", "file", "units", "transform", "weld_tolerance_mm", "description"});
  for (const char* key : {"name", "role", "file"})
    if (!a.contains(key)) v.fail(p + "/" + key, "nothing", std::string("a string (\"") + key + "\" is required)");
  Articulator art;
  art.name = v.string_at(a["name"], p + "/name");
  if (art.name.empty() || art.name.find_first_not_of(" \t") == std::string::npos)
    v.fail(p + "/name", "an empty name", "a non-empty name");
  if (auto [it, fresh] = names.try_emplace(art.name, p + "/name"); !fresh)
    v.fail(p + "/name", "\"" + art.name + "\" (already used at " + it->second + ")", "a unique articulator name");
  const std::string role = v.string_at(a["role"], p + "/role");
  const auto r = role_from_name(role);
  if (!r) v.fail(p + "/role", "\"" + role + "\"", std::string("one of ") + kRoleList);
  art.role = *r;
  const std::string file = v.string_at(a["file"], p + "/file");
  if (file.empty()) v.fail(p + "/file", "an empty path", "a mesh file path relative to the scene file");
  art.file = fs::path(file).is_absolute() ? fs::path(file) : (base / file).lexically_normal();
  if (a.contains("units")) art.units = v.units_at(a["units"], p + "/units");
  if (a.contains("transform")) art.transform = v.transform_at(a["transform"], p + "/transform");
  double weld = 0;
  if (a.contains("weld_tolerance_mm")) {
    weld = v.number_at(a["weld_tolerance_mm"], p + "/weld_tolerance_mm");
    if (weld < 0) v.fail(p + "/weld_tolerance_mm", Validator::show(a["weld_tolerance_mm"]), "a number >= 0");
  }
  if (a.contains("description")) v.string_at(a["description"], p + "/description");
  if (load_meshes) {
    LoadOptions lo;
    lo.units = art.units;
    lo.transform = art.transform;
    lo.weld_tolerance_mm = weld;
    try {
      // FEM models (ArtiSynth tongues, TetGen palates) enter a scene as their outer surface.
      art.mesh = art.file.extension() == ".node" ? load_fem_surface(art.file, lo) : load_mesh(art.file, lo);
    } catch (const InputError& e) {
      throw InputError(v.file().string() + ": " + p + "/file (articulator \"" + art.name + "\"): " + e.what());
    }
    art.mesh.name = art.name;
  }
  return art;
}

// /landmarks: glottis and lips (required, distinct), the optional midline, in /landmarks/units (default mm).
Landmarks parse_landmarks(const Validator& v, const json& root) {
  if (!root.contains("landmarks")) v.fail("/landmarks", "nothing", "an object with glottis and lips (required)");
  const json& lm = root["landmarks"];
  v.require_object(lm, "/landmarks", {"units", "glottis", "lips", "midline"});
  const double s = lm.contains("units") ? units_to_mm(v.units_at(lm["units"], "/landmarks/units")) : 1.0;
  for (const char* key : {"glottis", "lips"})
    if (!lm.contains(key)) v.fail(std::string("/landmarks/") + key, "nothing", "a point [x, y, z] (required)");
  Landmarks l;
  l.glottis = v.point_at(lm["glottis"], "/landmarks/glottis", s);
  l.lips = v.point_at(lm["lips"], "/landmarks/lips", s);
  if ((l.glottis - l.lips).norm() < 1e-9)
    v.fail("/landmarks/lips", "the same point as /landmarks/glottis", "distinct glottis and lips points");
  if (lm.contains("midline")) {
    const json& ml = lm["midline"];
    if (!ml.is_array() || ml.size() == 1)
      v.fail("/landmarks/midline", Validator::show(ml), "an array of at least 2 points [x, y, z] (glottis to lips)");
    for (size_t i = 0; i < ml.size(); ++i)
      l.midline.push_back(v.point_at(ml[i], "/landmarks/midline/" + std::to_string(i), s));
  }
  return l;
}

Scene parse_scene(const fs::path& json_file, bool load_meshes) {
  const json root = read_scene_json(json_file);
  const Validator v(json_file);
  check_scene_header(v, root);

  Scene scene;
  scene.source = json_file;
  const fs::path base = json_file.parent_path();
  if (!root.contains("articulators")) v.fail("/articulators", "nothing", "an array of articulators (required)");
  const json& arts = root["articulators"];
  if (!arts.is_array() || arts.empty()) v.fail("/articulators", Validator::show(arts), "a non-empty array");
  std::map<std::string, std::string> names;  // name -> JSON path of its first use
  for (size_t i = 0; i < arts.size(); ++i)
    scene.articulators.push_back(
        parse_articulator(v, arts[i], "/articulators/" + std::to_string(i), base, load_meshes, names));

  scene.landmarks = parse_landmarks(v, root);
  if (root.contains("reconstruction")) {
    if (!root["reconstruction"].is_object())
      v.fail("/reconstruction", Validator::show(root["reconstruction"]), "an object of parameters");
    scene.reconstruction = root["reconstruction"];
  }
  return scene;
}

json point_json(const Eigen::Vector3d& p) { return json::array({p.x(), p.y(), p.z()}); }

}  // namespace

// Validation reads every value through checked accessors; a json::exception escaping one is still bad input.
static Scene parse_scene_checked(const fs::path& json_file, bool load_meshes) {
  try {
    return parse_scene(json_file, load_meshes);
  } catch (const json::exception& e) {
    throw InputError(json_file.string() + ": " + e.what());
  }
}

Scene load_scene(const fs::path& json_file) { return parse_scene_checked(json_file, true); }

Scene read_scene_description(const fs::path& json_file) { return parse_scene_checked(json_file, false); }

json scene_to_json(const Scene& scene, const fs::path& base_dir) {
  json root = json::object();
  root["version"] = 1;
  json arts = json::array();
  const fs::path base = fs::absolute(base_dir).lexically_normal();
  for (const Articulator& a : scene.articulators) {
    json j;
    j["name"] = a.name;
    j["role"] = role_name(a.role);
    const fs::path abs = fs::absolute(a.file).lexically_normal();
    fs::path rel = abs.lexically_relative(base);
    j["file"] = (rel.empty() ? abs : rel).generic_string();
    j["units"] = a.units == Units::mm ? "mm" : a.units == Units::cm ? "cm" : "m";
    if (!a.transform.isIdentity(0.0)) {
      json t = json::array();
      for (int r = 0; r < 4; ++r) t.push_back(json::array({a.transform(r, 0), a.transform(r, 1), a.transform(r, 2),
                                                           a.transform(r, 3)}));
      j["transform"] = t;
    }
    arts.push_back(j);
  }
  root["articulators"] = arts;
  json lm;
  lm["units"] = "mm";
  lm["glottis"] = point_json(scene.landmarks.glottis);
  lm["lips"] = point_json(scene.landmarks.lips);
  if (!scene.landmarks.midline.empty()) {
    json ml = json::array();
    for (const auto& p : scene.landmarks.midline) ml.push_back(point_json(p));
    lm["midline"] = ml;
  }
  root["landmarks"] = lm;
  root["reconstruction"] = scene.reconstruction.is_object() ? scene.reconstruction : json::object();
  return root;
}

void save_scene(const Scene& scene, const fs::path& json_file) {
  const fs::path dir = json_file.parent_path().empty() ? fs::path(".") : json_file.parent_path();
  const std::string text = scene_to_json(scene, dir).dump(2) + "\n";
  write_file_atomic(json_file, [&](std::ostream& out) { out << text; }, false);
}

}  // namespace vtrecon
