#pragma once
// Face labels of a reconstructed cavity surface, carried into volume-mesh boundary groups.
// Acoustic solvers need them for boundary conditions (inlet/outlet) and wall impedances (per articulator).
#include <string>

namespace vtrecon {

namespace surface_label {
inline constexpr int unknown = 0;
inline constexpr int inlet = 1;      // glottis cap
inline constexpr int outlet = 2;     // lip cap (mouth opening)
inline constexpr int bridge = 3;     // spans a gap between articulators
inline constexpr int cap = 4;        // a section-only part capped in its plane (blind branch end), not a wall
inline constexpr int wall_base = 100;  // wall on articulator k (scene order) = wall_base + k
inline constexpr int wall(int articulator_index) { return wall_base + articulator_index; }
inline constexpr bool is_wall(int label) { return label >= wall_base; }
inline constexpr int wall_articulator(int label) { return label - wall_base; }
}  // namespace surface_label

// "inlet", "outlet", "bridge", "cap", "wall_<k>" or "unknown" (physical group names in exports).
std::string surface_label_name(int label);
// The inverse, for group names in files other tools wrote: "inlet", "outlet", "bridge", "cap", "wall_<k>", and
// "wall" (a single wall, as wall_0); any other name -> -1.
int surface_label_from_name(const std::string& name);

}  // namespace vtrecon
