#include <vtrecon/cavity/section_json.hpp>

#include <vtrecon/error.hpp>

namespace vtrecon {
namespace {

nlohmann::json v2(const Point2& p) { return nlohmann::json::array({p.x(), p.y()}); }
nlohmann::json v3(const Eigen::Vector3d& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }

std::string label_name(int label, const std::vector<std::string>& names) {
  if (label == kBridgeEdge) return "bridge";
  if (label == kWindowEdge) return "window";
  if (label >= 0 && label < static_cast<int>(names.size())) return names[label];
  return "articulator_" + std::to_string(label);
}

int label_from_name(const std::string& s, const std::vector<std::string>& names, const std::string& where) {
  if (s == "bridge") return kBridgeEdge;
  if (s == "window") return kWindowEdge;
  for (size_t k = 0; k < names.size(); ++k)
    if (names[k] == s) return static_cast<int>(k);
  if (s.rfind("articulator_", 0) == 0) return std::stoi(s.substr(12));
  throw InputError(where + ": unknown edge label \"" + s + "\"");
}

nlohmann::json ring_json(const Ring2& r, const std::vector<int>& labels, const Plane& plane,
                         const std::vector<std::string>& names) {
  nlohmann::json pts2 = nlohmann::json::array(), pts3 = nlohmann::json::array(), lab = nlohmann::json::array();
  for (const Point2& p : r) {
    pts2.push_back(v2(p));
    pts3.push_back(v3(plane.to_3d(p)));
  }
  for (int l : labels) lab.push_back(label_name(l, names));
  return {{"points_mm", pts2}, {"points_3d_mm", pts3}, {"edge_labels", lab}};
}

Ring2 ring_from_json(const nlohmann::json& j, std::vector<int>& labels, const std::vector<std::string>& names,
                     const std::string& where) {
  Ring2 r;
  if (!j.is_object() || !j.contains("points_mm") || !j["points_mm"].is_array())
    throw InputError(where + ": expected an object with \"points_mm\"");
  for (const auto& p : j["points_mm"]) {
    if (!p.is_array() || p.size() != 2) throw InputError(where + "/points_mm: expected [x, y] pairs");
    r.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  labels.clear();
  if (j.contains("edge_labels"))
    for (const auto& l : j["edge_labels"]) labels.push_back(label_from_name(l.get<std::string>(), names, where));
  return r;
}

}  // namespace

nlohmann::json to_json(const Section& s, const std::vector<std::string>& names) {
  nlohmann::json polys = nlohmann::json::array();
  for (const SectionPolygon& p : s.polygons) {
    nlohmann::json holes = nlohmann::json::array();
    for (size_t h = 0; h < p.shape.holes.size(); ++h)
      holes.push_back(ring_json(p.shape.holes[h],
                                h < p.shape.hole_labels.size() ? p.shape.hole_labels[h] : std::vector<int>{}, s.plane,
                                names));
    polys.push_back({{"outer", ring_json(p.shape.outer, p.shape.outer_labels, s.plane, names)},
                     {"holes", holes},
                     {"area_mm2", p.area},
                     {"perimeter_mm", p.perimeter},
                     {"centroid_mm", v2(p.centroid)},
                     {"centroid_3d_mm", v3(s.plane.to_3d(p.centroid))}});
  }
  nlohmann::json bridges = nlohmann::json::array();
  for (const GapBridge& b : s.diagnostics.bridges)
    bridges.push_back({{"a_mm", v2(b.a)},
                       {"b_mm", v2(b.b)},
                       {"between", {label_name(b.articulator_a, names), label_name(b.articulator_b, names)}},
                       {"width_mm", b.width}});
  nlohmann::json seals = nlohmann::json::array();
  for (const GapBridge& b : s.diagnostics.seals)
    seals.push_back({{"a_mm", v2(b.a)},
                     {"b_mm", v2(b.b)},
                     {"a_3d_mm", v3(s.plane.to_3d(b.a))},
                     {"b_3d_mm", v3(s.plane.to_3d(b.b))},
                     {"between", {label_name(b.articulator_a, names), label_name(b.articulator_b, names)}},
                     {"width_mm", b.width},
                     {"sagitta_mm", b.sagitta},
                     {"kind", b.kind}});
  const SectionDiagnostics& d = s.diagnostics;
  return {{"index", s.index},
          {"s_mm", s.s},
          {"plane", {{"origin_mm", v3(s.plane.origin)}, {"normal", v3(s.plane.normal)}, {"u", v3(s.plane.u)},
                     {"v", v3(s.plane.v)}}},
          {"seed_mm", v2(s.seed)},
          {"area_mm2", s.area},
          {"wall_fraction", wall_fraction(s)},
          {"polygons", polys},
          {"diagnostics",
           {{"method", d.method},
            {"bridges", bridges},
            {"seals", seals},
            {"leaked", d.leaked},
            {"leak_width_mm", d.leak_width},
            {"leak_point_mm", v2(d.leak_point)},
            {"leak_point_3d_mm", v3(s.plane.to_3d(d.leak_point))},
            {"message", d.message},
            {"rays_cast", d.rays_cast},
            {"rays_bridged", d.rays_bridged},
            {"disks", d.disks}}}};  // d.seconds goes to report.json (times_s): sections.json is byte-identical
                                      // whatever the machine and thread count
}

Section section_from_json(const nlohmann::json& j, const std::vector<std::string>& names, const std::string& where) {
  try {
    Section s;
    s.index = j.at("index").get<int>();
    s.s = j.at("s_mm").get<double>();
    const auto& pl = j.at("plane");
    auto rd3 = [](const nlohmann::json& a) { return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); };
    s.plane.origin = rd3(pl.at("origin_mm"));
    s.plane.normal = rd3(pl.at("normal"));
    s.plane.u = rd3(pl.at("u"));
    s.plane.v = rd3(pl.at("v"));
    s.seed = {j.at("seed_mm")[0].get<double>(), j.at("seed_mm")[1].get<double>()};
    int k = 0;
    for (const auto& p : j.at("polygons")) {
      const std::string w = where + "/polygons/" + std::to_string(k++);
      SectionPolygon sp;
      sp.shape.outer = ring_from_json(p.at("outer"), sp.shape.outer_labels, names, w + "/outer");
      for (const auto& h : p.at("holes")) {
        std::vector<int> labels;
        sp.shape.holes.push_back(ring_from_json(h, labels, names, w + "/holes"));
        sp.shape.hole_labels.push_back(labels);
      }
      s.polygons.push_back(std::move(sp));
    }
    if (j.contains("diagnostics")) {
      const auto& d = j["diagnostics"];
      s.diagnostics.method = d.value("method", "");
      s.diagnostics.leaked = d.value("leaked", false);
      s.diagnostics.message = d.value("message", "");
    }
    update_measures(s);
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where + ": malformed section: " + e.what());
  }
}

}  // namespace vtrecon
