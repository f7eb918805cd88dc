#pragma once
// Scene files (JSON, schema docs/scene.schema.json): read with full validation, written back.
#include <filesystem>

#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

// Reads the scene and loads every articulator mesh (welded, mm, transformed; paths relative to the scene
// file's folder). Throws InputError whose message names the scene file, the JSON path (e.g.
// "/articulators/2/role"), what was found and what was expected; errors loading a mesh name the articulator.
Scene load_scene(const std::filesystem::path& json_file);

// Same validation, without loading meshes (Articulator::mesh stays empty): for tools that only list a scene.
Scene read_scene_description(const std::filesystem::path& json_file);

// Writes the JSON only; articulator file paths are written relative to the scene file's folder; meshes are
// saved by the caller with save_mesh. Written to "<file>.tmp" and renamed.
void save_scene(const Scene& scene, const std::filesystem::path& json_file);

// The scene as JSON, with paths relative to base_dir (what save_scene writes).
nlohmann::json scene_to_json(const Scene& scene, const std::filesystem::path& base_dir);

}  // namespace vtrecon
