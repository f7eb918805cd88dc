#pragma once
// Accuracy where the data have walls. On real models much of the true tract wall has no articulator behind it
// (Badin: only ~61 % of the lumen's contour lies within 1.5 mm of one), so a distance over the whole surface mixes
// the method's error with the data's gaps. This measures only where an articulator is within `near_mm` (3D) of
// the reference wall: samples of the reference surface there, and their distance to the reconstruction; and the
// reverse (samples of the reconstruction within `near_mm` of an articulator, to the reference). Also the fraction of
// the reconstruction's area labelled wall (on an articulator) rather than bridge.
#include <nlohmann/json.hpp>

#include <vtrecon/cavity/compare_surfaces.hpp>
#include <vtrecon/geom/embree_scene.hpp>
#include <vtrecon/mesh/trimesh.hpp>

namespace vtrecon {

struct NearWallOptions {
  // A wall sample counts when an articulator is this close (3D). 1.5 mm: a few tessellation facets of the data, so a
  // wall traced on an articulator counts and a bridge across a missing wall does not.
  double near_mm = 1.5;
  double samples_per_mm2 = 4.0;   // area-weighted sampling density on each surface
  int max_samples = 400000;       // per surface
  unsigned seed = 1;              // fixed: the same meshes give the same figures
};

struct NearWallComparison {
  DistanceStats reference_to_reconstruction;  // reference samples near an articulator -> reconstruction
  DistanceStats reconstruction_to_reference;  // reconstruction samples near an articulator -> reference
  double reference_fraction_near = 0;         // of the reference's samples, those near an articulator
};

// `articulators` holds the scene's articulators (build_scene_bvh). Throws InputError for empty meshes.
NearWallComparison compare_near_walls(const TriMesh& reconstruction, const TriMesh& reference,
                                      const EmbreeScene& articulators, const NearWallOptions& options = {});

// Area fractions of a labelled cavity surface (labels.hpp): wall (on an articulator), bridge, inlet/outlet/cap.
struct WallFractions {
  double area_mm2 = 0, wall_mm2 = 0, bridge_mm2 = 0, cap_mm2 = 0;  // cap: inlet + outlet + cap
  double wall_fraction = 0;  // wall / (wall + bridge): how much of the tract's side wall lies on articulators
};
WallFractions wall_fractions(const TriMesh& surface);

nlohmann::json to_json(const NearWallComparison& c);
nlohmann::json to_json(const WallFractions& f);

}  // namespace vtrecon
