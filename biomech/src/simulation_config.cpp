#include <vtrecon/biomech/simulation_config.hpp>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <vtrecon/error.hpp>

namespace vtrecon {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A small JSON walker that only tracks where each value starts (line) and its pointer.
struct LineFinder {
  const std::string& s;
  const std::string& target;
  size_t i = 0;
  int line = 1, found = 0;

  void ws() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) line += s[i++] == '\n';
  }
  std::string string_token() {
    std::string out;
    ++i;  // opening quote
    while (i < s.size() && s[i] != '"') {
      if (s[i] == '\\' && i + 1 < s.size()) ++i;
      line += s[i] == '\n';
      out += s[i++];
    }
    ++i;
    return out;
  }
  void value(const std::string& path) {
    ws();
    if (i >= s.size() || found) return;
    if (path == target) {
      found = line;
      return;
    }
    if (s[i] == '{' || s[i] == '[') {
      const bool obj = s[i] == '{';
      const char close = obj ? '}' : ']';
      ++i;
      for (int index = 0;; ++index) {
        ws();
        if (i >= s.size() || s[i] == close || found) break;
        std::string key = std::to_string(index);
        if (obj) {
          key = string_token();
          ws();
          ++i;  // ':'
        }
        value(path + "/" + key);
        ws();
        if (i < s.size() && s[i] == ',') ++i;
      }
      ++i;
    } else if (s[i] == '"') {
      string_token();
    } else {
      while (i < s.size() && s[i] != ',' && s[i] != '}' && s[i] != ']' && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    }
  }
};

struct Ctx {
  fs::path file;
  std::string text;
  [[noreturn]] void fail(const std::string& pointer, const std::string& what) const {
    const int line = json_line_of(text, pointer);
    throw InputError(file.string() + (line > 0 ? ":" + std::to_string(line) : "") + ": " + pointer + ": " + what);
  }
  double number(const json& j, const std::string& p, double lo, double hi, const std::string& expected) const {
    if (!j.is_number()) fail(p, "found " + j.dump() + ", expected " + expected);
    const double v = j.get<double>();
    if (!(v >= lo && v <= hi)) fail(p, "found " + j.dump() + ", expected " + expected);
    return v;
  }
  void keys(const json& j, const std::string& p, const std::set<std::string>& allowed) const {
    if (!j.is_object()) fail(p.empty() ? "/" : p, "found " + std::string(j.type_name()) + ", expected an object");
    for (const auto& [k, v] : j.items())
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(p + "/" + k, "unknown key \"" + k + "\", expected one of " + list);
      }
  }
};

std::map<std::string, double> read_activations(const Ctx& c, const json& j, const std::string& p) {
  std::map<std::string, double> out;
  if (j.contains("preset")) {
    if (!j["preset"].is_string()) c.fail(p + "/preset", "found " + j["preset"].dump() + ", expected a preset name");
    try {
      out = activation_preset(j["preset"].get<std::string>());
    } catch (const InputError& e) {
      c.fail(p + "/preset", e.what());
    }
  }
  if (j.contains("muscles")) {
    const std::string mp = p + "/muscles";
    if (!j["muscles"].is_object()) c.fail(mp, "found " + j["muscles"].dump() + ", expected an object {\"GGP\": 0.5}");
    for (const auto& [name, v] : j["muscles"].items())
      out[name] = c.number(v, mp + "/" + name, 0, 1, "an activation in 0..1");
  }
  return out;
}

void read_options(const Ctx& c, const json& j, TongueSimulationOptions& o) {
  if (j.contains("material")) {
    const json& m = j["material"];
    c.keys(m, "/material", {"c10_Pa", "c20_Pa", "bulk_Pa", "max_stiffening"});
    const double inf = 1e300;
    if (m.contains("c10_Pa")) o.material.c10 = 1e-6 * c.number(m["c10_Pa"], "/material/c10_Pa", 0, inf, "a stress >= 0 Pa");
    if (m.contains("c20_Pa")) o.material.c20 = 1e-6 * c.number(m["c20_Pa"], "/material/c20_Pa", 0, inf, "a stress >= 0 Pa");
    if (m.contains("bulk_Pa")) o.material.bulk = 1e-6 * c.number(m["bulk_Pa"], "/material/bulk_Pa", 1e-300, inf, "a modulus > 0 Pa");
    if (m.contains("max_stiffening")) o.max_stiffening = c.number(m["max_stiffening"], "/material/max_stiffening", 1, inf, "a factor >= 1");
  }
  if (j.contains("contact")) {
    const json& k = j["contact"];
    c.keys(k, "/contact", {"enabled", "stiffness_N_per_mm"});
    if (k.contains("enabled")) {
      if (!k["enabled"].is_boolean()) c.fail("/contact/enabled", "found " + k["enabled"].dump() + ", expected true or false");
      o.contact = k["enabled"].get<bool>();
    }
    if (k.contains("stiffness_N_per_mm"))
      o.contact_stiffness = c.number(k["stiffness_N_per_mm"], "/contact/stiffness_N_per_mm", 1e-300, 1e300, "a stiffness > 0 N/mm");
  }
}

}  // namespace

int json_line_of(const std::string& text, const std::string& pointer) {
  LineFinder f{text, pointer};
  f.value("");
  return f.found;
}

std::map<std::string, double> activation_preset(const std::string& name) {
  if (name == "/i/" || name == "i") return {{"GGP", 1.0}, {"SL", 0.3}};
  if (name == "/a/" || name == "a") return {{"HG", 0.7}, {"GGA", 0.7}};
  if (name == "rest") return {};
  throw InputError("unknown preset \"" + name + "\", expected /i/, /a/ or rest");
}

SimulationConfig read_simulation_config(const fs::path& file) {
  Ctx c;
  c.file = file;
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": no such file or not readable");
  std::stringstream ss;
  ss << in.rdbuf();
  c.text = ss.str();
  json j;
  try {
    j = json::parse(c.text);
  } catch (const json::parse_error& e) {
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
  c.keys(j, "", {"fem_dir", "scene", "jaw_deg", "preset", "muscles", "keyframes", "material", "contact", "description"});
  SimulationConfig cfg;
  cfg.file = file;
  const fs::path base = file.parent_path();
  for (const char* k : {"fem_dir", "scene"}) {
    if (!j.contains(k) || !j[k].is_string()) c.fail(std::string("/") + k, "missing or not a string, expected a path");
  }
  cfg.fem_dir = base / j["fem_dir"].get<std::string>();
  cfg.scene = base / j["scene"].get<std::string>();
  const double jaw = j.contains("jaw_deg") ? c.number(j["jaw_deg"], "/jaw_deg", -10, 45, "an opening angle in -10..45 degrees") : 0.0;
  read_options(c, j, cfg.options);
  if (j.contains("keyframes")) {
    if (!j["keyframes"].is_array() || j["keyframes"].empty()) c.fail("/keyframes", "expected a non-empty array of keyframes");
    for (size_t i = 0; i < j["keyframes"].size(); ++i) {
      const json& k = j["keyframes"][i];
      const std::string p = "/keyframes/" + std::to_string(i);
      c.keys(k, p, {"time_s", "preset", "muscles", "jaw_deg"});
      Keyframe kf;
      kf.json_path = p;
      if (!k.contains("time_s")) c.fail(p, "missing time_s, expected a time in seconds");
      kf.time_s = c.number(k["time_s"], p + "/time_s", -1e300, 1e300, "a time in seconds");
      if (!cfg.keyframes.empty() && kf.time_s <= cfg.keyframes.back().time_s)
        c.fail(p + "/time_s", "found " + k["time_s"].dump() + ", expected a time after the previous keyframe's");
      kf.jaw_deg = k.contains("jaw_deg") ? c.number(k["jaw_deg"], p + "/jaw_deg", -10, 45, "an opening angle in -10..45 degrees") : jaw;
      kf.muscles = read_activations(c, k, p);
      cfg.keyframes.push_back(std::move(kf));
    }
  } else {
    Keyframe rest;
    rest.json_path = "/";
    Keyframe target;
    target.time_s = 1;
    target.jaw_deg = jaw;
    target.json_path = "";
    target.muscles = read_activations(c, j, "");
    cfg.keyframes = {rest, target};
  }
  return cfg;
}

TongueState resolve_keyframe(const SimulationConfig& cfg, const Keyframe& k, const TongueModel& model) {
  TongueState s;
  s.activation.assign(model.muscles.size(), 0.0);
  s.jaw_deg = k.jaw_deg;
  std::string text;
  {
    std::ifstream in(cfg.file);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  // Groups first, then sides, so "GGP": 1, "GGP_L": 0.5 means what it says whatever the key order.
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& [name, a] : k.muscles) {
      bool matched = false;
      const bool side = name.ends_with("_L") || name.ends_with("_R");
      for (size_t m = 0; m < model.muscles.size(); ++m) {
        const bool hit = model.muscles[m].name == name || (!side && model.muscles[m].group == name);
        if (!hit) continue;
        matched = true;
        if ((model.muscles[m].name == name && model.muscles[m].group != name) == (pass == 1)) s.activation[m] = a;
      }
      if (!matched) {
        std::string list;
        std::set<std::string> names;
        for (const auto& mu : model.muscles) names.insert(mu.group), names.insert(mu.name);
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        const std::string p = k.json_path + "/muscles/" + name;
        const int line = json_line_of(text, p);
        throw InputError(cfg.file.string() + (line > 0 ? ":" + std::to_string(line) : "") + ": " + p +
                         ": unknown muscle \"" + name + "\", expected one of " + list);
      }
    }
  return s;
}

TongueState interpolate_keyframes(const std::vector<double>& times, const std::vector<TongueState>& states, double t) {
  if (t <= times.front()) return states.front();
  if (t >= times.back()) return states.back();
  size_t i = 1;
  while (times[i] < t) ++i;
  const double w = (t - times[i - 1]) / (times[i] - times[i - 1]);
  TongueState s = states[i];
  for (size_t m = 0; m < s.activation.size(); ++m)
    s.activation[m] = (1 - w) * states[i - 1].activation[m] + w * states[i].activation[m];
  s.jaw_deg = (1 - w) * states[i - 1].jaw_deg + w * states[i].jaw_deg;
  return s;
}

}  // namespace vtrecon
