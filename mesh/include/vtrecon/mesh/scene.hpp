#pragma once
// A scene: the articulator meshes of one frame with anatomical roles, landmarks and reconstruction parameters.
// Loaded from a JSON scene file (schema: docs/scene.schema.json); every field is validated on load.
#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

enum class Role {
  tongue, mandible, maxilla, hard_palate, velum, pharynx, larynx, epiglottis, lips, face, cheeks, teeth, hyoid, other
};
std::string role_name(Role r);
std::optional<Role> role_from_name(const std::string& s);

enum class Units { mm, cm, m };
double units_to_mm(Units u);  // scale factor to millimetres

struct Articulator {
  std::string name;
  Role role = Role::other;
  std::filesystem::path file;          // as resolved (absolute or relative to the working directory)
  Units units = Units::mm;
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();  // applied after unit conversion, in mm
  TriMesh mesh;                        // loaded, welded, in mm, transformed
};

struct Landmarks {
  Eigen::Vector3d glottis = Eigen::Vector3d::Zero();  // mm
  Eigen::Vector3d lips = Eigen::Vector3d::Zero();     // mm
  std::vector<Eigen::Vector3d> midline;               // optional polyline glottis -> lips, mm
};

struct Scene {
  std::filesystem::path source;        // the scene file it was read from (empty when built in memory)
  std::vector<Articulator> articulators;
  Landmarks landmarks;
  nlohmann::json reconstruction = nlohmann::json::object();  // parameters, interpreted by cavity/
};

}  // namespace vtrecon
