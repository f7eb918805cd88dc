#pragma once
// How every accuracy claim is measured: distances between two surfaces in both directions by dense,
// area-weighted sampling against an AABB tree of the other surface; volumes; and, when both sides have them,
// the error between their area functions.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct CompareOptions {
  double samples_per_mm2 = 20.0;  // sampling density on each surface
  int min_samples = 20000;        // per surface, whatever its area
  int max_samples = 2000000;      // per surface: bounds time and memory on large surfaces
  unsigned seed = 1;              // fixed: the same meshes give the same figures
};

struct DistanceStats {
  int samples = 0;
  double mean = 0, rms = 0, p95 = 0, max = 0;  // mm
};

struct SurfaceStats {
  int vertices = 0, faces = 0;
  double area_mm2 = 0;
  double volume_mm3 = 0;  // signed enclosed volume; meaningful when closed
  bool closed = false;    // every edge shared by exactly two faces
};

// An area function as sampled at slicing planes: cross-section area against distance along the midline (the
// s_mm,area_mm2 CSV a reconstruction writes).
struct AreaSamples {
  std::vector<double> s_mm, area_mm2;
};

struct AreaFunctionError {
  int samples = 0;                      // samples of `a` inside the s range of `b`
  double mean_abs_mm2 = 0, rms_mm2 = 0, max_abs_mm2 = 0;
  double mean_rel = 0, max_rel = 0;     // relative to b's area
};

struct SurfaceComparison {
  SurfaceStats a, b;                     // a: the reconstruction, b: the reference
  DistanceStats a_to_b, b_to_a;          // from samples of one surface to the other surface
  double mean = 0, p95 = 0, max = 0;     // both directions pooled; max = Hausdorff distance (sampled)
  double volume_error = 0;               // (volume a - volume b) / volume b
  std::optional<AreaFunctionError> area_function;
  double seconds = 0;
};

// Throws InputError when a mesh is empty, has out-of-range indices or non-finite vertices, or an option is out of
// range.
SurfaceComparison compare_surfaces(const TriMesh& a, const TriMesh& b, const CompareOptions& options = {});

// Linear interpolation of b at the positions of a inside b's range. InputError when either has < 2 samples or
// s is not increasing.
AreaFunctionError compare_area_functions(const AreaSamples& a, const AreaSamples& b);

// Reads a CSV with header columns "s_mm" and "area_mm2" (other columns ignored, '#' lines skipped). InputError
// naming the file, line and column when it is malformed.
AreaSamples load_area_samples_csv(const std::filesystem::path& file);

nlohmann::json to_json(const SurfaceComparison& comparison);

}  // namespace vtrecon
