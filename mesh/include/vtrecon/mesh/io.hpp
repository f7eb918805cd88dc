#pragma once
// Surface mesh IO at the edge of the library: every format assimp reads in, OBJ/STL/PLY out.
// Loaded meshes are welded (STL and OBJ importers hand back one vertex per face corner), converted to mm and
// transformed, so that topology checks and slicing see one shared vertex per position.
#include <Eigen/Core>
#include <filesystem>

#include <vtrecon/mesh/scene.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct LoadOptions {
  Units units = Units::mm;                                   // units of the file's coordinates
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();   // applied after unit conversion, in mm
  // Vertices closer than this (mm, after unit conversion) are merged; 0 merges only identical positions.
  double weld_tolerance_mm = 0.0;
};

// Reads a triangle mesh. OBJ and PLY are read by our own readers (OBJ keeps the file's vertex order, PLY returns
// a face property "label" as labels); every other format goes through assimp (polygons triangulated, points and lines dropped, node transforms
// applied). Throws InputError naming the file when it is missing, unreadable, holds no triangles, or has
// NaN/infinite coordinates.
TriMesh load_mesh(const std::filesystem::path& file, const LoadOptions& options = {});

// Writes, chosen by extension: .stl (binary); .ply (binary little endian with double vertices; a labelled mesh is
// written ASCII with an int face property "label" after the index list, the one layout meshio 5.0 reads, lossless);
// .obj (a labelled mesh: one group "g <label name>" per label, faces ordered by label); .vtp (VTK XML PolyData,
// ASCII, cell data "label", field data "label_name"/"label_value"). docs/outputs.md says which reader sees what. Written to "<file>.tmp" and renamed, so a failure leaves no file.
// Throws InputError for an unknown extension or an invalid mesh (index out of range, non-finite vertex) and
// RunError when the file cannot be written.
void save_mesh(const TriMesh& mesh, const std::filesystem::path& file);

}  // namespace vtrecon
