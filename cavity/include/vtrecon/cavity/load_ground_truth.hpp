#pragma once
// The ground-truth cavity of a scene: the mesh a phantom's ground_truth.json names (vtrecon phantom writes it;
// a scene refers to it by /reconstruction/ground_truth).
#include <filesystem>
#include <string>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

// Reads `ground_truth_json` and loads the mesh in /files/cavity (relative to that file), in /files/mesh_units
// (mm, cm or m; default mm; converted to mm). InputError when the file cannot be read ("<referrer>: cannot read
// <file>") or has no /files/cavity ("<file>: expected /files/cavity ..."); `referrer` names who points to the file,
// e.g. "scene.json: /reconstruction/ground_truth".
TriMesh load_ground_truth_cavity(const std::filesystem::path& ground_truth_json, const std::string& referrer);

}  // namespace vtrecon
