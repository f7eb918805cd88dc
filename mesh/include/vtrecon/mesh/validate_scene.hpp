#pragma once
// Plausibility checks of a loaded scene before any work is done on it: the defects real users bring (wrong units,
// inverted or duplicated articulators, degenerate meshes, misplaced landmarks) are named at once instead of
// surfacing as a leaked plane or a failed certification minutes later. docs/robustness.md lists the cases.
#include <string>
#include <vector>

#include <vtrecon/mesh/scene.hpp>

namespace vtrecon {

struct SceneValidationOptions {
  // The scene's extent (bounding-box diagonal of all articulators and landmarks, mm) must lie in this range: an
  // adult vocal tract is ~170 mm long and a head ~250 mm across, so 5..5000 mm leaves a factor 20-50 either side
  // for children, animals and models with a torso, while metres declared as mm (a 0.25 "mm" head) or coordinates
  // of 1e12 mm are caught.
  double min_extent_mm = 5.0;
  double max_extent_mm = 5000.0;
  // Closed articulators whose faces point inwards (negative enclosed volume) are rejected: the boundary
  // labelling and the certification of the cavity assume outward normals.
  bool reject_inverted = true;
  // Faces that repeat another face's three vertices (in any order) are rejected: they make every edge of the pair
  // non-manifold and double the articulator's contribution to each cut.
  bool reject_duplicate_faces = true;
  // An edge shared by more faces than this is a non-manifold fan and is rejected. Two sheets touching along an
  // edge give 4 faces there, which real models have (the Badin larynx: 2 such edges where mucosa folds touch)
  // and the cuts survive; 5 or more means three or more sheets on one edge: fins, not tissue. 0: no check.
  int max_faces_per_edge = 4;
  // An articulator whose surface crosses itself over more than this fraction of its faces (crossing face pairs /
  // faces) is rejected: its cuts are self-crossing rings there. Real models have a few crossings where folds
  // touch (Badin: lips 15 pairs in 9720 faces, larynx 6 in 3704, ~0.16%) and reconstruct fine; 1% leaves a factor
  // 6 and still catches a surface folded through itself. check_mesh's exact test. Negative: no check.
  double max_self_intersection_fraction = 0.01;
  // Two articulators with the same vertices and faces are rejected (a scene listing a file twice).
  bool reject_identical_articulators = true;
  // Both landmarks strictly inside one closed articulator (winding number > 1/2): no plane can be seeded in air.
  bool reject_landmarks_inside = true;
  // With a larynx and a lips articulator present, the glottis landmark must lie nearer the larynx than the lips
  // landmark does, and the lips landmark nearer the lips articulator: otherwise the landmarks are swapped.
  bool reject_swapped_landmarks = true;
};

// Every problem found, one line each, naming the articulator (and its file), what was found and what was expected.
std::vector<std::string> scene_problems(const Scene& scene, const SceneValidationOptions& options = {});

// Throws InputError "<scene file>: <problem>[; <problem>...]" when scene_problems finds any.
void validate_scene(const Scene& scene, const SceneValidationOptions& options = {});

}  // namespace vtrecon
